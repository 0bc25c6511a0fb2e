#!/usr/bin/python3
"""rostest: /r1/scan reads the wall face 1.0 m ahead (plus the scanner's 0.032 m offset) in its
forward beam and inf where nothing is in range; r2 driven into the wall stops at it and the contact
shows on /sim/contacts with its running count; boxes dropped on /clicked_point and through ~add_box
show in the scan, and ~add_box refuses a box on a robot or at NaN, saying why."""
import math
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, LaserScan

from path_planning.srv import AddBox

from path_planning.geometry import quaternion_to_yaw, wrap_angle
from sim_test_utils import Driver, Latest, sim_sleep, wait_for_clock, xy_yaw

WALL_FACE_X = 2.0  # test/worlds/one_wall.world
FRONT = 0.038      # base_footprint to the Burger's front, m


class SimSensorsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        wait_for_clock()
        cls.contacts = Latest("/sim/contacts", DiagnosticArray)
        cls.contacts.wait()

    def test_boxes(self):
        """r1 at (1, -1) facing +x: a box 0.6 m to its right from /clicked_point, one 0.6 m to its
        left from ~add_box; each face is 0.45 m from the scanner, in beams 270 and 90."""
        scan = rospy.wait_for_message("/r1/scan", LaserScan, timeout=30)
        self.assertTrue(math.isinf(scan.ranges[90]) and math.isinf(scan.ranges[270]), "a box before any was dropped")
        clicked = rospy.Publisher("/clicked_point", PointStamped, queue_size=1, latch=True)
        msg = PointStamped()
        msg.header.frame_id = "map"
        msg.point.x, msg.point.y = 1.0, -1.6
        clicked.publish(msg)
        rospy.wait_for_service("/sim/add_box", timeout=30)
        add_box = rospy.ServiceProxy("/sim/add_box", AddBox)
        res = add_box(1.0, -0.4)
        self.assertTrue(res.success and res.name.startswith("box_"), res)
        refused = add_box(1.5, 1.0)
        self.assertFalse(refused.success)
        self.assertIn("r2", refused.message)
        self.assertFalse(add_box(float("nan"), 0.0).success)
        end = rospy.get_time() + 5.0
        while rospy.get_time() < end:
            scan = rospy.wait_for_message("/r1/scan", LaserScan, timeout=30)
            if math.isfinite(scan.ranges[90]) and math.isfinite(scan.ranges[270]):
                break
        self.assertAlmostEqual(scan.ranges[90], 0.45, delta=0.03)
        self.assertAlmostEqual(scan.ranges[270], 0.45, delta=0.03)

    def test_scan(self):
        scan = rospy.wait_for_message("/r1/scan", LaserScan, timeout=30)
        self.assertEqual(scan.header.frame_id, "r1/base_scan")
        self.assertEqual(len(scan.ranges), 360)
        self.assertAlmostEqual(scan.angle_min, 0.0)
        self.assertAlmostEqual(scan.angle_increment, math.radians(1.0), places=6)
        self.assertAlmostEqual(scan.range_min, 0.12, places=6)
        self.assertAlmostEqual(scan.range_max, 3.5, places=6)
        self.assertAlmostEqual(scan.ranges[0], 1.0 + 0.032, delta=0.02)
        self.assertTrue(math.isinf(scan.ranges[180]), f"backward beam reads {scan.ranges[180]}")
        finite = [r for r in scan.ranges if math.isfinite(r)]
        self.assertTrue(finite and min(finite) >= 0.12 and max(finite) <= 3.5)

    def test_wall_stops_robot_and_contact_reported(self):
        truth = Latest("/r2/ground_truth", Odometry)
        truth.wait()
        driver = Driver("r2")
        max_x = -1.0
        end = rospy.get_time() + 4.0  # 0.5 m to go at 0.22 m/s: about 2.3 s
        while rospy.get_time() < end:
            driver.send(0.22, 0.0)
            sim_sleep(0.05)
            max_x = max(max_x, xy_yaw(truth.msg)[0])
        driver.send(0.0, 0.0)
        self.assertLess(max_x, WALL_FACE_X - FRONT + 0.005, "r2 passed through the wall")
        self.assertGreater(max_x, WALL_FACE_X - FRONT - 0.01, "r2 did not reach the wall")
        self.assertLess(abs(truth.msg.twist.twist.linear.x), 0.01, "r2 still moving at the wall")
        status = {s.name: s for s in self.contacts.msg.status}
        r2 = {kv.key: kv.value for kv in status["r2"].values}
        self.assertGreaterEqual(int(r2["count"]), 1)
        self.assertIn("wall:Wall_face_x2", r2["touching"])
        self.assertEqual(status["r2"].level, 1)
        self.assertEqual({kv.key: kv.value for kv in status["r1"].values}["count"], "0")

    def test_z_imu_heading_follows_the_turn(self):
        """Last (it turns r1): /r1/imu in r1/imu_link, no accelerometer (REP 145's -1), its heading
        the true yaw through a turn of a radian and back, its rate the turn's, within the
        TurtleBot3 model's gyro noise."""
        imu, truth = Latest("/r1/imu", Imu), Latest("/r1/ground_truth", Odometry)
        imu.wait()
        truth.wait()
        self.assertEqual(imu.msg.header.frame_id, "r1/imu_link")
        self.assertEqual(imu.msg.linear_acceleration_covariance[0], -1.0)

        def heading_error():
            q = imu.msg.orientation
            return abs(wrap_angle(quaternion_to_yaw(q.x, q.y, q.z, q.w) - xy_yaw(truth.msg)[2]))

        start = heading_error()
        driver = Driver("r1")
        end, rates, errors = rospy.get_time() + 1.0, [], []
        while rospy.get_time() < end:
            driver.send(0.0, 1.0)
            sim_sleep(0.05)
            rates.append(imu.msg.angular_velocity.z)
            errors.append(heading_error())
        driver.drive(0.0, -1.0, 1.0)
        sim_sleep(0.5)
        self.assertGreater(max(rates), 0.8)
        # the ground truth and the IMU sample come with one odometry tick, read a moment apart here
        self.assertLess(max(start, heading_error()), math.radians(0.2))
        self.assertLess(sorted(errors)[len(errors) // 2], math.radians(3.0))


if __name__ == "__main__":
    rospy.init_node("test_sim_sensors")
    rostest.rosrun("path_planning", "test_sim_sensors", SimSensorsTest)
