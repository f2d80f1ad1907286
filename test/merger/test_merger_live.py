#!/usr/bin/python3
"""rostest of merger_node on recorded input (`wmm gen` datasets, made at test time): the test
publishes the grid robot's latched map and wifi_map, sends the camera robot's vertices over LCM
with scripts/wmm_lcm_send_dataset (loopback multicast, ttl=0, a channel prefix of its own),
and starts, kills (SIGKILL) and restarts merger_node itself."""

import csv
import os
import pathlib
import shutil
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray
from wifi_map_merge.msg import VertexPose, WifiMap, WifiMapUpdate

from merger_live_support import (PKG, Camera, Latest, Merger, decided, executable, grid_message,
                                 read_merged, status_of, value, wait_for, wifi_map_message, wmm)


class MergerLiveTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("merger_live_test")
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="wmm_merger_test_"))
        cls.office = cls.tmp / "office"
        wmm("gen", "--world", "office", "--seed", "1", "--out", cls.office)
        wmm("merge", cls.office, "--out", cls.tmp / "offline.csv")
        cls.offline = read_merged(cls.tmp / "offline.csv")
        # A camera robot in another building: its access points are not the office's.
        wmm("gen", "--world", "hall", "--seed", "2", "--out", cls.tmp / "hall")
        cls.grid = grid_message(cls.office / "grid_a")
        cls.map_pub = rospy.Publisher("/grid_robot/map", OccupancyGrid, queue_size=1, latch=True)
        cls.wifi_pub = rospy.Publisher("/grid_robot/wifi_map", WifiMap, queue_size=1, latch=True)
        cls.map_pub.publish(cls.grid)
        cls.wifi_pub.publish(wifi_map_message(cls.office / "grid_a" / "wifi.csv", "a"))
        cls.prefix = "T%d_" % os.getpid()
        cls.mergers = []

    @classmethod
    def tearDownClass(cls):
        for merger in cls.mergers:
            merger.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def start_merger(self, name, prefix, **kwargs):
        merger = Merger(name, prefix, self.tmp / (name + ".journal"), self.tmp / (name + ".log"), **kwargs)
        self.mergers.append(merger)
        merger.start()
        return merger

    def assertSameMerge(self, live, offline):
        self.assertEqual(sorted(live), sorted(offline))
        for vertex, (grid, x, y) in offline.items():
            self.assertEqual(live[vertex][0], grid, "vertex %s" % vertex)
            if grid:
                self.assertAlmostEqual(live[vertex][1], x, places=4, msg="x of vertex %s" % vertex)
                self.assertAlmostEqual(live[vertex][2], y, places=4, msg="y of vertex %s" % vertex)

    def test_1_live_merge_topics_and_overlap(self):
        name = "live_merger"
        overlap = Latest("/%s/overlap" % name, DiagnosticArray)
        markers = Latest("/%s/markers" % name, MarkerArray)
        republished = Latest("/%s/a/map" % name, OccupancyGrid)
        poses = Latest("/%s/vertex_poses" % name, VertexPose, keep=True)
        tf_static = Latest("/tf_static", TFMessage, keep=True)
        merged_map = Latest("/%s/map" % name, OccupancyGrid)
        merger = self.start_merger(name, self.prefix)

        camera = Camera(self.office / "appearance_cam", self.prefix)
        try:
            wait_for(lambda: decided(overlap.message, "cam", 250), 30, "250 vertices of cam, decided")
            live = merger.save(self.tmp / "save_live")
            self.assertSameMerge(live, self.offline)
            # The result back over WMM_RESULT ends up the saved merge (results repeat until acked;
            # merged.csv has millimetres).
            def same_as_saved():
                result = camera.result()
                return result is not None and sorted(result) == sorted(live) and all(
                    result[v][0] == p[0] and (not p[0] or (abs(result[v][1] - p[1]) <= 6e-4 and
                                                           abs(result[v][2] - p[2]) <= 6e-4))
                    for v, p in live.items())
            wait_for(same_as_saved, 20, "the saved merge as the result on the camera robot")
            # A merge that moves none of its vertices sends the camera robot nothing new
            # (result_period is 0.3 s: five periods pass). The first merge from scratch lets
            # any result still owed go out.
            merger.merge_now()
            time.sleep(1.5)
            result_id = camera.result_id()
            merger.merge_now()
            time.sleep(1.5)
            self.assertEqual(camera.result_id(), result_id)
        finally:
            camera.stop()
        # ~vertex_poses names each vertex: the newest pose of every placed vertex is its saved one.
        placed = {v for v, p in live.items() if p[0]}
        wait_for(lambda: placed <= {str(p.vertex_id) for p in poses.all if p.appearance_map == "cam"}, 10,
                 "~vertex_poses of every placed vertex")
        newest = {str(p.vertex_id): p for p in poses.all if p.appearance_map == "cam"}
        for vertex in placed:
            grid, x, y = live[vertex]
            self.assertEqual(newest[vertex].grid_map, grid)
            self.assertEqual(newest[vertex].header.frame_id, "grid_robot/map")
            self.assertAlmostEqual(newest[vertex].pose.pose.position.x, x, delta=6e-4)
            self.assertAlmostEqual(newest[vertex].pose.pose.position.y, y, delta=6e-4)
        # The one grid map is the root: on tf as the merged frame itself, and ~map is its grid.
        wait_for(lambda: any(t.header.frame_id == "merged_map" and t.child_frame_id == "grid_robot/map"
                             for m in tf_static.all for t in m.transforms), 10, "merged_map -> grid_robot/map")
        wait_for(lambda: merged_map.message is not None, 10, "~map")
        self.assertEqual(merged_map.message.header.frame_id, "merged_map")
        self.assertEqual(list(merged_map.message.data), list(self.grid.data))
        self.assertEqual((merged_map.message.info.width, merged_map.message.info.height),
                         (self.grid.info.width, self.grid.info.height))
        self.assertTrue((self.tmp / "save_live" / "merged_map.yaml").is_file())

    def test_2_camera_robot_that_never_overlaps(self):
        name = "live_merger"  # the merger of test 1, still running
        overlap = Latest("/%s/overlap" % name, DiagnosticArray)
        merger = next(m for m in self.mergers if m.name == name) if self.mergers else self.start_merger(
            name, self.prefix)
        camera = Camera(self.tmp / "hall" / "appearance_cam", self.prefix, robot="stranger")
        try:
            wait_for(lambda: decided(overlap.message, "stranger", 250), 30, "250 vertices of stranger, decided")
        finally:
            camera.stop()
        merger.merge_now()
        wait_for(lambda: value(status_of(overlap.message, "stranger"), "decision") == "none", 10,
                 "the decision on stranger")
        status = status_of(overlap.message, "stranger")
        self.assertEqual(status.level, DiagnosticStatus.WARN)
        self.assertIn("does not overlap any grid map", status.message)
        self.assertEqual(value(status, "in a"), "0")
        self.assertIn("appearance map 'stranger' does NOT overlap any grid map", pathlib.Path(merger.log).read_text())
        saved = merger.save(self.tmp / "save_stranger")
        stranger = {v: p for v, p in saved.items() if v.startswith("stranger/")}
        self.assertEqual(len(stranger), 250)
        self.assertTrue(all(p[0] == "" for p in stranger.values()))
        # cam is unchanged by the stranger.
        self.assertSameMerge({v[len("cam/"):]: p for v, p in saved.items() if v.startswith("cam/")}, self.offline)

    def test_3_sigkill_and_restart_lose_nothing(self):
        name, prefix = "restart_merger", self.prefix + "R_"
        status_topic = Latest("/%s/overlap" % name, DiagnosticArray)

        def vertices():
            status = status_of(status_topic.message, "cam")
            return int(value(status, "vertices")) if decided(status_topic.message, "cam", 0) else 0

        half = self.tmp / "half" / "appearance_cam"
        half.mkdir(parents=True)
        with open(self.office / "appearance_cam" / "vertices.csv") as f, open(half / "vertices.csv", "w") as out:
            for i, line in enumerate(f):
                if i == 0 or int(line.split(",")[0]) < 125:
                    out.write(line)
        with open(self.office / "appearance_cam" / "edges.csv") as f, open(half / "edges.csv", "w") as out:
            for i, line in enumerate(f):
                if i == 0 or max(int(v) for v in line.split(",")[:2]) < 125:
                    out.write(line)

        merger = self.start_merger(name, prefix)
        camera = Camera(half, prefix, session=777)
        try:
            wait_for(lambda: vertices() == 125, 30, "the first 125 vertices")
        finally:
            camera.stop()
        before = merger.save(self.tmp / "save_before_kill")
        self.assertEqual(len(before), 125)
        merger.kill()

        status_topic.message = None
        merger.start()  # same journal: nothing is sent while it restarts
        merger.merge_now()
        wait_for(lambda: vertices() == 125, 30, "the 125 journaled vertices after the restart")
        self.assertEqual(merger.save(self.tmp / "save_after_restart"), before)
        self.assertIn("replayed 125 vertices", pathlib.Path(merger.log).read_text())

        # The same stream sends everything: the 125 already journaled are not counted twice.
        camera = Camera(self.office / "appearance_cam", prefix, session=777)
        try:
            wait_for(lambda: vertices() == 250, 30, "all 250 vertices")
        finally:
            camera.stop()
        self.assertSameMerge(merger.save(self.tmp / "save_full"), self.offline)
        journal_lines = (self.tmp / (name + ".journal")).read_text().splitlines()
        self.assertEqual(len(journal_lines), 250)


    def test_4_sigkill_while_vertices_arrive_loses_nothing(self):
        name, prefix = "crash_merger", self.prefix + "C_"
        journal = self.tmp / (name + ".journal")
        status_topic = Latest("/%s/overlap" % name, DiagnosticArray)
        merger = self.start_merger(name, prefix)
        # One vertex every 10 ms; the camera robot keeps running through the merger's restart.
        camera = Camera(self.office / "appearance_cam", prefix, session=999, interval=0.01)
        try:
            wait_for(lambda: journal.exists() and len(journal.read_text().splitlines()) >= 60, 30,
                     "60 journaled vertices")
            merger.kill()
            # Complete lines only: a line the kill tore has no newline, was never
            # acknowledged, and the restarted merger cuts it (VertexJournal::load).
            journaled = journal.read_text().count("\n")
            self.assertLess(journaled, 250)  # killed mid-stream
            status_topic.message = None
            merger.start()
            wait_for(lambda: decided(status_topic.message, "cam", 250), 60, "all 250 vertices after the restart")
            self.assertSameMerge(merger.save(self.tmp / "save_crash"), self.offline)
        finally:
            camera.stop()
        self.assertEqual(len(journal.read_text().splitlines()), 250)  # none twice
        self.assertIn("replayed %d vertices" % journaled, pathlib.Path(merger.log).read_text())

    def test_5_camera_robot_ends_with_the_restarted_mergers_result(self):
        name, prefix = "result_merger", self.prefix + "S_"
        status_topic = Latest("/%s/overlap" % name, DiagnosticArray)
        merger = self.start_merger(name, prefix)
        # The camera robot runs through the merger's restart: half its vertices before it, one
        # every 80 ms, so that the first merger sends many results (one per result_period while
        # they change): its ids run ahead of what the next one will send.
        camera = Camera(self.office / "appearance_cam", prefix, session=555, interval=0.08,
                        held_back_from=125)
        try:
            wait_for(lambda: decided(status_topic.message, "cam", 125), 60, "the first 125 vertices")
            wait_for(lambda: camera.result() is not None and len(camera.result()) == 125, 30,
                     "the first merger's result of 125 vertices")
            self.assertGreaterEqual(camera.result_id(), 10)
            merger.kill()
            status_topic.message = None
            merger.start()
            camera.release()
            wait_for(lambda: decided(status_topic.message, "cam", 250), 60, "all 250 vertices after the restart")
            saved = merger.save(self.tmp / "save_result")
            self.assertSameMerge(saved, self.offline)

            def same_as_saved():
                result = camera.result()
                return result is not None and sorted(result) == sorted(saved) and all(
                    result[v][0] == p[0] and (not p[0] or (abs(result[v][1] - p[1]) <= 6e-4 and
                                                           abs(result[v][2] - p[2]) <= 6e-4))
                    for v, p in saved.items())
            wait_for(same_as_saved, 30, "the restarted merger's full result on the camera robot")
        finally:
            camera.stop()

    def test_7_reset_and_start_fresh_forget_the_journal(self):
        name, prefix = "reset_merger", self.prefix + "X_"
        journal = self.tmp / (name + ".journal")
        status_topic = Latest("/%s/overlap" % name, DiagnosticArray)
        merger = self.start_merger(name, prefix)
        camera = Camera(self.office / "appearance_cam", prefix, session=321)
        try:
            wait_for(lambda: decided(status_topic.message, "cam", 250), 30, "250 vertices of cam")
        finally:
            camera.stop()
        self.assertEqual(len(journal.read_text().splitlines()), 250)
        reply = rospy.ServiceProxy("/%s/reset" % name, Trigger)()
        self.assertTrue(reply.success, reply.message)
        self.assertIn("250 camera vertices forgotten", reply.message)
        self.assertEqual(journal.read_text(), "")
        self.assertEqual(merger.save(self.tmp / "save_reset"), {})
        merger.kill()
        merger.start()
        status_topic.message = None
        self.assertEqual(merger.save(self.tmp / "save_reset_restart"), {})
        self.assertIn("replayed 0 vertices: journal %s is empty" % journal, pathlib.Path(merger.log).read_text())

        # A new run journals again; ~start_fresh drops it at the next start instead of replaying it.
        camera = Camera(self.office / "appearance_cam", prefix, session=654)
        try:
            wait_for(lambda: decided(status_topic.message, "cam", 250), 30, "250 vertices after the reset")
        finally:
            camera.stop()
        self.assertEqual(len(journal.read_text().splitlines()), 250)
        merger.kill()
        rospy.set_param("/%s/start_fresh" % name, True)
        try:
            merger.start()
        finally:
            rospy.delete_param("/%s/start_fresh" % name)
        self.assertEqual(journal.read_text(), "")
        self.assertEqual(merger.save(self.tmp / "save_fresh"), {})
        self.assertIn("started fresh (~start_fresh): journal %s emptied" % journal,
                      pathlib.Path(merger.log).read_text())

    def test_8_wifi_map_updates_extend_the_held_map(self):
        """A grid robot's wifi_map_updates are appended to its whole wifi_map: the grown map is
        extended (not trained again), an update that repeats held scans adds nothing, and an
        update that comes before the whole map it follows waits for it."""
        name, ns = "update_merger", "/updating_robot"
        whole = wifi_map_message(self.office / "grid_a" / "wifi.csv", "a")
        whole.header.frame_id = ns[1:] + "/map"
        head = len(whole.scans) * 95 // 100
        rest = whole.scans[head:]
        whole.scans = whole.scans[:head]
        map_pub = rospy.Publisher(ns + "/map", OccupancyGrid, queue_size=1, latch=True)
        wifi_pub = rospy.Publisher(ns + "/wifi_map", WifiMap, queue_size=1, latch=True)
        updates_pub = rospy.Publisher(ns + "/wifi_map_updates", WifiMapUpdate, queue_size=16)
        status = Latest("/%s/status" % name, DiagnosticArray)
        rospy.set_param("/%s/discovery_period" % name, 0.0)  # only this robot's map trains
        merger = self.start_merger(name, self.prefix + "U", grid_robots=[ns[1:] + "=a"])
        wait_for(lambda: updates_pub.get_num_connections() > 0, 20, "the merger on wifi_map_updates")

        def engine(key):
            array = status.message
            entry = next((s for s in array.status if s.name == "merger: engine"), None) if array else None
            return int(value(entry, key)) if entry is not None else -1

        def update(first, scans):
            return WifiMapUpdate(header=whole.header, map_name="a", first_scan=first, scans=scans)

        # The update after the first half of the rest comes first: held until it follows.
        # (Sent again until ~status shows it held: rospy may lose a message published as its
        # first subscriber connects; a repeated update replaces the one held.)
        half = len(rest) // 2
        wait_for(lambda: engine("wifi map updates held") == 0, 20, "the merger's ~status")
        for attempt in range(10):
            updates_pub.publish(update(head + half, rest[half:]))
            try:
                wait_for(lambda: engine("wifi map updates held") == 1, 2, "the early update held")
                break
            except AssertionError:
                pass
        print("early update held after %d publication(s)" % (attempt + 1))
        self.assertEqual(engine("wifi map updates held"), 1)
        grid = grid_message(self.office / "grid_a", frame=ns[1:] + "/map")
        map_pub.publish(grid)
        wifi_pub.publish(whole)
        wait_for(lambda: engine("trainings") >= 1, 60, "the whole map trained")
        self.assertEqual(engine("scans appended"), 0)
        updates_pub.publish(update(head, rest[:half]))
        try:
            wait_for(lambda: engine("scans appended") == len(rest), 30, "both updates appended")
        except AssertionError as error:
            raise AssertionError("%s; ~status: %s" % (error, status.message)) from None
        wait_for(lambda: engine("extensions") >= 1, 30, "the grown map extended")
        updates_pub.publish(update(head, rest[:half]))  # nothing new in it
        time.sleep(1.0)
        self.assertEqual(engine("scans appended"), len(rest))
        self.assertEqual(engine("wifi map updates"), 2)
        self.assertEqual(engine("wifi map updates held"), 0)
        self.assertEqual(engine("trainings"), 1, "extended, not trained again: %s" % {
            key: engine(key) for key in ("trainings", "extensions", "trainings skipped", "errors")})
        self.assertEqual(engine("ros input errors"), 0)
        merger.stop()

    def test_6_bad_bounds_stop_the_node_naming_the_parameter(self):
        for params, named in [({"lcm_max_held_total": 0}, "~lcm_max_held_total"),
                              ({"lcm_max_held_per_stream": 5000}, "~lcm_max_held_per_stream"),
                              ({"max_wifi_map_scans": "many"}, "~max_wifi_map_scans")]:
            ns = "/bounds_merger"
            if rospy.has_param(ns):
                rospy.delete_param(ns)
            rospy.set_param(ns + "/journal", str(self.tmp / "bounds.journal"))
            for key, value in params.items():
                rospy.set_param(ns + "/" + key, value)
            run = subprocess.run([executable("merger_node"), "__name:=bounds_merger"], capture_output=True,
                                 text=True, timeout=60)
            self.assertNotEqual(run.returncode, 0)
            self.assertIn("parameter " + named, run.stdout + run.stderr)


if __name__ == "__main__":
    rostest.rosrun(PKG, "merger_live", MergerLiveTest)
