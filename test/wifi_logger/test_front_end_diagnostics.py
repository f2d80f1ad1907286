#!/usr/bin/python3
"""rostest of the front ends' /diagnostics (test/wifi_logger/front_end_diagnostics.test):
wifi_logger (a nodelet in /robot1) and grid_mapper (a node in /robot2). Before any input the
scan rates are ERROR and grid_mapper's map WARN; then the test is the SLAM and the sensors:
WiFi scans placed from tf (one too old for the tf buffer: a failed lookup, WARN), laser scans
without tf (dropped after tf_timeout: WARN)."""

import math
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage
from wifi_map_merge.msg import WifiAccessPoint, WifiScan

PKG = "wifi_map_merge"
OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
LOGGER, MAPPER = "robot1/wifi_logger", "robot2/grid_mapper"


def transform(parent, child, stamp, x):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.rotation.w = 1.0
    return t


def values(status):
    return {kv.key: kv.value for kv in status.values}


class FrontEndDiagnosticsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_front_end_diagnostics")
        cls.seen = []
        cls.sub = rospy.Subscriber("/diagnostics", DiagnosticArray,
                                   lambda array: cls.seen.extend(array.status), queue_size=100)

    def wait_for(self, node, task, predicate, what, timeout=30.0):
        name = "%s: %s" % (node, task)
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            found = [s for s in list(self.seen) if s.name == name and predicate(s)]
            if found:
                return found[-1]
            rospy.sleep(0.1)
        last = [s for s in list(self.seen) if s.name == name][-1:]
        raise AssertionError("%s: %s not seen (last: %s)" % (name, what, last))

    def test_1_before_any_input(self):
        self.wait_for(LOGGER, "WiFi scans", lambda s: s.level == ERROR, "ERROR, no scan")
        self.wait_for(LOGGER, "tf", lambda s: s.level == OK, "OK")
        laser = self.wait_for(MAPPER, "laser scans", lambda s: s.level == ERROR, "ERROR, no scan")
        self.assertEqual(laser.message, "No events recorded.")
        self.wait_for(MAPPER, "WiFi scans", lambda s: s.level == ERROR, "ERROR, no scan")
        self.wait_for(MAPPER, "map", lambda s: s.level == WARN and "no map yet" in s.message, "WARN")
        self.wait_for(MAPPER, "tf", lambda s: s.level == OK, "OK")

    def test_2_wifi_logger_counts_scans_and_failed_lookups(self):
        tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=100)
        wifi_pub = rospy.Publisher("/robot1/wifi", WifiScan, queue_size=100)
        while wifi_pub.get_num_connections() == 0 or tf_pub.get_num_connections() == 0:
            rospy.sleep(0.1)  # liveness only: rostest's time-limit ends a test that never connects
        start = rospy.Time.now()

        def scan(stamp):
            message = WifiScan()
            message.header.stamp = stamp
            message.header.frame_id = "robot1/base_link"
            message.access_points = [WifiAccessPoint("a4:2b:8c:01:02:03", "lab", 2412, -60.0)]
            wifi_pub.publish(message)

        scan(start - rospy.Duration(600.0))  # long before any tf the buffer will hold
        for tenth in range(0, 40):
            stamp = start + rospy.Duration(tenth / 10.0)
            tf_pub.publish(TFMessage([transform("robot1/map", "robot1/odom", stamp, 1.0),
                                      transform("robot1/odom", "robot1/base_link", stamp, 0.1 * tenth)]))
            if tenth % 10 == 5:
                scan(stamp)
            rospy.sleep(0.05)
        failed = self.wait_for(LOGGER, "tf", lambda s: s.level == WARN, "WARN for the failed lookup")
        self.assertEqual(values(failed)["tf lookups failed"], "1")
        self.assertIn("1 more failed", failed.message)
        placed = self.wait_for(LOGGER, "tf", lambda s: s.level == OK and values(s)["placed"] == "4",
                               "OK again with 4 scans placed")
        self.assertEqual(values(placed)["tf lookups failed"], "1")
        rate = self.wait_for(LOGGER, "WiFi scans", lambda s: values(s).get("logged") == "5", "5 logged")
        self.assertNotEqual(rate.level, ERROR, rate.message)

    def test_3_grid_mapper_drops_scans_without_tf(self):
        laser_pub = rospy.Publisher("/robot2/scan", LaserScan, queue_size=100)
        while laser_pub.get_num_connections() == 0:
            rospy.sleep(0.1)
        start = rospy.Time.now()
        for i in range(30):  # 3 s of message time, no tf: the oldest wait past tf_timeout (1 s)
            message = LaserScan()
            message.header.stamp = start + rospy.Duration(0.1 * i)
            message.header.frame_id = "robot2/laser"
            message.angle_min, message.angle_max = -1.5, 1.5
            message.angle_increment = 3.0 / 180
            message.range_min, message.range_max = 0.1, 10.0
            message.ranges = [2.0] * 181
            laser_pub.publish(message)
            rospy.sleep(0.02)
        tf = self.wait_for(MAPPER, "tf", lambda s: s.level == WARN, "WARN for scans dropped")
        self.assertGreater(int(values(tf)["dropped for tf"]), 0)
        self.assertIn("~tf_timeout", tf.message)
        laser = self.wait_for(MAPPER, "laser scans", lambda s: s.level != ERROR, "scans counted")
        self.assertEqual(laser.values[0].key, "Events in window")
        self.wait_for(MAPPER, "map", lambda s: s.level == WARN, "still no map")


if __name__ == "__main__":
    rostest.rosrun(PKG, "front_end_diagnostics", FrontEndDiagnosticsTest)
