#!/usr/bin/python3
"""rostest: sim.launch with r1 and r2 — every topic in its robot's namespace, frames prefixed,
tf2 resolves both robots' frames in map (the simulator's URDF tf, prefixed) at their true
poses, and each robot obeys only its own cmd_vel."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState, LaserScan

from sim_test_utils import Driver, Latest, sim_sleep, wait_for_clock, xy_yaw

SPAWN = {"r1": (0.0, 0.0), "r2": (2.11, 2.44)}  # sim.launch defaults = the thesis launch


class SimMultiTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        wait_for_clock()
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)

    def test_topics_and_frames_per_robot(self):
        for r in ("r1", "r2"):
            odom = rospy.wait_for_message(f"/{r}/odom", Odometry, timeout=30)
            self.assertEqual((odom.header.frame_id, odom.child_frame_id), (f"{r}/odom", f"{r}/base_footprint"))
            scan = rospy.wait_for_message(f"/{r}/scan", LaserScan, timeout=30)
            self.assertEqual(scan.header.frame_id, f"{r}/base_scan")
            js = rospy.wait_for_message(f"/{r}/joint_states", JointState, timeout=30)
            self.assertEqual(js.name, ["wheel_left_joint", "wheel_right_joint"])
            gt = rospy.wait_for_message(f"/{r}/ground_truth", Odometry, timeout=30)
            self.assertEqual(gt.header.frame_id, "map")
            self.assertTrue(rospy.has_param(f"/{r}/robot_description"))

    def lookup(self, target, source="map"):
        return self.buffer.lookup_transform(source, target, rospy.Time(0), rospy.Duration(10.0))

    def test_tf_tree(self):
        for r, (x, y) in SPAWN.items():
            t = self.lookup(f"{r}/base_footprint").transform.translation
            self.assertAlmostEqual(t.x, x, delta=0.02)
            self.assertAlmostEqual(t.y, y, delta=0.02)
            # the URDF's fixed and wheel links under the robot's prefix
            s = self.lookup(f"{r}/base_scan", f"{r}/base_footprint").transform.translation
            self.assertAlmostEqual(s.x, -0.032, places=3)
            self.assertAlmostEqual(s.z, 0.182, places=3)
            self.lookup(f"{r}/wheel_left_link")
            self.lookup(f"{r}/wheel_right_link")
        frames = self.buffer.all_frames_as_yaml()
        self.assertNotIn("\n/", "\n" + frames, "a frame id starts with '/'")

    def test_two_robots_driven_at_once(self):
        truth = {r: Latest(f"/{r}/ground_truth", Odometry) for r in SPAWN}
        for m in truth.values():
            m.wait()
        start = {r: xy_yaw(m.msg) for r, m in truth.items()}
        d1, d2 = Driver("r1"), Driver("r2")
        end = rospy.get_time() + 2.0
        while rospy.get_time() < end:
            d1.send(0.0, 1.0)   # r1 turns in place
            d2.send(0.1, 0.0)   # r2 drives straight
            sim_sleep(0.05)
        d1.send(0.0, 0.0)
        d2.send(0.0, 0.0)
        sim_sleep(0.3)
        x1, y1, yaw1 = xy_yaw(truth["r1"].msg)
        x2, y2, yaw2 = xy_yaw(truth["r2"].msg)
        turned = yaw1 - start["r1"][2]
        moved = math.hypot(x2 - start["r2"][0], y2 - start["r2"][1])
        # r1 turned about its centre: within 2 cm, as test_sim.py's turns in place (the tyres' line
        # contacts scrub: 1.4 cm here with the friction pyramid, up to 1.9 cm with the cone)
        self.assertLess(math.hypot(x1 - start["r1"][0], y1 - start["r1"][1]), 0.02)
        self.assertAlmostEqual(yaw2, start["r2"][2], delta=0.02)
        # Both robots obeyed the same commands for the same sim time: 2 rad and 0.2 m, give or take
        # the sim time a loaded test process takes to send its last command (the sim runs on; the
        # 0.5 s command timeout bounds it), so the two must agree with each other at 10 rad per metre.
        self.assertGreater(turned, 1.9)
        self.assertLess(turned, 2.0 + 0.5 * 1.0 + 0.1)
        self.assertAlmostEqual(turned / moved, 10.0, delta=0.5)
        # tf agrees with ground truth (perfect localization)
        t = self.lookup("r2/base_footprint").transform.translation
        self.assertAlmostEqual(t.x, x2, delta=0.01)
        self.assertAlmostEqual(t.y, y2, delta=0.01)
        # r1's links, its wheels turned through about 10 rad, as robot_state_publisher gives them from
        # the same joint states (the wheels at rest: the latest transforms of both are at one angle)
        sim_sleep(1.0)
        for link in ("base_scan", "imu_link", "caster_back_link", "wheel_left_link", "wheel_right_link"):
            sim = self.lookup(f"r1/{link}", "r1/base_footprint").transform
            ref = self.lookup(f"rsp_r1/{link}", "rsp_r1/base_footprint").transform
            sign = 1.0 if sim.rotation.w * ref.rotation.w >= 0 else -1.0   # q and -q are one rotation
            for a, b, k in ((sim.translation, ref.translation, 1.0), (sim.rotation, ref.rotation, sign)):
                for axis in ("x", "y", "z"):
                    self.assertAlmostEqual(getattr(a, axis), k * getattr(b, axis), places=5, msg=f"{link} {axis}")


if __name__ == "__main__":
    rospy.init_node("test_sim_multi")
    rostest.rosrun("path_planning", "test_sim_multi", SimMultiTest)
