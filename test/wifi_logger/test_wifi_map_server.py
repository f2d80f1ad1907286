#!/usr/bin/python3
"""rostest of wifi_map_server (test/wifi_logger/wifi_map_server.test): the launch file serves
test/data/wifi_map_server/grid_small in namespace `saved`; the test checks the latched map and
wifi_map against the folder's files, and starts the node itself on malformed folders, which it
must refuse with a message naming the file and the field. It also starts wifi_logger with bad
parameters, which must be refused naming the parameter."""

import csv
import pathlib
import shutil
import subprocess
import tempfile
import threading
import unittest

import rospkg
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from wifi_map_merge.msg import WifiMap

PKG = "wifi_map_merge"
DATA = pathlib.Path(rospkg.RosPack().get_path(PKG)) / "test" / "data" / "wifi_map_server"


def executable(name):
    found = subprocess.run(["catkin_find", "--first-only", "--libexec", PKG, name], capture_output=True,
                           text=True).stdout.strip()
    if not found:
        raise RuntimeError("%s is not built" % name)
    return found


def latched(topic, kind):
    """The first message on a latched topic (a liveness bound, not a timing check)."""
    got = threading.Event()
    box = []

    def keep(msg):
        box.append(msg)
        got.set()

    sub = rospy.Subscriber(topic, kind, keep)
    got.wait(60.0)
    sub.unregister()
    return box[0] if box else None


def refusal(folder):
    """Runs wifi_map_server on `folder`; returns (exit status, everything it printed)."""
    run = subprocess.run([executable("wifi_map_server"), "__name:=wifi_map_server_refusal",
                          "_directory:=%s" % folder], capture_output=True, text=True, timeout=120)
    return run.returncode, run.stdout + run.stderr


class WifiMapServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("wifi_map_server_test")

    def test_serves_the_folder_as_latched_map_and_wifi_map(self):
        grid = latched("/saved/map", OccupancyGrid)
        self.assertIsNotNone(grid, "no map on /saved/map")
        self.assertEqual(grid.header.frame_id, "map")
        self.assertEqual((grid.info.width, grid.info.height), (8, 5))
        self.assertAlmostEqual(grid.info.resolution, 0.5)
        self.assertAlmostEqual(grid.info.origin.position.x, -1.0)
        self.assertAlmostEqual(grid.info.origin.position.y, 2.0)
        self.assertEqual(list(grid.data[:8]), [100] * 8)  # grid row 0: the wall (the image's bottom)
        self.assertEqual(grid.data[4 * 8 + 7], -1)
        self.assertEqual(grid.data[1 * 8 + 3], 0)

        wifi = latched("/saved/wifi_map", WifiMap)
        self.assertIsNotNone(wifi, "no wifi_map on /saved/wifi_map")
        self.assertEqual(wifi.map_name, "small")
        self.assertEqual(wifi.header.frame_id, "map")
        with open(DATA / "grid_small" / "wifi.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        stamps = sorted({float(r["stamp"]) for r in rows})
        self.assertEqual([round(s.stamp.to_sec(), 3) for s in wifi.scans], stamps)
        for scan in wifi.scans:
            mine = [r for r in rows if float(r["stamp"]) == round(scan.stamp.to_sec(), 3)]
            self.assertAlmostEqual(scan.x, float(mine[0]["x"]))
            self.assertAlmostEqual(scan.y, float(mine[0]["y"]))
            self.assertEqual([(a.bssid, a.rssi) for a in scan.access_points],
                             [(r["bssid"], float(r["rssi"])) for r in mine])
            self.assertLess(scan.cluster, len(wifi.cluster_centroids))

    def test_refuses_a_malformed_map_yaml_naming_the_file_and_the_key(self):
        status, output = refusal(DATA / "grid_bad")
        self.assertNotEqual(status, 0, output)
        self.assertIn("grid_bad/map.yaml", output)
        self.assertIn("resolution", output)

    def test_refuses_a_malformed_wifi_csv_naming_the_file_and_the_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            folder = pathlib.Path(tmp) / "grid_broken"
            shutil.copytree(DATA / "grid_small", folder)
            text = (folder / "wifi.csv").read_text().splitlines()
            text[3] = text[3].replace(",-68", ",3")
            (folder / "wifi.csv").write_text("\n".join(text) + "\n")
            status, output = refusal(folder)
        self.assertNotEqual(status, 0, output)
        self.assertIn("grid_broken/wifi.csv:4", output)
        self.assertIn("rssi", output)

    def test_refuses_a_missing_directory_parameter(self):
        run = subprocess.run([executable("wifi_map_server"), "__name:=wifi_map_server_no_dir"],
                             capture_output=True, text=True, timeout=120)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("~directory", run.stdout + run.stderr)

    def test_wifi_logger_refuses_bad_parameters_naming_them(self):
        # A node name of its own per run: private parameters stay on the master after a node.
        for run_number, (setting, named) in enumerate([("_jump_distance:=-1", "~jump_distance"), ("_map_frame:=/map", "~map_frame"),
                               ("_tf_cache_time:=abc", "~tf_cache_time"), ("_map_name:=Lab", "~map_name"),
                               ("_odom_frame:=base_link", "three different frames")]):
            run = subprocess.run([executable("wifi_logger"), "__name:=wifi_logger_refusal_%d" % run_number,
                                  setting],
                                 capture_output=True, text=True, timeout=120)
            self.assertNotEqual(run.returncode, 0, setting)
            self.assertIn(named, run.stdout + run.stderr, setting)


if __name__ == "__main__":
    rostest.rosrun(PKG, "wifi_map_server", WifiMapServerTest)
