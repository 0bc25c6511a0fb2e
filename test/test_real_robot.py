#!/usr/bin/python3
"""rostest: the planner drives a robot that publishes only a real TurtleBot3's topics (see
standin_turtlebot3.py) on the map the map server serves, through move_base and make_plan."""
import math
import unittest

import actionlib
import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from nav_msgs.srv import GetPlan, GetPlanRequest

START = (3.0, -2.0)      # where the robot was switched on: odom's origin in the map


class RealRobotTest(unittest.TestCase):
    def test_goal_on_the_map_with_real_robot_topics_only(self):
        client = actionlib.SimpleActionClient("/r1/move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60)))
        topics = [t for t, _ in rosgraph.Master("/test").getPublishedTopics("/")]
        self.assertFalse([t for t in topics if t.startswith("/sim") or "ground_truth" in t or t == "/clock"], topics)
        rospy.wait_for_service("/r1/move_base/make_plan", 30)
        req = GetPlanRequest()
        req.goal.header.frame_id = "map"
        req.goal.pose.position.x, req.goal.pose.position.y = 2.4, -0.5
        req.goal.pose.orientation.w = 1.0
        plan = rospy.ServiceProxy("/r1/move_base/make_plan", GetPlan)(req).plan
        self.assertGreater(len(plan.poses), 1)
        g = MoveBaseGoal()
        g.target_pose = req.goal
        client.send_goal(g)
        self.assertTrue(client.wait_for_result(rospy.Duration(80)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        odom = rospy.wait_for_message("/r1/odom", Odometry, timeout=5).pose.pose.position
        self.assertLess(math.hypot(START[0] + odom.x - 2.4, START[1] + odom.y + 0.5), 0.1)


if __name__ == "__main__":
    rospy.init_node("test_real_robot")
    rostest.rosrun("path_planning", "test_real_robot", RealRobotTest)
