"""Helpers of the merger's live rostests (test_merger_live.py, test_merger_diagnostics.py):
`wmm gen` datasets, the grid robot's map and wifi_map messages, the latest message of a topic,
merger_node started, killed (SIGKILL) and restarted, and a camera robot over LCM (loopback
multicast, ttl=0, a channel prefix of its own) through scripts/wmm_lcm_send_dataset."""
import csv
import importlib.machinery
import importlib.util
import math
import pathlib
import signal
import subprocess
import sys
import threading
import time

import rospkg
import rospy
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import OccupancyGrid
from std_srvs.srv import Trigger
from wifi_map_merge.msg import LocatedWifiScan, WifiAccessPoint, WifiMap
from wifi_map_merge.srv import SaveMap
from wmm_maps import load_map

PKG = "wifi_map_merge"
URL = "udpm://239.255.76.67:7667?ttl=0"
SOURCE = pathlib.Path(rospkg.RosPack().get_path(PKG))


def executable(name):
    found = subprocess.run(["catkin_find", "--first-only", "--libexec", PKG, name], capture_output=True,
                           text=True).stdout.strip()
    if not found:
        raise RuntimeError("%s is not built" % name)
    return found


def wmm(*args):
    subprocess.run([executable("wmm")] + [str(a) for a in args], check=True, stdout=subprocess.DEVNULL)


def read_merged(path):
    """merged.csv -> {id: (map, x, y)}"""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {r["id"]: (r["map"], float(r["x"]) if r["map"] else None, float(r["y"]) if r["map"] else None)
            for r in rows}


def read_edges(folder):
    with open(folder / "edges.csv", newline="") as f:
        return [(int(r["source"]), int(r["target"])) for r in csv.DictReader(f)]


def grid_message(folder, frame="grid_robot/map"):
    """grid_<name>/map.yaml + its image as an OccupancyGrid, read as map_server reads it."""
    grid_map = load_map(str(folder / "map.yaml"))
    grid = OccupancyGrid()
    grid.header.frame_id = frame
    grid.info.resolution = grid_map.resolution
    grid.info.width, grid.info.height = grid_map.width, grid_map.height
    grid.info.origin.position.x, grid.info.origin.position.y = grid_map.origin[:2]
    grid.info.origin.orientation = Quaternion(0, 0, math.sin(grid_map.origin[2] / 2),
                                              math.cos(grid_map.origin[2] / 2))
    grid.data = grid_map.data
    return grid


def wifi_map_message(path, name):
    scans = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["stamp"], r["x"], r["y"])
            scans.setdefault(key, []).append(WifiAccessPoint(bssid=r["bssid"], rssi=float(r["rssi"])))
    message = WifiMap(map_name=name)
    message.header.frame_id = "grid_robot/map"
    for (stamp, x, y), aps in scans.items():
        message.scans.append(LocatedWifiScan(stamp=rospy.Time.from_sec(float(stamp)), x=float(x), y=float(y),
                                             access_points=aps))
    return message


class Latest:
    """The newest message of a topic, and every message when asked."""

    def __init__(self, topic, kind, keep=False):
        self.message, self.all, self.keep = None, [], keep
        self.sub = rospy.Subscriber(topic, kind, self.on, queue_size=5000)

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
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


def status_of(array, appearance_map):
    if array is None:
        return None
    for status in array.status:
        if status.hardware_id == appearance_map:
            return status
    return None


def value(status, key):
    return next((kv.value for kv in status.values if kv.key == key), None)


def decided(array, appearance_map, vertices):
    """The overlap status of a map is decided (a grid map is trained) and, unless vertices is 0,
    counts that many vertices."""
    status = status_of(array, appearance_map)
    return (status is not None and value(status, "decision") != "undecided" and
            (vertices == 0 or value(status, "vertices") == str(vertices)))


