#!/usr/bin/env python3
"""Fleet load benchmark (bench/fleet.sh): one merger_node, GRID grid robots whose WiFi maps
grow while CAMERAS simulated camera robots (separate processes, bench/fleet_camera.py) each send
an appearance map's vertices over LCM at RATE Hz. Own roscore on a free port, LCM on loopback
(ttl=0) with a channel prefix of its own.

usage: fleet.py --datasets DIR1,DIR2,... --cameras N [--grid 5] [--rate 2] [--out DIR]
  DIRk: `wmm gen` datasets; grid robot k serves DIR(k)/grid_a/wifi.csv, camera robot k sends
  DIR(k mod len)/appearance_cam.
Prints one line of figures:
  vertices sent / received by the merger (lcm delivered) / merged (engine vertices); lost;
  receipt -> publication latency of the merger (its ~status: p50, p95, max over its last 2000
  vertices); camera-side latency (publication -> first result holding the vertex: p50, p95,
  max; includes the result period); merger CPU seconds and peak RSS; retraining lag (from the
  last growth of the WiFi maps to the ~status whose training count covers it)."""
import argparse
import csv
import json
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import yaml

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from wifi_map_merge.msg import LocatedWifiScan, WifiAccessPoint, WifiMap, WifiMapUpdate

ROOT = pathlib.Path(__file__).resolve().parents[1]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def executable(name):
    found = subprocess.run(["catkin_find", "--first-only", "--libexec", "wifi_map_merge", name],
                           capture_output=True, text=True).stdout.strip()
    if not found:
        sys.exit("fleet.py: %s is not built (source devel/setup.bash)" % name)
    return found


def read_scans(path):
    """wifi.csv of a grid robot as [(stamp, x, y, [(bssid, rssi)])] in file order."""
    scans = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            scans.setdefault((r["stamp"], r["x"], r["y"]), []).append((r["bssid"], float(r["rssi"])))
    return [(float(s), float(x), float(y), aps) for (s, x, y), aps in scans.items()]


def wifi_map(name, scans, first=None):
    """The whole WifiMap of `scans`, or (first given) the WifiMapUpdate of them after `first`."""
    message = WifiMap(map_name=name) if first is None else WifiMapUpdate(map_name=name, first_scan=first)
    message.header.frame_id = name + "/map"
    message.header.stamp = rospy.Time.now()
    for stamp, x, y, aps in scans:
        message.scans.append(LocatedWifiScan(
            stamp=rospy.Time.from_sec(stamp), x=x, y=y,
            access_points=[WifiAccessPoint(bssid=b, rssi=r) for b, r in aps]))
    return message


class StatusWatch:
    """The merger's latest engine status, and when its training count last grew."""

    def __init__(self, topic):
        self.values, self.trainings_grew_at, self.trainings = {}, None, -1
        rospy.Subscriber(topic, DiagnosticArray, self.on)

    def on(self, array):
        for status in array.status:
            if status.name == "merger: engine":
                values = {kv.key: kv.value for kv in status.values}
                trainings = int(values.get("trainings", "0"))
                if trainings > self.trainings:
                    self.trainings, self.trainings_grew_at = trainings, time.monotonic()
                self.values = values


def quantiles(values):
    values = sorted(values)
    if not values:
        return "n/a"
    pick = lambda q: values[min(len(values) - 1, int(q * len(values)))]
    return "p50 %.0f p95 %.0f max %.0f ms" % (1e3 * pick(0.5), 1e3 * pick(0.95), 1e3 * values[-1])


def proc_figures(pid):
    """(CPU seconds, peak RSS MB) of a live process, from /proc."""
    fields = pathlib.Path("/proc/%d/stat" % pid).read_text().rsplit(")", 1)[1].split()
    cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    peak = 0
    for line in pathlib.Path("/proc/%d/status" % pid).read_text().splitlines():
        if line.startswith("VmHWM:"):
            peak = int(line.split()[1]) / 1024.0
    return cpu, peak


def start_merger(args, work, lcm_url, prefix):
    ns = "/fleet_merger"
    rospy.set_param(ns + "/grid_robots", ["/fleet/g%d=g%d" % (k, k) for k in range(args.grid)])
    rospy.set_param(ns + "/align_grid_maps", False)  # the load is the camera path and training
    rospy.set_param(ns + "/lcm_url", lcm_url)
    rospy.set_param(ns + "/lcm_channel_prefix", prefix)
    # A journal left by an earlier run into the same folder would be replayed and counted.
    for old in work.glob("merger.journal*"):
        old.unlink()
    rospy.set_param(ns + "/journal", str(work / "merger.journal"))
    rospy.set_param(ns + "/diagnostics_period", 0.25)
    for assignment in args.param:  # NAME=VALUE, as YAML
        name, value = assignment.split("=", 1)
        rospy.set_param(ns + "/" + name, yaml.safe_load(value))
    log = open(work / "merger.log", "w")
    process = subprocess.Popen([executable("merger_node"), "__name:=fleet_merger"],
                               stdout=log, stderr=subprocess.STDOUT)
    rospy.wait_for_service(ns + "/save_map", timeout=120)
    return process, log


