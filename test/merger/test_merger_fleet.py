#!/usr/bin/python3
"""rostest of merger_node with fleets of grid robots found by topic (docs/merger.md,
"Discovery"), on simulated time that this test drives (/clock, several times slower than the
wall clock so that a loaded machine keeps up), one merger per fleet:
- /fleet: robots aligned by their m-explore init_pose parameters; a third robot appearing mid-run
  is on tf and in ~map within 10 s of simulated time of its first wifi_map; a robot sending
  malformed maps is refused by name and does not stop the others;
- /team: `wmm gen --grid-robots 3` robots without poses, aligned through WiFi; the third,
  appearing mid-run, is estimated, on tf and composed into ~map within 10 simulated s;
- /apart: two robots with no common ground (`--grid-overlap 0`) never get a tf for the second,
  the alignment's reason following its ~alignment/min_inliers;
- a bad parameter (~alignment/<name> among them) stops merger_node at start-up, named."""

import csv
import math
import os
import pathlib
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage
from wifi_map_merge.msg import LocatedWifiScan, WifiAccessPoint, WifiMap
from wifi_map_merge.srv import SaveMap

from merger_live_support import Latest, executable, wait_for, wmm
from merger_live_support import grid_message as dataset_grid_message

PKG = "wifi_map_merge"
SIM_START = 100.0
SIM_STEP = 0.0125  # simulated seconds per 0.1 s of wall time: 8x slower than the wall clock


class SimClock:
    """/clock from SIM_START, SIM_STEP every 0.1 s of wall time, on a thread."""

    def __init__(self):
        self.pub = rospy.Publisher("/clock", Clock, queue_size=1)
        self.now, self.running = SIM_START, True
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self):
        while self.running:
            with self.lock:
                self.now += SIM_STEP
                stamp = rospy.Time.from_sec(self.now)
            self.pub.publish(Clock(clock=stamp))
            time.sleep(0.1)

    def seconds(self):
        with self.lock:
            return self.now


def grid_message(frame, mark):
    """A 40 x 30 room of 0.1 m cells: walls around, free inside, `mark` occupied cells."""
    grid = OccupancyGrid()
    grid.header.frame_id = frame
    grid.info.resolution = 0.1
    grid.info.width, grid.info.height = 40, 30
    grid.info.origin.orientation = Quaternion(0, 0, 0, 1)
    cells = []
    for row in range(30):
        for col in range(40):
            wall = row in (0, 29) or col in (0, 39) or (col, row) in mark
            cells.append(100 if wall else 0)
    grid.data = cells
    return grid


def wifi_map_message(frame, name, bssid_base, bad_position=False):
    message = WifiMap(map_name=name)
    message.header.frame_id = frame
    for i in range(12):
        x, y = 0.3 * (i % 4) + 0.5, 0.3 * (i // 4) + 0.5
        aps = [WifiAccessPoint(bssid="%s:%02x" % (bssid_base, k), rssi=-40.0 - 5 * k - i) for k in range(4)]
        message.scans.append(LocatedWifiScan(stamp=rospy.Time.from_sec(1.0 + i), x=float("nan") if bad_position else x,
                                             y=y, access_points=aps))
    return message


def dataset_wifi_message(path, frame):
    scans = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            scans.setdefault((r["stamp"], r["x"], r["y"]), []).append(
                WifiAccessPoint(bssid=r["bssid"], rssi=float(r["rssi"])))
    message = WifiMap()
    message.header.frame_id = frame
    for (stamp, x, y), aps in scans.items():
        message.scans.append(LocatedWifiScan(stamp=rospy.Time.from_sec(float(stamp)), x=float(x), y=float(y),
                                             access_points=aps))
    return message


class DatasetRobot:
    """A `wmm gen` grid robot (grid_<name>/) as latched <ns>/map and <ns>/wifi_map; no pose."""

    def __init__(self, ns, folder):
        self.ns, self.frame = ns, ns.strip("/") + "/map"
        self.grid = dataset_grid_message(folder, self.frame)
        self.map_pub = rospy.Publisher(ns + "/map", OccupancyGrid, queue_size=1, latch=True)
        self.wifi_pub = rospy.Publisher(ns + "/wifi_map", WifiMap, queue_size=1, latch=True)
        self.map_pub.publish(self.grid)
        self.wifi_pub.publish(dataset_wifi_message(folder / "wifi.csv", self.frame))


def transform_of(tf_static, child):
    """(x, y, yaw) of the newest merged_map -> child on /tf_static, or None."""
    found = None
    for m in tf_static.all:
        for t in m.transforms:
            if t.child_frame_id == child and t.header.frame_id == "merged_map":
                q = t.transform.rotation
                found = (t.transform.translation.x, t.transform.translation.y,
                         math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)))
    return found