class Merger:
    """merger_node as a child process with its own parameters, journal and log."""

    def __init__(self, name, prefix, journal, log, grid_robots=("grid_robot=a",)):
        self.name, self.prefix, self.journal, self.log = name, prefix, journal, log
        self.grid_robots = list(grid_robots)
        self.process = None

    def start(self):
        ns = "/" + self.name
        rospy.set_param(ns + "/grid_robots", self.grid_robots)
        rospy.set_param(ns + "/lcm_url", URL)
        rospy.set_param(ns + "/lcm_channel_prefix", self.prefix)
        rospy.set_param(ns + "/journal", str(self.journal))
        rospy.set_param(ns + "/result_period", 0.3)
        self.log_file = open(self.log, "a")
        # stdbuf: line-buffered stdout, so that the log can be read while the node runs.
        self.process = subprocess.Popen(["stdbuf", "-oL", executable("merger_node"), "__name:=" + self.name],
                                        stdout=self.log_file,
                                        stderr=subprocess.STDOUT)
        rospy.wait_for_service(ns + "/save_map", timeout=30)

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()
        self.log_file.close()

    def stop(self):
        if self.process and self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()

    def save(self, directory):
        reply = rospy.ServiceProxy("/%s/save_map" % self.name, SaveMap)(str(directory))
        assert reply.success, reply.message
        return read_merged(pathlib.Path(directory) / "merged.csv")

    def merge_now(self):
        reply = rospy.ServiceProxy("/%s/merge_now" % self.name, Trigger)()
        assert reply.success, reply.message


def _load_send_script():
    loader = importlib.machinery.SourceFileLoader("wmm_lcm_send_dataset",
                                                  str(SOURCE / "scripts" / "wmm_lcm_send_dataset"))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


SEND = _load_send_script()  # its dataset reader; it also puts python/ (wmm_lcm) on sys.path
import lcm  # noqa: E402
import wmm_lcm  # noqa: E402


class Camera:
    """A camera robot in a thread: wmm_lcm.VertexSender publishes an appearance_<name>/ folder
    on LCM, then keeps answering resend requests (a burst of datagrams may lose some on
    loopback) and collecting results until stop()."""

    def __init__(self, folder, prefix, robot="cam", session=None, interval=0.0, held_back_from=None):
        vertices, self.edges = SEND.read_appearance(folder)
        self.vertices = [(v,) + vertices[v] for v in sorted(vertices)]
        # Vertices from id held_back_from on wait for release().
        self.held_back = [v for v in self.vertices if held_back_from is not None and v[0] >= held_back_from]
        self.vertices = self.vertices[:len(self.vertices) - len(self.held_back)]
        self.lc = lcm.LCM(URL)
        self.sender = wmm_lcm.VertexSender(self.lc, robot, session_id=session, channels=wmm_lcm.Channels(prefix),
                                           heartbeat_period=0.2, log=lambda text: None)
        self.interval = interval
        if not interval:
            for vertex in self.vertices:
                self.publish(vertex)
            self.vertices = []
        self.running = True
        self.thread = threading.Thread(target=self.loop)
        self.thread.start()

    def publish(self, vertex):
        vertex_id, stamp, readings = vertex
        self.sender.publish_vertex(vertex_id, stamp, readings, self.edges.get(vertex_id, []))

    def loop(self):
        next_vertex = time.monotonic()
        while self.running:
            if self.vertices and not self.interval:
                self.publish(self.vertices.pop(0))
                continue
            if self.vertices and time.monotonic() >= next_vertex:
                self.publish(self.vertices.pop(0))
                next_vertex += self.interval
            self.lc.handle_timeout(max(1, int(1000 * self.interval)) if self.vertices else 50)
            self.sender.poll()

    def release(self):
        """The held-back vertices go out from the camera's thread, as fast as it can."""
        self.vertices.extend(self.held_back)
        self.held_back = []

    def result_id(self):
        latest = self.sender.latest_result
        return latest["result_id"] if latest else 0

    def result(self):
        """{id: (map, x, y)} of the newest complete result, or None."""
        latest = self.sender.latest_result
        if latest is None:
            return None
        return {str(p[0]): (p[1], p[2] if p[1] else None, p[3] if p[1] else None) for p in latest["placements"]}

    def stop(self):
        self.running = False
        self.thread.join()