def run(args, work):
    rospy.init_node("fleet_bench", disable_signals=True)
    datasets = [pathlib.Path(d) for d in args.datasets.split(",")]
    lcm_url = "udpm://239.255.76.67:%d?ttl=0" % free_port()
    prefix = "FLEET%d_" % os.getpid()
    merger, log = start_merger(args, work, lcm_url, prefix)
    watch = StatusWatch("/fleet_merger/status")
    # Grid robots: 60 % of each WiFi map at once, then 10 % more every growth_period seconds,
    # as the scans added (wifi_map_updates, as grid_mapper sends them) or, with --whole-maps,
    # as the whole grown map.
    grids = []
    for k in range(args.grid):
        scans = read_scans(datasets[k % len(datasets)] / "grid_a" / "wifi.csv")
        publisher = rospy.Publisher("/fleet/g%d/wifi_map" % k, WifiMap, queue_size=1, latch=True)
        updates = rospy.Publisher("/fleet/g%d/wifi_map_updates" % k, WifiMapUpdate, queue_size=4)
        grids.append([publisher, scans, int(0.6 * len(scans)), updates])
    for k, (publisher, scans, shown, _) in enumerate(grids):
        publisher.publish(wifi_map("g%d" % k, scans[:shown]))
    if not args.whole_maps:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and any(g[3].get_num_connections() == 0 for g in grids):
            time.sleep(0.1)
    cameras = []
    for k in range(args.cameras):
        folder = datasets[k % len(datasets)] / "appearance_cam"
        out = work / ("camera%d.json" % k)
        cameras.append((out, subprocess.Popen(
            [sys.executable, str(ROOT / "bench" / "fleet_camera.py"), str(folder),
             "--robot", "cam%d" % k, "--url", lcm_url, "--prefix", prefix,
             "--rate", str(args.rate), "--out", str(out)])))
    last_growth = grown_at = time.monotonic()  # grown_at: the last time a map really grew
    while any(p.poll() is None for _, p in cameras):
        time.sleep(0.2)
        if time.monotonic() - last_growth >= args.growth_period:
            for k, grid in enumerate(grids):
                publisher, scans, shown, updates = grid
                if shown < len(scans):
                    grid[2] = min(len(scans), shown + max(1, len(scans) // 10))
                    if args.whole_maps:
                        publisher.publish(wifi_map("g%d" % k, scans[:grid[2]]))
                    else:
                        updates.publish(wifi_map("g%d" % k, scans[shown:grid[2]], shown))
                    grown_at = time.monotonic()
            last_growth = time.monotonic()
    time.sleep(3.0)  # the last statuses, the last training
    cpu, peak = proc_figures(merger.pid)
    merger.send_signal(signal.SIGINT)
    merger.wait(timeout=30)
    log.close()
    report(args, cameras, watch, cpu, peak, grown_at)


def report(args, cameras, watch, cpu, peak, grown_at):
    sent = placed = resent = elsewhere = 0
    latencies = []
    for out, _ in cameras:
        result = json.loads(out.read_text()) if out.exists() else {"sent": 0, "placed": 0, "resent": 0, "latencies_s": []}
        sent += result["sent"]
        placed += result["placed"]
        resent += result["resent"]
        elsewhere += result.get("not_for_us", 0)
        latencies += result["latencies_s"]
    v = watch.values
    lag = (watch.trainings_grew_at - grown_at) if watch.trainings_grew_at else float("nan")
    print("fleet: %d grid robots, %d camera robots at %.1f Hz: vertices sent %d, received %s, merged %s, "
          "answered %d (lost %d), resent %d; merger receipt->publication p50 %s p95 %s max %s ms; "
          "camera-side %s; merger CPU %.1f s, peak RSS %.0f MB; retraining lag %.1f s (trainings %s, skipped %s, extended %s; "
          "wifi map updates %s, scans appended %s); "
          "messages for other robots dropped by the cameras %d" %
          (args.grid, args.cameras, args.rate, sent, v.get("lcm delivered", "?"), v.get("vertices", "?"),
           placed, sent - placed, resent, v.get("latency p50 ms", "?"), v.get("latency p95 ms", "?"),
           v.get("latency max ms", "?"), quantiles(latencies), cpu, peak, lag, v.get("trainings", "?"),
           v.get("trainings skipped", "?"), v.get("extensions", "?"), v.get("wifi map updates", "?"),
           v.get("scans appended", "?"), elsewhere))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--datasets", required=True)
    parser.add_argument("--cameras", type=int, default=10)
    parser.add_argument("--grid", type=int, default=5)
    parser.add_argument("--rate", type=float, default=2.0)
    parser.add_argument("--growth-period", type=float, default=10.0)
    parser.add_argument("--whole-maps", action="store_true",
                        help="grow the WiFi maps by sending them whole, not as wifi_map_updates")
    parser.add_argument("--param", action="append", default=[],
                        help="NAME=VALUE: a ~parameter of the merger (repeatable)")
    parser.add_argument("--out")
    args = parser.parse_args()
    work = pathlib.Path(args.out) if args.out else pathlib.Path(tempfile.mkdtemp(prefix="wmm_fleet_"))
    work.mkdir(parents=True, exist_ok=True)
    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    core = subprocess.Popen(["roscore", "-p", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            if subprocess.run(["rosparam", "list"], capture_output=True).returncode == 0:
                break
            time.sleep(0.2)
        run(args, work)
    finally:
        core.send_signal(signal.SIGINT)
        core.wait(timeout=30)
        if not args.out:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
