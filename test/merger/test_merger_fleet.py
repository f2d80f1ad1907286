#!/usr/bin/python3
"""rostest of merger_node with a fleet of grid robots found by topic (docs/merger.md,
"Discovery"), on simulated time that this test drives (/clock, four times slower than the wall
clock so that a loaded machine keeps up): robots under /fleet are discovered, aligned by their
m-explore init_pose parameters and composed into ~map; a third robot appearing mid-run is in ~map
within 10 s of simulated time of its first wifi_map; a robot sending malformed maps is refused
by name and does not stop the others."""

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

PKG = "wifi_map_merge"
NAME = "fleet_merger"
SIM_START = 100.0
SIM_STEP = 0.025  # simulated seconds per 0.1 s of wall time


def executable(name):
    found = subprocess.run(["catkin_find", "--first-only", "--libexec", PKG, name], capture_output=True,
                           text=True).stdout.strip()
    if not found:
        raise RuntimeError("%s is not built" % name)
    return found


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


class Latest:
    def __init__(self, topic, kind, keep=False):
        self.message, self.all, self.keep = None, [], keep
        self.sub = rospy.Subscriber(topic, kind, self.on, queue_size=100)

    def on(self, message):
        self.message = message
        if self.keep:
            self.all.append(message)


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError("timed out after %.0f s (wall) waiting for %s" % (timeout, what))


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


class MergerFleetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("merger_fleet_test")
        cls.clock = SimClock()
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="wmm_merger_fleet_"))
        ns = "/" + NAME
        rospy.set_param(ns + "/grid_robots", [])
        rospy.set_param(ns + "/robot_namespace", "/fleet")
        rospy.set_param(ns + "/discovery_period", 1.0)
        rospy.set_param(ns + "/map_publish_period", 0.5)
        rospy.set_param(ns + "/lcm_url", "udpm://239.255.76.67:7667?ttl=0")
        rospy.set_param(ns + "/lcm_channel_prefix", "FLEET%d_" % os.getpid())
        rospy.set_param(ns + "/journal", str(cls.tmp / "fleet.journal"))
        cls.log = cls.tmp / "merger.log"
        cls.log_file = open(cls.log, "w")
        cls.process = subprocess.Popen(["stdbuf", "-oL", executable("merger_node"), "__name:=" + NAME],
                                       stdout=cls.log_file, stderr=subprocess.STDOUT)
        rospy.wait_for_service(ns + "/save_map", timeout=60)

    @classmethod
    def tearDownClass(cls):
        cls.process.send_signal(signal.SIGINT)
        try:
            cls.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            cls.process.kill()
            cls.process.wait()
        cls.clock.running = False
        cls.log_file.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_1_a_third_robot_mid_run_is_in_the_map_within_10_s(self):
        merged = Latest("/%s/map" % NAME, OccupancyGrid)
        status = Latest("/%s/status" % NAME, DiagnosticArray)
        tf_static = Latest("/tf_static", TFMessage, keep=True)
        robots = [GridRobot("/fleet/r1", (0.0, 0.0, 0.0), {(10, 10)}, "02:00:00:00:01"),
                  GridRobot("/fleet/r2", (6.0, 0.0, 0.0), {(20, 10)}, "02:00:00:00:02")]
        # r2's mark at (20, 10) of its grid is at (8.05, 1.05) in the merged frame.
        wait_for(lambda: merged.message is not None and cell(merged.message, 8.05, 1.05) == 100, 120,
                 "r1 and r2 discovered and composed in ~map")
        self.assertEqual(merged.message.header.frame_id, "merged_map")
        self.assertEqual(cell(merged.message, 1.05, 1.05), 100)  # r1's mark
        self.assertEqual(cell(merged.message, 5.0, 1.5), -1)     # between the rooms: nobody saw it
        self.assertTrue(on_tf(tf_static, "fleet/r1/map") and on_tf(tf_static, "fleet/r2/map"))

        # A malformed robot and the third robot appear.
        robots.append(GridRobot("/fleet/broken", None, set(), "02:00:00:00:09", bad=True))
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
                    "/fleet/broken/wifi_map of grid map 'broken' has no usable scan"]
        wait_for(lambda: all(r in self.log.read_text() for r in refusals), 30,
                 "the broken robot's refusals in the log: %s" % refusals)
        self.assertFalse(on_tf(tf_static, "fleet/broken/map"))


if __name__ == "__main__":
    rostest.rosrun(PKG, "merger_fleet", MergerFleetTest)
