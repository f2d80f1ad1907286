#!/usr/bin/python3
"""rostest of launch_xml/wifi_logger.launch with nodelet:=true in a namespace
(test/wifi_logger/wifi_logger_launch_nodelet.test): the test is the SLAM and the WiFi card. It
publishes map -> odom and odom -> base_link on tf and WiFi scans on /robot1/wifi, and expects
/robot1/wifi_map to hold every scan at map -> odom * odom -> base_link at its stamp."""

import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage
from wifi_map_merge.msg import WifiAccessPoint, WifiMap, WifiScan

PKG = "wifi_map_merge"
MAP_TO_ODOM = (2.0, 1.0, math.pi / 2)  # x, y, yaw


def transform(parent, child, stamp, x, y, yaw):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return t


def odom_at(t):
    """The robot drives along odom's x at 0.5 m/s."""
    return 0.5 * t, 0.0, 0.0


class WifiLoggerLaunchTest(unittest.TestCase):
    def test_the_nodelet_places_scans_from_tf(self):
        got = threading.Event()
        box = []

        def keep(msg):
            if len(msg.scans) == 5:
                box.append(msg)
                got.set()

        rospy.Subscriber("/robot1/wifi_map", WifiMap, keep)
        tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=100)
        wifi_pub = rospy.Publisher("/robot1/wifi", WifiScan, queue_size=100)
        while wifi_pub.get_num_connections() == 0 or tf_pub.get_num_connections() == 0:
            rospy.sleep(0.1)  # liveness only: rostest's time-limit ends a test that never connects
        start = rospy.Time.now()
        scan_times = [1.25, 2.25, 3.25, 4.25, 5.25]
        for tenth in range(0, 80):
            t = tenth / 10.0
            stamp = start + rospy.Duration(t)
            msg = TFMessage([transform("robot1/map", "robot1/odom", stamp, *MAP_TO_ODOM),
                             transform("robot1/odom", "robot1/base_link", stamp, *odom_at(t))])
            tf_pub.publish(msg)
            if any(abs(t - s + 0.05) < 1e-9 for s in scan_times):
                scan = WifiScan()
                scan.header.stamp = stamp + rospy.Duration(0.05)
                scan.header.frame_id = "robot1/base_link"
                scan.access_points = [WifiAccessPoint("a4:2b:8c:01:02:03", "lab", 2412, -60.0)]
                wifi_pub.publish(scan)
            rospy.sleep(0.05)
        while not got.is_set() and not rospy.is_shutdown():
            tf_pub.publish(TFMessage([transform("robot1/map", "robot1/odom", rospy.Time.now(), *MAP_TO_ODOM)]))
            rospy.sleep(0.2)
        wifi = box[0]
        self.assertEqual(wifi.map_name, "r1")
        self.assertEqual(wifi.header.frame_id, "robot1/map")
        x0, y0, yaw = MAP_TO_ODOM
        for scan, t in zip(wifi.scans, scan_times):
            ox = odom_at(t)[0]
            self.assertAlmostEqual(scan.x, x0 + math.cos(yaw) * ox, places=3)
            self.assertAlmostEqual(scan.y, y0 + math.sin(yaw) * ox, places=3)
            self.assertEqual(scan.access_points[0].bssid, "a4:2b:8c:01:02:03")


if __name__ == "__main__":
    rospy.init_node("test_wifi_logger_launch")
    rostest.rosrun(PKG, "wifi_logger_launch", WifiLoggerLaunchTest)
