#!/usr/bin/python3
"""rostest: the sim node moves a robot as commanded on /r1/cmd_vel, and /r1/odom and
/r1/ground_truth report it (0.2 m/s for 5 s = 1.0 m; 1 rad/s for π s = π; 1.0 m/s held to 0.22)."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from std_srvs.srv import Empty

from sim_test_utils import Driver, Latest, sim_sleep, wait_for_clock, xy_yaw

START = (-1.0, 0.0, 0.0)  # the .test file's spawn pose


class SimMotionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        wait_for_clock()
        cls.odom = Latest("/r1/odom", Odometry)
        cls.truth = Latest("/r1/ground_truth", Odometry)
        cls.odom.wait()
        cls.truth.wait()
        cls.driver = Driver("r1")
        rospy.wait_for_service("/sim/reset", timeout=30)
        cls.reset = rospy.ServiceProxy("/sim/reset", Empty)

    def setUp(self):
        self.reset()
        sim_sleep(0.3)
        for m in (self.odom.msg, self.truth.msg):
            x, y, _ = xy_yaw(m)
            self.assertLess(math.hypot(x - START[0], y - START[1]), 0.01, "reset puts r1 back at its spawn pose")

    def test_frames(self):
        self.assertEqual(self.odom.msg.header.frame_id, "r1/odom")
        self.assertEqual(self.odom.msg.child_frame_id, "r1/base_footprint")
        self.assertEqual(self.truth.msg.header.frame_id, "map")

    def test_straight_1m(self):
        self.driver.drive(0.2, 0.0, 5.0)
        sim_sleep(0.5)
        for name, m in (("odom", self.odom.msg), ("ground truth", self.truth.msg)):
            x, y, _ = xy_yaw(m)
            d = math.hypot(x - START[0], y - START[1])
            self.assertAlmostEqual(d, 1.0, delta=0.03, msg=f"{name}: {d:.4f} m")

    def test_rotate_pi(self):
        self.driver.drive(0.0, 1.0, math.pi)
        sim_sleep(0.5)
        for name, m in (("odom", self.odom.msg), ("ground truth", self.truth.msg)):
            _, _, yaw = xy_yaw(m)
            self.assertAlmostEqual(abs(yaw), math.pi, delta=0.03 * math.pi, msg=f"{name}: heading {yaw:.4f}")

    def test_initialpose_teleports(self):
        pub = rospy.Publisher("/r1/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = "map"
        msg.pose.pose.position.x, msg.pose.pose.position.y = 0.5, -1.0
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(0.5), math.cos(0.5)  # yaw 1.0
        pub.publish(msg)
        sim_sleep(1.0)
        for name, m in (("odom", self.odom.msg), ("ground truth", self.truth.msg)):
            x, y, yaw = xy_yaw(m)
            self.assertLess(math.hypot(x - 0.5, y + 1.0), 0.01, f"{name} at ({x:.3f}, {y:.3f})")
            self.assertAlmostEqual(yaw, 1.0, delta=0.02)
        pub.unregister()

    def test_saturated_and_stops_without_commands(self):
        self.driver.drive(1.0, 0.0, 2.0)
        # the last non-zero command is 1.0 m/s; the node holds it to the Burger's 0.22 m/s
        self.driver.send(1.0, 0.0)
        sim_sleep(0.2)
        self.assertAlmostEqual(self.truth.msg.twist.twist.linear.x, 0.22, delta=0.0066)
        self.assertAlmostEqual(self.odom.msg.twist.twist.linear.x, 0.22, delta=0.0066)
        sim_sleep(1.0)  # no command for more than 0.5 s: stopped
        self.assertLess(abs(self.truth.msg.twist.twist.linear.x), 0.005)


if __name__ == "__main__":
    rospy.init_node("test_sim_motion")
    rostest.rosrun("path_planning", "test_sim_motion", SimMotionTest)
