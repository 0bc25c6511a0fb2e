#!/usr/bin/python3
"""rostest: move_base's action and make_plan served by the planner nodes, used through a real
actionlib.SimpleActionClient and a ServiceProxy as any ROS navigation client would."""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from nav_msgs.srv import GetPlan, GetPlanRequest

from path_planning.audit import audit_path
from path_planning.world import build_world
from sim_test_utils import Latest, sim_sleep, wait_for_clock

WALL_47 = (0.049, 3.102)          # the centre of a wall of mundo.world
CLEARANCE = 0.3


def goal(x, y, frame="map"):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.w = 1.0
    return g


class MoveBaseTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        wait_for_clock(60)
        cls.truth = {r: Latest(f"/{r}/ground_truth", Odometry) for r in ("r1", "r2")}
        cls.clients = {}
        for r in ("r1", "r2"):
            c = actionlib.SimpleActionClient(f"/{r}/move_base", MoveBaseAction)
            assert c.wait_for_server(rospy.Duration(60)), f"no /{r}/move_base server"
            cls.clients[r] = c
            cls.truth[r].wait(30)
        rospy.wait_for_service("/r1/move_base/make_plan", 30)
        cls.make_plan = rospy.ServiceProxy("/r1/move_base/make_plan", GetPlan)

    def xy(self, robot):
        p = self.truth[robot].msg.pose.pose.position
        return p.x, p.y

    def speed(self, robot):
        t = self.truth[robot].msg.twist.twist
        return abs(t.linear.x), abs(t.angular.z)

    def run_goal(self, robot, g, timeout=120):
        c = self.clients[robot]
        c.send_goal(g)
        self.assertTrue(c.wait_for_result(rospy.Duration(timeout)), f"{robot}: no result")
        return c.get_state(), c.get_goal_status_text()

    def wait_moving(self, robot, timeout=30):
        deadline = time.time() + timeout
        c = self.clients[robot]
        while self.speed(robot)[0] < 0.1:
            self.assertLess(time.time(), deadline, f"{robot} never drove")
            self.assertIn(c.get_state(), (GoalStatus.PENDING, GoalStatus.ACTIVE), c.get_goal_status_text())
            time.sleep(0.01)

    def test_1_free_goals_succeed_with_feedback(self):
        for robot, (gx, gy) in (("r1", (4.2, -1.2)), ("r2", (3.5, 4.0))):
            feedback = []
            c = self.clients[robot]
            c.send_goal(goal(gx, gy), feedback_cb=feedback.append)
            self.assertTrue(c.wait_for_result(rospy.Duration(120)))
            self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_goal_status_text())
            x, y = self.xy(robot)
            self.assertLess(math.hypot(x - gx, y - gy), 0.1)
            self.assertTrue(feedback, "no feedback")
            fb = feedback[-1].base_position
            self.assertEqual(fb.header.frame_id, "map")
            self.assertLess(math.hypot(fb.pose.position.x - x, fb.pose.position.y - y), 0.15)

    def test_2_refusals_abort_with_reason(self):
        x0, y0 = self.xy("r1")
        state, text = self.run_goal("r1", goal(*WALL_47))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("Wall_47", text)
        state, text = self.run_goal("r1", goal(1.0, 1.0, frame="nowhere"))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("'nowhere'", text)
        state, text = self.run_goal("r1", goal(float("nan"), 1.0))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("position.x is nan", text)
        state, text = self.run_goal("r1", goal(1.0, float("inf")))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("position.y is inf", text)
        self.assertLess(math.hypot(self.xy("r1")[0] - x0, self.xy("r1")[1] - y0), 0.02, "r1 moved")

    def test_3_goal_in_another_frame(self):
        """A goal 0.6 m ahead of r2 in its own frame (r2/base_footprint) lands 0.6 m ahead in map."""
        x0, y0 = self.xy("r2")
        q = self.truth["r2"].msg.pose.pose.orientation
        yaw = math.atan2(2.0 * q.w * q.z, 1.0 - 2.0 * q.z * q.z)
        state, text = self.run_goal("r2", goal(0.6, 0.0, frame="r2/base_footprint"))
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        x, y = self.xy("r2")
        self.assertLess(math.hypot(x - x0 - 0.6 * math.cos(yaw), y - y0 - 0.6 * math.sin(yaw)), 0.1)

    def test_4_new_goal_preempts(self):
        x0, y0 = self.xy("r1")
        first = self.clients["r1"]
        second = actionlib.SimpleActionClient("/r1/move_base", MoveBaseAction)
        self.assertTrue(second.wait_for_server(rospy.Duration(10)))
        first.send_goal(goal(x0 - 1.5, y0 - 0.3))
        self.wait_moving("r1")
        sim_sleep(1.0)
        second.send_goal(goal(x0 + 0.4, y0 + 0.6))
        self.assertTrue(first.wait_for_result(rospy.Duration(10)))
        self.assertEqual(first.get_state(), GoalStatus.PREEMPTED, first.get_goal_status_text())
        self.assertTrue(second.wait_for_result(rospy.Duration(120)))
        self.assertEqual(second.get_state(), GoalStatus.SUCCEEDED, second.get_goal_status_text())
        x, y = self.xy("r1")
        self.assertLess(math.hypot(x - x0 - 0.4, y - y0 - 0.6), 0.1)

    def test_5_cancel_stops_within_half_a_second(self):
        c = self.clients["r2"]
        c.send_goal(goal(2.0, 3.0))
        self.wait_moving("r2")
        sim_sleep(0.5)
        c.cancel_goal()
        t0 = rospy.get_time()
        while self.speed("r2")[0] > 0.005 or self.speed("r2")[1] > 0.01:
            self.assertLess(rospy.get_time() - t0, 0.5, f"r2 still moving {self.speed('r2')} 0.5 s after cancel")
            time.sleep(0.001)
        self.assertTrue(c.wait_for_result(rospy.Duration(10)))
        self.assertEqual(c.get_state(), GoalStatus.PREEMPTED)
        xy = self.xy("r2")
        sim_sleep(1.0)
        self.assertLess(math.hypot(self.xy("r2")[0] - xy[0], self.xy("r2")[1] - xy[1]), 0.005, "r2 drifted")

    def test_6_timeout_aborts(self):
        rospy.set_param("/r1/planner/goal_timeout", 1.0)
        try:
            x0, y0 = self.xy("r1")
            state, text = self.run_goal("r1", goal(x0 + 1.0, y0 + 0.5))
        finally:
            rospy.delete_param("/r1/planner/goal_timeout")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("timeout", text)

    def test_7_make_plan(self):
        world, _ = build_world(None, "prueba1")
        req = GetPlanRequest()
        req.goal.header.frame_id = "map"
        req.goal.pose.position.x, req.goal.pose.position.y = -2.5, -0.5
        req.goal.pose.orientation.w = 1.0
        plan = self.make_plan(req).plan                          # start: empty frame = r1's pose
        self.assertGreater(len(plan.poses), 1)
        pts = [(p.pose.position.x, p.pose.position.y) for p in plan.poses]
        x, y = self.xy("r1")
        self.assertLess(math.hypot(pts[0][0] - x, pts[0][1] - y), 0.05)
        self.assertEqual(pts[-1], (-2.5, -0.5))
        ok, why = audit_path(pts, world.boxes, CLEARANCE, world.bounds)
        self.assertTrue(ok, why)

        for gx, gy in (WALL_47, (7.0, 0.0)):                      # inside a wall; outside the world
            req.goal.pose.position.x, req.goal.pose.position.y = gx, gy
            self.assertEqual(len(self.make_plan(req).plan.poses), 0, (gx, gy))

        req.goal.pose.position.x, req.goal.pose.position.y = WALL_47
        req.tolerance = 0.5                                          # the nearest free point will do
        plan = self.make_plan(req).plan
        self.assertGreater(len(plan.poses), 1)
        end = plan.poses[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - WALL_47[0], end.y - WALL_47[1]), 0.5 + 1e-9)
        ok, why = audit_path([(p.pose.position.x, p.pose.position.y) for p in plan.poses], world.boxes,
                             CLEARANCE, world.bounds)
        self.assertTrue(ok, why)

        req.start.header.frame_id = "map"                           # an explicit start
        req.start.pose.position.x, req.start.pose.position.y = -2.5, -0.5
        req.tolerance = 0.0
        req.goal.pose.position.x, req.goal.pose.position.y = -0.5, -4.0
        plan = self.make_plan(req).plan
        self.assertEqual((plan.poses[0].pose.position.x, plan.poses[0].pose.position.y), (-2.5, -0.5))

    def test_8_a_goal_sent_right_after_a_cancel_is_driven(self):
        """What an explorer does when it gives up a goal: cancel it and at once send the next. The
        cancel ends the first goal only; the new one succeeds."""
        c = self.clients["r2"]
        for _ in range(3):   # the cancel and the goal land within one control tick most times: three tries
            c.send_goal(goal(2.0, 3.0))
            self.wait_moving("r2")
            first = c.gh
            c.cancel_goal()
            c.send_goal(goal(3.5, 4.0))
            self.assertTrue(c.wait_for_result(rospy.Duration(120)))
            self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_goal_status_text())
            self.assertEqual(first.get_goal_status(), GoalStatus.PREEMPTED)
            self.assertLess(math.hypot(self.xy("r2")[0] - 3.5, self.xy("r2")[1] - 4.0), 0.1)



if __name__ == "__main__":
    rospy.init_node("test_move_base")
    rostest.rosrun("path_planning", "test_move_base", MoveBaseTest)
