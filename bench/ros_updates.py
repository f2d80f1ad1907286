#!/usr/bin/python3
"""A grid robot's WiFi map grown by a few scans, through ROS, as the merger sees it:
wifi_map_server serves a saved grid folder without its last ADD scans (the latched whole
wifi_map), merger_node trains it, then the ADD scans arrive either as one WifiMapUpdate on
wifi_map_updates or as the whole grown map served again. Prints, for each way, the seconds from
its publication (the update's publish call; the second server's start, its reading of wifi.csv
included) until the merger's ~status shows the grown model merged, and the merger's peak RSS.

    bench/ros_updates.py GRID_DIR [--add 100] [--out DIR]

GRID_DIR is a grid_<name>/ folder (wifi.csv; map.yaml and its image, or those of --grid).
Needs a ROS master on ROS_MASTER_URI (bench/run.sh starts one) and the built workspace."""

import argparse
import csv
import os
import pathlib
import shutil
import subprocess
import sys
import time

import rospkg
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from wifi_map_merge.msg import LocatedWifiScan, WifiAccessPoint, WifiMapUpdate

NAME = "updates_merger"


def executable(name):
    for base in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        path = pathlib.Path(base) / "lib" / "wifi_map_merge" / name
        if path.is_file():
            return str(path)
    raise SystemExit("%s not found: source the workspace's setup.bash" % name)


def split_folder(grid_dir, grid_files, add, out):
    """out/head/grid_<name>: the folder without its last `add` scans; returns those scans
    (stamp, x, y, [(bssid, rssi)]) and the number of scans in the head."""
    rows = list(csv.reader(open(grid_dir / "wifi.csv", newline="")))
    header, rows = rows[0], rows[1:]
    keys = []
    for r in rows:
        key = tuple(r[:3])
        if not keys or keys[-1] != key:
            keys.append(key)
    tail_keys = set(keys[-add:])
    head = out / "head" / grid_dir.name
    head.mkdir(parents=True, exist_ok=True)
    with open(head / "wifi.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(r for r in rows if tuple(r[:3]) not in tail_keys)
    tail = {}
    for r in rows:
        if tuple(r[:3]) in tail_keys:
            tail.setdefault(tuple(r[:3]), []).append((r[3], float(r[4])))
    for name in ("map.yaml", "map.pgm"):
        shutil.copy(grid_files / name, head / name)
        if not (grid_dir / name).exists():
            shutil.copy(grid_files / name, grid_dir / name)
    return [(float(k[0]), float(k[1]), float(k[2]), tail[k]) for k in keys[-add:]], len(keys) - add


class Status:
    def __init__(self):
        self.values = {}
        rospy.Subscriber("/%s/status" % NAME, DiagnosticArray, self.on, queue_size=10)

    def on(self, array):
        for status in array.status:
            if status.name == "merger: engine":
                self.values = {kv.key: kv.value for kv in status.values}

    def get(self, key):
        return int(self.values.get(key, "-1"))

    def wait(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return time.monotonic()
            time.sleep(0.01)
        raise SystemExit("timed out waiting for " + what)


def start(args, log):
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)


def peak_rss_mb(pid):
    for line in open("/proc/%d/status" % pid):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024.0
    return 0.0


def run(way, options, tail, head_scans, out):
    """One merger: the head trained, then the tail by `way` ("update" or "whole")."""
    log = open(out / ("%s.log" % way), "w")
    ns = "/" + NAME
    rospy.set_param(ns + "/grid_robots", ["robot=a"])
    rospy.set_param(ns + "/max_wifi_map_scans", 10 * (head_scans + len(tail)))
    rospy.set_param(ns + "/diagnostics_period", 0.02)
    rospy.set_param(ns + "/discovery_period", 0.0)
    rospy.set_param(ns + "/lcm_url", "udpm://239.255.76.67:7667?ttl=0")
    rospy.set_param(ns + "/lcm_channel_prefix", "RU%d_" % os.getpid())
    rospy.set_param(ns + "/journal", str(out / ("%s.journal" % way)))
    rospy.set_param(ns + "/start_fresh", True)
    rospy.set_param(ns + "/align_grid_maps", options.align)
    if options.align_max_scans is not None:
        rospy.set_param(ns + "/alignment/max_scans", options.align_max_scans)
    elif rospy.has_param(ns + "/alignment/max_scans"):
        rospy.delete_param(ns + "/alignment/max_scans")
    for key, folder in (("/robot/wifi_map_server/directory", out / "head" / options.grid.name),
                        ("/robot/wifi_map_server/map_name", "a")):
        rospy.set_param(key, str(folder))
    server = start([executable("wifi_map_server"), "__ns:=/robot"], log)
    merger = start([executable("merger_node"), "__name:=" + NAME], log)
    status = Status()
    updates = rospy.Publisher("/robot/wifi_map_updates", WifiMapUpdate, queue_size=4)
    try:
        status.wait(lambda: status.get("trainings") >= 1 and updates.get_num_connections() > 0, 900,
                    "the head trained")
        time.sleep(2.0)
        merges = status.get("merges")
        if way == "update":
            message = WifiMapUpdate(map_name="a", first_scan=head_scans)
            message.header.frame_id = "map"
            for stamp, x, y, aps in tail:
                message.scans.append(LocatedWifiScan(
                    stamp=rospy.Time.from_sec(stamp), x=x, y=y,
                    access_points=[WifiAccessPoint(bssid=b, rssi=r) for b, r in aps]))
            sent = time.monotonic()
            updates.publish(message)
        else:
            server.terminate()
            server.wait()
            rospy.set_param("/robot/wifi_map_server/directory", str(options.grid))
            sent = time.monotonic()
            server = start([executable("wifi_map_server"), "__ns:=/robot"], log)
        done = status.wait(lambda: status.get("extensions") + status.get("trainings") >= 2 and
                           status.get("merges") > merges, 900, "the grown map merged")
        return done - sent, peak_rss_mb(merger.pid), status.get("extensions")
    finally:
        for process in (merger, server):
            process.terminate()
            process.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("grid", type=pathlib.Path)
    parser.add_argument("--add", type=int, default=100)
    parser.add_argument("--grid-files", type=pathlib.Path,
                        help="a folder with map.yaml and map.pgm when GRID has none")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("/tmp/wmm_ros_updates"))
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--no-align", dest="align", action="store_false",
                        help="~align_grid_maps false (no copy of the map for the WiFi alignment)")
    parser.add_argument("--align-max-scans", type=int,
                        help="~alignment/max_scans (0: the alignment holds the whole map)")
    parser.add_argument("--ways", default="update,whole")
    options = parser.parse_args()
    options.out.mkdir(parents=True, exist_ok=True)
    tail, head_scans = split_folder(options.grid, options.grid_files or options.grid, options.add,
                                    options.out)
    rospy.init_node("ros_updates_bench", anonymous=True)
    for repeat in range(options.repeat):
        for way in options.ways.split(","):
            seconds, rss, extensions = run(way, options, tail, head_scans, options.out)
            print("ros %s of %d scans to %d: grown map merged %.3f s after it was sent "
                  "(extended: %s), merger peak %.0f MB" % (way, len(tail), head_scans, seconds,
                                                            "yes" if extensions > 0 else "no", rss))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
