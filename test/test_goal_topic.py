#!/usr/bin/python3
"""rostest: a 2D Nav Goal makes an idle robot plan and go; a goal inside a wall is refused, logged,
and the robot stays put."""
import json
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

from sim_test_utils import wait_until


class GoalTopicTest(unittest.TestCase):
    def setUp(self):
        self.results = []
        self.logs = []
        self.truth = None
        rospy.Subscriber("/r1/planner/result", String, lambda m: self.results.append(json.loads(m.data)))
        rospy.Subscriber("/rosout", Log, lambda m: self.logs.append(m))
        rospy.Subscriber("/r1/ground_truth", Odometry, self._on_truth)
        self.pub = rospy.Publisher("/r1/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)

    def _on_truth(self, msg):
        self.truth = (msg.pose.pose.position.x, msg.pose.pose.position.y)

    def send(self, x, y):
        msg = PoseStamped()
        msg.header.frame_id = "map"
        msg.header.stamp = rospy.Time.now()
        msg.pose.position.x, msg.pose.position.y = x, y
        msg.pose.orientation.w = 1.0
        self.pub.publish(msg)

    def test_goal_inside_wall_refused_then_valid_goal_driven(self):
        wait_until(lambda: self.truth is not None and rospy.get_param("/r1/planner/robot", None), 60, "r1 up")
        # the planner subscribes after start-up: wait until it listens
        wait_until(lambda: self.pub.get_num_connections() > 0, 60, "the planner's goal subscriber")
        start = self.truth
        self.send(0.049, 3.102)                       # the centre of Wall_47
        wait_until(lambda: any(r.get("final") for r in self.results), 30, "the refusal")
        refusal = [r for r in self.results if r.get("final")][-1]
        self.assertEqual(refusal["status"], "GOAL_IN_COLLISION")
        self.assertIn("Wall_47", refusal["reason"])
        wait_until(lambda: any("refused" in m.msg and "Wall_47" in m.msg for m in self.logs), 10, "the logged reason")
        t0 = rospy.Time.now().to_sec()
        wait_until(lambda: rospy.Time.now().to_sec() > t0 + 2.0, 30, "2 s of sim time")
        self.assertLess(math.hypot(self.truth[0] - start[0], self.truth[1] - start[1]), 0.02, "r1 moved")

        self.results.clear()
        self.send(start[0] + 1.2, start[1] + 0.8)
        wait_until(lambda: any(r.get("final") for r in self.results), 150, "arrival at the new goal")
        res = [r for r in self.results if r.get("final")][-1]
        self.assertTrue(res["arrived"], res)
        self.assertLessEqual(res["goal_error"], 0.1)
        self.assertLess(math.hypot(self.truth[0] - start[0] - 1.2, self.truth[1] - start[1] - 0.8), 0.1)


if __name__ == "__main__":
    rospy.init_node("test_goal_topic")
    rostest.rosrun("path_planning", "test_goal_topic", GoalTopicTest)