def covers(merged, grid, pose, share):
    """Whether ~map knows at least `share` of `grid`'s known cells put at `pose` (every 7th)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    known = hit = 0
    for i in range(0, len(grid.data), 7):
        if grid.data[i] < 0:
            continue
        col, row = i % grid.info.width, i // grid.info.width
        x = grid.info.origin.position.x + (col + 0.5) * grid.info.resolution
        y = grid.info.origin.position.y + (row + 0.5) * grid.info.resolution
        known += 1
        value = cell(merged, pose[0] + c * x - s * y, pose[1] + s * x + c * y)
        hit += value is not None and value >= 0
    return known > 0 and hit >= share * known


class GridRobot:
    """Latched <ns>/map and <ns>/wifi_map of one robot, its init pose parameters."""

    def __init__(self, ns, pose, mark, bssid_base, bad=False):
        self.ns, self.frame = ns, ns.strip("/") + "/map"
        if pose is not None:
            for key, value in zip(("x", "y", "yaw"), pose):
                rospy.set_param("%s/map_merge/init_pose_%s" % (ns, key), value)
        self.map_pub = rospy.Publisher(ns + "/map", OccupancyGrid, queue_size=1, latch=True)
        self.wifi_pub = rospy.Publisher(ns + "/wifi_map", WifiMap, queue_size=1, latch=True)
        grid = grid_message(self.frame, mark)
        if bad:
            grid.data = grid.data[:-7]  # fewer cells than width x height
        self.map_pub.publish(grid)
        self.wifi_pub.publish(wifi_map_message(self.frame, ns.strip("/").split("/")[-1], bssid_base, bad))


def grid_status(array, name):
    if array is None:
        return None
    return next((s for s in array.status if s.hardware_id == name and s.name.startswith("merger: grid map")), None)


def cell(grid, x, y):
    """The ~map cell at merged point (x, y), or None outside it."""
    col = int(math.floor((x - grid.info.origin.position.x) / grid.info.resolution))
    row = int(math.floor((y - grid.info.origin.position.y) / grid.info.resolution))
    if col < 0 or row < 0 or col >= grid.info.width or row >= grid.info.height:
        return None
    return grid.data[row * grid.info.width + col]


def on_tf(tf_static, child):
    return any(t.child_frame_id == child and t.header.frame_id == "merged_map"
               for m in tf_static.all for t in m.transforms)


class Merger:
    """merger_node as a child process discovering the robots under `prefix`."""

    def __init__(self, name, prefix, tmp):
        self.name, self.log = name, tmp / (name + ".log")
        ns = "/" + name
        rospy.set_param(ns + "/grid_robots", [])
        rospy.set_param(ns + "/robot_namespace", prefix)
        rospy.set_param(ns + "/discovery_period", 1.0)
        rospy.set_param(ns + "/map_publish_period", 0.5)
        rospy.set_param(ns + "/lcm_url", "udpm://239.255.76.67:7667?ttl=0")
        rospy.set_param(ns + "/lcm_channel_prefix", "%s%d_" % (name.upper(), os.getpid()))
        rospy.set_param(ns + "/journal", str(tmp / (name + ".journal")))
        self.log_file = open(self.log, "w")
        self.process = subprocess.Popen(["stdbuf", "-oL", executable("merger_node"), "__name:=" + name],
                                        stdout=self.log_file, stderr=subprocess.STDOUT)
        rospy.wait_for_service(ns + "/save_map", timeout=60)
        self.merged = Latest(ns + "/map", OccupancyGrid)
        self.status = Latest(ns + "/status", DiagnosticArray)

    def stop(self):
        self.process.send_signal(signal.SIGINT)
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.log_file.close()


class MergerFleetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("merger_fleet_test")
        cls.clock = SimClock()
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="wmm_merger_fleet_"))
        cls.tf_static = Latest("/tf_static", TFMessage, keep=True)
        cls.mergers = []

    @classmethod
    def tearDownClass(cls):
        for merger in cls.mergers:
            merger.stop()
        cls.clock.running = False
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def start_merger(self, name, prefix):
        merger = Merger(name, prefix, self.tmp)
        self.mergers.append(merger)
        return merger

    def test_1_a_third_robot_mid_run_given_its_pose_is_in_the_map_within_10_s(self):
        merger = self.start_merger("fleet_merger", "/fleet")
        merged, status, tf_static = merger.merged, merger.status, self.tf_static
        robots = [GridRobot("/fleet/r1", (0.0, 0.0, 0.0), {(10, 10)}, "02:00:00:00:01"),
                  GridRobot("/fleet/r2", (6.0, 0.0, 0.0), {(20, 10)}, "02:00:00:00:02")]
        # r2's mark at (20, 10) of its grid is at (8.05, 1.05) in the merged frame.
        wait_for(lambda: merged.message is not None and cell(merged.message, 8.05, 1.05) == 100, 120,
                 "r1 and r2 discovered and composed in ~map")
        self.assertEqual(merged.message.header.frame_id, "merged_map")
        self.assertEqual(cell(merged.message, 1.05, 1.05), 100)  # r1's mark
        self.assertEqual(cell(merged.message, 5.0, 1.5), -1)     # between the rooms: nobody saw it
        self.assertTrue(on_tf(tf_static, "fleet/r1/map") and on_tf(tf_static, "fleet/r2/map"))

        # A malformed robot, one whose map is in r1's frame, and the third robot appear.
        robots.append(GridRobot("/fleet/broken", None, set(), "02:00:00:00:09", bad=True))
        twin = GridRobot("/fleet/twin", None, {(5, 5)}, "02:00:00:00:08")
        twin.map_pub.publish(grid_message("fleet/r1/map", {(5, 5)}))
        robots.append(twin)
        first_wifi_map = self.clock.seconds()
        robots.append(GridRobot("/fleet/r3", (0.0, 5.0, math.pi / 2), {(30, 5)}, "02:00:00:00:03"))
        # r3's (30, 5) centre (3.05, 0.55) turned a quarter: (-0.55, 3.05) + (0, 5).
        wait_for(lambda: merged.message is not None and cell(merged.message, -0.55, 8.05) == 100, 240,
                 "r3 composed in ~map")
        stamp = merged.message.header.stamp.to_sec()
        self.assertLessEqual(stamp - first_wifi_map, 10.0, "simulated seconds from r3's wifi_map to ~map")
        self.assertEqual(cell(merged.message, 8.05, 1.05), 100)  # r2 still there
        wait_for(lambda: on_tf(tf_static, "fleet/r3/map"), 30, "merged_map -> fleet/r3/map")
        wait_for(lambda: grid_status(status.message, "r3") is not None, 30, "r3's status")
        self.assertEqual(grid_status(status.message, "r3").level, DiagnosticStatus.OK)
        self.assertIn("init_pose", grid_status(status.message, "r3").message)

        # The broken robot is refused by name and field, and is on no tf.
        refusals = ["/fleet/broken/map of grid map 'broken' refused: 1193 cells for a 40x30 grid",
                    "wifi_map of 'broken', scan 0: position is not finite",
                    "/fleet/broken/wifi_map of grid map 'broken' has no usable scan",
                    "grid robots '/fleet/r1' (map 'r1') and '/fleet/twin' (map 'twin') both publish their map "
                    "in frame 'fleet/r1/map'"]
        wait_for(lambda: all(r in merger.log.read_text() for r in refusals), 30,
                 "the broken robot's refusals in the log: %s" % refusals)
        self.assertFalse(on_tf(tf_static, "fleet/broken/map"))

        # r2 goes quiet: marked stale, kept in the merge.
        robots[1].wifi_pub.unregister()
        wait_for(lambda: grid_status(status.message, "r2") is not None and
                 grid_status(status.message, "r2").level == DiagnosticStatus.STALE, 60, "r2 stale")
        self.assertIn("kept with what it sent", grid_status(status.message, "r2").message)
        self.assertEqual(cell(merged.message, 8.05, 1.05), 100)

    def test_0_a_bad_parameter_stops_the_node_naming_it(self):
        for name, value, said in (
                ("map_publish_period", -1.0, "parameter ~map_publish_period: must be a number > 0"),
                ("marker_publish_period", 0.0, "parameter ~marker_publish_period: must be a number > 0"),
                ("wifi_map_topic", "/abs", "parameter ~wifi_map_topic: must be a relative topic name"),
                # The WiFi alignment's options (core/alignment_option_schema.h).
                ("alignment/min_inliers", 2, "parameter ~alignment/min_inliers must be >= 3, got 2"),
                ("alignment/neighbors", 4, "parameter ~alignment/neighbors is no alignment option; "
                                           "did you mean ~alignment/neighbours?")):
            node = "bad_%s" % name.replace("/", "_")
            rospy.set_param("/%s/%s" % (node, name), value)
            rospy.set_param("/%s/journal" % node, str(self.tmp / (node + ".journal")))
            run = subprocess.run([executable("merger_node"), "__name:=" + node], capture_output=True, text=True,
                                 timeout=60)
            self.assertNotEqual(run.returncode, 0)
            self.assertIn(said, run.stdout + run.stderr)

    def test_2_a_third_robot_mid_run_is_estimated_and_in_the_map_within_10_s(self):
        team = self.tmp / "team"
        wmm("gen", "--world", "office", "--seed", "1", "--grid-robots", "3", "--grid-overlap", "0.4",
            "--out", team)
        merger = self.start_merger("team_merger", "/team")
        a = DatasetRobot("/team/a", team / "grid_a")
        b = DatasetRobot("/team/b", team / "grid_b")
        wait_for(lambda: transform_of(self.tf_static, "team/a/map") and transform_of(self.tf_static, "team/b/map"),
                 240, "team a and b both on tf (one the root, the other estimated)")
        first_wifi_map = self.clock.seconds()
        c = DatasetRobot("/team/c", team / "grid_c")

        first_with_c = []

        def c_composed():
            pose, message = transform_of(self.tf_static, "team/c/map"), merger.merged.message
            if pose is not None and message is not None and covers(message, c.grid, pose, 0.95):
                first_with_c.append(message.header.stamp.to_sec())
            return bool(first_with_c)
        wait_for(c_composed, 400, "team c estimated, on tf and composed in ~map")
        self.assertLessEqual(first_with_c[0] - first_wifi_map, 10.0,
                             "simulated seconds from c's wifi_map to the first ~map with it")
        # ~status comes every diagnostics_period (wall clock): the next one says how c is placed.
        wait_for(lambda: grid_status(merger.status.message, "c") is not None and
                 "estimated from WiFi" in grid_status(merger.status.message, "c").message, 30,
                 "c's status: estimated from WiFi")
        for robot, name in ((a, "a"), (b, "b")):
            self.assertTrue(covers(merger.merged.message, robot.grid, transform_of(self.tf_static, robot.frame), 0.95),
                            "grid map %s in ~map" % name)
        # save_map: the merged grid and transforms.csv, every map but the root with a parent.
        reply = rospy.ServiceProxy("/team_merger/save_map", SaveMap)(str(self.tmp / "team_save"))
        self.assertTrue(reply.success, reply.message)
        self.assertTrue((self.tmp / "team_save" / "merged_map.yaml").is_file())
        with open(self.tmp / "team_save" / "transforms.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 2)
        self.assertTrue(all(r["parent"] in ("a", "b", "c") and r["parent"] != r["map"] for r in rows), rows)

    def test_3_a_pair_without_common_ground_never_gets_a_tf(self):
        apart = self.tmp / "apart"
        wmm("gen", "--world", "office", "--seed", "2", "--grid-robots", "2", "--grid-overlap", "0", "--out", apart)
        # An alignment option as a ROS parameter reaches the merger's alignment (its reason).
        rospy.set_param("/apart_merger/alignment/min_inliers", 40)
        merger = self.start_merger("apart_merger", "/apart")
        robots = [DatasetRobot("/apart/a", apart / "grid_a"), DatasetRobot("/apart/b", apart / "grid_b")]

        def judged():
            statuses = [grid_status(merger.status.message, n) for n in ("a", "b")]
            return all(statuses) and any("no WiFi common ground" in st.message for st in statuses)
        wait_for(judged, 300, "the alignment's verdict on the apart pair")
        statuses = {n: grid_status(merger.status.message, n) for n in ("a", "b")}
        root, other = ("a", "b") if "root" in statuses["a"].message else ("b", "a")
        self.assertIn("root of the merged frame", statuses[root].message)
        self.assertEqual(statuses[other].level, DiagnosticStatus.WARN)
        self.assertIn("not on tf", statuses[other].message)
        self.assertIn("(at least 40 needed)", statuses[other].message)
        self.assertIsNotNone(transform_of(self.tf_static, "apart/%s/map" % root))
        self.assertIsNone(transform_of(self.tf_static, "apart/%s/map" % other))
        # Nor in ~map: only the root's cells.
        wait_for(lambda: merger.merged.message is not None, 30, "~map of the apart merger")
        root_grid = next(r.grid for r in robots if r.frame == "apart/%s/map" % root)
        self.assertEqual((merger.merged.message.info.width, merger.merged.message.info.height),
                         (root_grid.info.width, root_grid.info.height))


if __name__ == "__main__":
    rostest.rosrun(PKG, "merger_fleet", MergerFleetTest)
