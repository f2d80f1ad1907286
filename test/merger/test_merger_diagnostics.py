#!/usr/bin/python3
"""rostest of the merger's /diagnostics and runtime knobs (docs/merger.md, "Diagnostics" and
"Runtime knobs"): two grid robots (one of another building, so it cannot be aligned) and a
camera robot over LCM (loopback, ttl=0, a channel prefix of its own); the statuses on
/diagnostics with their names and levels; knobs changed through dynamic_reconfigure's client,
their effect seen, and a value out of range refused."""

import importlib.machinery
import importlib.util
import os
import pathlib
import shutil
import subprocess
import tempfile
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from visualization_msgs.msg import MarkerArray
from wifi_map_merge.msg import WifiMap

PKG = "wifi_map_merge"
NAME = "diag_merger"
HERE = pathlib.Path(__file__).resolve().parent
# The live test's helpers: datasets, grid and WiFi map messages, the camera robot over LCM.
_loader = importlib.machinery.SourceFileLoader(
    "merger_live_support", str(HERE / "merger_live_support.py"))
live = importlib.util.module_from_spec(importlib.util.spec_from_loader(_loader.name, _loader))
_loader.exec_module(live)

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class Diagnostics:
    """The newest status of each name on /diagnostics, and every one seen."""

    def __init__(self):
        self.latest, self.seen = {}, []
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self.on, queue_size=100)

    def on(self, array):
        for status in array.status:
            self.latest[status.name] = status
            self.seen.append(status)

    def get(self, task):
        return self.latest.get("%s: %s" % (NAME, task))


def values(status):
    return {kv.key: kv.value for kv in status.values} if status else {}


class MergerDiagnosticsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("merger_diagnostics_test")
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="wmm_merger_diag_"))
        office, hall = cls.tmp / "office", cls.tmp / "hall"
        live.wmm("gen", "--world", "office", "--seed", "1", "--out", office)
        live.wmm("gen", "--world", "hall", "--seed", "2", "--out", hall)
        cls.publishers = []
        for ns, folder, name in (("grid_robot", office, "a"), ("grid_robot_b", hall, "b")):
            grid = live.grid_message(folder / "grid_a")
            grid.header.frame_id = ns + "/map"
            wifi = live.wifi_map_message(folder / "grid_a" / "wifi.csv", name)
            wifi.header.frame_id = ns + "/map"
            map_pub = rospy.Publisher("/%s/map" % ns, OccupancyGrid, queue_size=1, latch=True)
            wifi_pub = rospy.Publisher("/%s/wifi_map" % ns, WifiMap, queue_size=1, latch=True)
            map_pub.publish(grid)
            wifi_pub.publish(wifi)
            cls.publishers += [map_pub, wifi_pub]
        cls.diagnostics = Diagnostics()
        cls.overlap = live.Latest("/%s/overlap" % NAME, DiagnosticArray)
        cls.markers = live.Latest("/%s/markers" % NAME, MarkerArray, keep=True)
        cls.log = live.Latest("/rosout", Log, keep=True)
        prefix = "D%d_" % os.getpid()
        ns = "/" + NAME
        rospy.set_param(ns + "/grid_robots", ["grid_robot=a", "grid_robot_b=b"])
        rospy.set_param(ns + "/discovery_period", 0.0)
        # Else the root is the map that comes first, and b's may (a CI run's did).
        rospy.set_param(ns + "/root_map", "a")
        rospy.set_param(ns + "/lcm_url", live.URL)
        rospy.set_param(ns + "/lcm_channel_prefix", prefix)
        rospy.set_param(ns + "/journal", str(cls.tmp / "merger.journal"))
        rospy.set_param(ns + "/diagnostics_period", 0.25)
        cls.merger_log = open(cls.tmp / "merger.log", "w")
        cls.merger = subprocess.Popen([live.executable("merger_node"), "__name:=" + NAME],
                                      stdout=cls.merger_log, stderr=subprocess.STDOUT)
        rospy.wait_for_service(ns + "/save_map", timeout=30)
        cls.camera = live.Camera(office / "appearance_cam", prefix)

    @classmethod
    def tearDownClass(cls):
        cls.camera.stop()
        cls.merger.terminate()
        cls.merger.wait(timeout=20)
        cls.merger_log.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def wait_for_status(self, task, predicate, what, timeout=60):
        live.wait_for(lambda: predicate(self.diagnostics.get(task)), timeout,
                      "%s: %s (last: %s)" % (task, what, self.diagnostics.get(task)))
        return self.diagnostics.get(task)

    def test_1_statuses_on_diagnostics(self):
        # Each appearance map as on ~overlap, once its 250 vertices are decided. The hall's map
        # may train first: until the office's does, the decision is "none", so wait for one that
        # names a grid map.
        def decided_in_a_map():
            status = live.status_of(self.overlap.message, "cam")
            return (live.decided(self.overlap.message, "cam", 250)
                    and live.value(status, "decision") != "none")
        live.wait_for(decided_in_a_map, 60, "cam decided inside a grid map")
        # The updater reports at its own period: wait for a report of a decided map (the
        # undecided one, before a grid map trains, also counts 250 vertices) that says what
        # ~overlap says now, of all 250 vertices (an earlier report, of fewer, can already name
        # the same decision).
        def as_latched(status):
            latched = live.status_of(self.overlap.message, "cam")
            return (status is not None and latched is not None
                    and values(status).get("vertices") == "250"
                    and values(status).get("decision") not in (None, "undecided")
                    and status.level == latched.level
                    and values(status).get("decision") == values(latched).get("decision"))
        cam = self.wait_for_status("appearance map cam", as_latched, "as on ~overlap")
        self.assertEqual(values(cam)["vertices"], "250")
        self.assertEqual(cam.hardware_id, "cam")
        self.assertIn("a", values(cam)["decision"])
        # The root grid map is aligned; the other building's cannot be: WARN.
        grid_a = self.wait_for_status("grid map a", lambda s: s is not None, "present")
        self.assertEqual(grid_a.level, OK, grid_a.message)
        self.assertEqual(values(grid_a)["aligned"], "true")
        grid_b = self.wait_for_status("grid map b", lambda s: s is not None, "present")
        self.assertEqual(grid_b.level, WARN, grid_b.message)
        self.assertEqual(values(grid_b)["aligned"], "false")
        vertices = self.wait_for_status("vertices", lambda s: values(s).get("merged") == "250",
                                        "250 merged")
        self.assertEqual(vertices.level, OK, vertices.message)
        self.assertEqual(values(vertices)["rejected"], "0")
        # Latency of the vertices published in some report's window.
        live.wait_for(lambda: any(s.name == NAME + ": latency" and int(values(s)["samples"]) > 0
                                  for s in list(self.diagnostics.seen)), 30, "a latency sample")
        engine = self.diagnostics.get("engine")
        self.assertEqual(engine.level, OK, engine.message)
        self.assertEqual(engine.hardware_id, "merger")
        # Once every vertex is merged and nothing comes, the publications are idle, not broken.
        rate = self.wait_for_status("merged publications",
                                    lambda s: s is not None and "idle" in s.message, "idle")
        self.assertEqual(rate.level, OK)
        self.assertEqual(self.diagnostics.get("merged map").level, OK)
        self.assertEqual(self.diagnostics.get("runtime parameters").level, OK)

    def test_2_knobs_through_dynamic_reconfigure(self):
        client = dynamic_reconfigure.client.Client("/" + NAME, timeout=30)
        config = client.get_configuration(timeout=10)
        self.assertEqual(config["vertex_scale"], 0.25)
        self.assertEqual(config["min_train_interval"], 2.0)

        # The marker scale, in force at the next merge (one is queued at once).
        self.markers.all.clear()
        config = client.update_configuration({"vertex_scale": 0.6})
        self.assertEqual(config["vertex_scale"], 0.6)
        live.wait_for(lambda: any(m.ns == "vertices/a" and abs(m.scale.x - 0.6) < 1e-9
                                  for array in list(self.markers.all) for m in array.markers),
                      30, "markers of scale 0.6")

        # The overlap threshold's quantile: every grid map is trained again.
        trainings = int(values(self.diagnostics.get("engine"))["trainings"])
        client.update_configuration({"boundary_quantile": 0.6, "smoothing_strength": 0.5})
        self.wait_for_status("engine", lambda s: int(values(s)["trainings"]) == trainings + 2,
                             "both grid maps trained again")
        in_force = self.wait_for_status("runtime parameters",
                                        lambda s: values(s).get("boundary_quantile") == "0.6",
                                        "the new quantile in force")
        self.assertEqual(values(in_force)["smoothing_strength"], "0.5")

        # Out of range: refused whole, named, nothing changed.
        config = client.update_configuration({"min_merge_interval": -1.0, "vertex_scale": 0.3})
        self.assertEqual(config["min_merge_interval"], 0.0)
        self.assertEqual(config["vertex_scale"], 0.6)
        refused = self.wait_for_status("runtime parameters", lambda s: s.level == WARN, "WARN")
        self.assertIn("parameter ~min_merge_interval", refused.message)
        self.assertEqual(values(refused)["min_merge_interval"], "0")
        live.wait_for(lambda: any("refused" in m.msg and "~min_merge_interval" in m.msg
                                  for m in list(self.log.all) if m.name == "/" + NAME),
                      10, "the refusal in the log")
        config = client.update_configuration({"boundary_quantile": 1.5})
        self.assertEqual(config["boundary_quantile"], 0.6)

        # A good change clears the warning.
        client.update_configuration({"min_merge_interval": 0.5})
        accepted = self.wait_for_status("runtime parameters", lambda s: s.level == OK, "OK again")
        self.assertEqual(values(accepted)["min_merge_interval"], "0.5")


if __name__ == "__main__":
    rostest.rosrun(PKG, "merger_diagnostics", MergerDiagnosticsTest)
