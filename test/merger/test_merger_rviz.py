#!/usr/bin/python3
"""rostest of the saved rviz configuration (rviz/merger.rviz, docs/merger.md "rviz"): merger_node
(named merger, as the config's topics want) with ONE grid robot and a camera robot over LCM
(loopback, ttl=0, a channel prefix of its own) from `wmm gen` data; once ~map and ~markers (with
the grid map's name) are out, rviz runs the config under Xvfb (xvfb-run) and must subscribe both
topics, still run at the end, log no error and no TF / fixed frame warning (its output and its
/rosout; Mesa's GLSL complaint about rviz's map shaders aside), and show the merged map in its
initial view (Xvfb's screen, kept in a file by -fbdir, read by scripts/wmm_xwd_png).
WMM_RVIZ_TEST_SCREENSHOT=FILE.png keeps that screen."""

import importlib.machinery
import importlib.util
import os
import pathlib
import re
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import cv2
import numpy
import rosgraph
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from visualization_msgs.msg import Marker, MarkerArray
from wifi_map_merge.msg import WifiMap

PKG = "wifi_map_merge"
NAME = "merger"  # rviz/merger.rviz shows /merger/map and /merger/markers
RVIZ = "wmm_rviz_test"
OBSERVE_S = 15.0  # wall time rviz runs the config once it subscribed (not a threshold)
HERE = pathlib.Path(__file__).resolve().parent
_loader = importlib.machinery.SourceFileLoader(
    "merger_live_support", str(HERE / "merger_live_support.py"))
live = importlib.util.module_from_spec(importlib.util.spec_from_loader(_loader.name, _loader))
_loader.exec_module(live)
_xwd_loader = importlib.machinery.SourceFileLoader("wmm_xwd_png", str(live.SOURCE / "scripts" / "wmm_xwd_png"))
XWD = importlib.util.module_from_spec(importlib.util.spec_from_loader(_xwd_loader.name, _xwd_loader))
_xwd_loader.exec_module(XWD)

# What rviz must not say: errors of any kind, and warnings about tf or the fixed frame (what a
# display with a frame that does not exist, or a missing fixed frame, prints).
BAD_LINE = re.compile(r"\[ *ERROR\]|\[ *FATAL\]|No map received|Status: Error|"
                      r"\[ *WARN\].*(tf|TF|[Ff]rame|[Tt]ransform)")

# Mesa's GLSL linker complains about rviz's own shaders of the Map display (rviz logs it as an
# ERROR; the map is drawn all the same): that one message is not rviz failing.
GLSL_NOISE = re.compile(r"\[ *ERROR\][^\n]*rviz/glsl\d+/\S+\.vert\n\S+\.frag\n GLSL link result : \n"
                        r"active samplers with a different type refer to the same texture image unit")
# The Map display's colours at the config's alpha (0.7) over its background (48, 48, 48), BGR:
# rviz's "map" palette gives free cells 255 and unknown ones (112, 137, 134) RGB.
FREE_BGR, UNKNOWN_BGR = (192, 192, 192), (108, 110, 92)
MIN_MAP_PIXELS = 10000  # of each: the map is in view (some 80 000 free and 200 000 unknown when framed)


def pixels_of(screen, bgr):
    return int(numpy.count_nonzero(numpy.all(numpy.abs(screen.astype(int) - bgr) <= 3, axis=2)))


def subscribers(topic):
    state = rosgraph.Master("/" + RVIZ + "_probe").getSystemState()
    return next((nodes for name, nodes in state[1] if name == topic), [])


def stop(process):
    """rviz (the child of xvfb-run) interrupted, so that xvfb-run then stops Xvfb; whatever is
    left of the process group killed."""
    if process.poll() is None:
        children = subprocess.run(["pgrep", "-P", str(process.pid), "-x", "rviz"], capture_output=True,
                                  text=True).stdout.split()
        for pid in children:
            os.kill(int(pid), signal.SIGINT)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.wait()


class MergerRvizTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("merger_rviz_test")
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="wmm_merger_rviz_"))
        office = cls.tmp / "office"
        live.wmm("gen", "--world", "office", "--seed", "1", "--out", office)
        grid = live.grid_message(office / "grid_a")
        wifi = live.wifi_map_message(office / "grid_a" / "wifi.csv", "a")
        cls.publishers = [rospy.Publisher("/grid_robot/map", OccupancyGrid, queue_size=1, latch=True),
                          rospy.Publisher("/grid_robot/wifi_map", WifiMap, queue_size=1, latch=True)]
        cls.publishers[0].publish(grid)
        cls.publishers[1].publish(wifi)
        cls.map = live.Latest("/%s/map" % NAME, OccupancyGrid)
        cls.markers = live.Latest("/%s/markers" % NAME, MarkerArray, keep=True)
        cls.log = live.Latest("/rosout", Log, keep=True)
        prefix = "R%d_" % os.getpid()
        ns = "/" + NAME
        rospy.set_param(ns + "/grid_robots", ["grid_robot=a"])  # one grid robot
        rospy.set_param(ns + "/discovery_period", 0.0)
        rospy.set_param(ns + "/lcm_url", live.URL)
        rospy.set_param(ns + "/lcm_channel_prefix", prefix)
        rospy.set_param(ns + "/journal", str(cls.tmp / "merger.journal"))
        cls.merger_log = open(cls.tmp / "merger.log", "w")
        cls.merger = subprocess.Popen([live.executable("merger_node"), "__name:=" + NAME],
                                      stdout=cls.merger_log, stderr=subprocess.STDOUT)
        rospy.wait_for_service(ns + "/save_map", timeout=30)
        cls.camera = live.Camera(office / "appearance_cam", prefix)
        cls.rviz = None

    @classmethod
    def tearDownClass(cls):
        if cls.rviz is not None:
            stop(cls.rviz)
        cls.camera.stop()
        cls.merger.terminate()
        cls.merger.wait(timeout=20)
        cls.merger_log.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def names(self):
        return [m for array in list(self.markers.all) for m in array.markers
                if m.ns == "names" and m.action == Marker.ADD]

    def test_rviz_runs_the_config_without_errors(self):
        live.wait_for(lambda: self.map.message is not None, 60, "the merged grid on ~map")
        live.wait_for(lambda: self.names(), 60, "the grid map's name on ~markers")
        self.assertEqual([m.text for m in self.names()][-1], "a")
        config = live.SOURCE / "rviz" / "merger.rviz"
        output = open(self.tmp / "rviz.log", "w")
        # Its own process group: xvfb-run, Xvfb and rviz go together at the end.
        type(self).rviz = subprocess.Popen(
            ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24 -fbdir %s" % self.tmp, "rviz", "-d", str(config),
             "__name:=" + RVIZ], stdout=output, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            live.wait_for(lambda: self.rviz.poll() is not None or (
                "/" + RVIZ in subscribers("/%s/map" % NAME) and
                "/" + RVIZ in subscribers("/%s/markers" % NAME)), 60,
                "rviz subscribed to ~map and ~markers")
            self.assertIsNone(self.rviz.poll(), "rviz exited early: %s" % self.read(output))
            time.sleep(OBSERVE_S)
            self.assertIsNone(self.rviz.poll(), "rviz exited early: %s" % self.read(output))
            text = self.read(output)  # before it is stopped (losing X, it aborts)
            screen = XWD.read_xwd(str(self.tmp / "Xvfb_screen0"))
            if os.environ.get("WMM_RVIZ_TEST_SCREENSHOT"):
                cv2.imwrite(os.environ["WMM_RVIZ_TEST_SCREENSHOT"], screen)
        finally:
            stop(self.rviz)
        self.assertIn("rviz version", text, "rviz did not start: %s" % text)
        bad = [line for line in GLSL_NOISE.sub("", text).splitlines() if BAD_LINE.search(line)]
        self.assertEqual(bad, [], "rviz's output:\n%s" % text)
        from_rviz = ["%d %s" % (m.level, m.msg) for m in list(self.log.all) if m.name == "/" + RVIZ
                     and not GLSL_NOISE.search("[ERROR] " + m.msg)
                     and (m.level >= Log.ERROR or (m.level == Log.WARN and BAD_LINE.search("[ WARN] " + m.msg)))]
        self.assertEqual(from_rviz, [])
        # The initial view frames the merged map: its free and unknown cells fill the screen.
        self.assertGreater(pixels_of(screen, FREE_BGR), MIN_MAP_PIXELS)
        self.assertGreater(pixels_of(screen, UNKNOWN_BGR), MIN_MAP_PIXELS)

    def read(self, output):
        output.flush()
        return (self.tmp / "rviz.log").read_text()


if __name__ == "__main__":
    rostest.rosrun(PKG, "merger_rviz", MergerRvizTest)
