#!/usr/bin/python3
"""rostest of a launch file (test/launch/*.test): the node or nodelet ~node runs (in the
manager ~manager when given), advertises ~topics and ~services in its private namespace,
publishes one diagnostic_msgs/DiagnosticArray on its status topic, and the launch file set the
global /use_sim_time, not one in a namespace."""

import os
import unittest

import rosgraph
import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

PKG = "wifi_map_merge"


def wait_until(predicate):
    """Polls until predicate() holds; rostest's time-limit ends a test that never sees it."""
    while not rospy.is_shutdown() and not predicate():
        rospy.sleep(0.2)
    return predicate()


class LaunchTopicsTest(unittest.TestCase):
    def setUp(self):
        self.node = rospy.get_param("~node")
        self.manager = rospy.get_param("~manager", "")

    def name(self, relative):
        return rosgraph.names.ns_join(self.node, relative)

    def test_nodes_run(self):
        expected = [n for n in (self.node, self.manager) if n]
        self.assertTrue(wait_until(lambda: all(n in rosnode.get_node_names() for n in expected)),
                        "nodes %s not all running" % expected)

    def test_topics_advertised(self):
        expected = {self.name(t) for t in rospy.get_param("~topics")}

        def advertised():
            return expected <= {name for name, _ in rospy.get_published_topics()}

        self.assertTrue(wait_until(advertised), "topics %s not all advertised" % sorted(expected))

    def test_services_offered(self):
        for service in rospy.get_param("~services"):
            rospy.wait_for_service(self.name(service))

    def test_status_published(self):
        status = rospy.wait_for_message(self.name("status"), DiagnosticArray)
        self.assertTrue(status.status, "empty status")

    def test_sim_time_is_global(self):
        self.assertTrue(wait_until(lambda: rospy.has_param("/use_sim_time")))
        self.assertFalse(rospy.get_param("/use_sim_time"))
        namespaced = [p for p in rospy.get_param_names()
                      if p.endswith("/use_sim_time") and p != "/use_sim_time"]
        self.assertEqual(namespaced, [])


if __name__ == "__main__":
    rospy.init_node("test_launch_topics")
    try:
        rostest.rosrun(PKG, "launch_topics", LaunchTopicsTest)
    finally:
        leftover = rospy.get_param("~remove_after", "")
        if leftover and os.path.exists(leftover):
            os.remove(leftover)
