#!/usr/bin/python3
"""rostest: planning on the served map (make_plan audited against the true walls), the virtual
obstacles on top of it, a /map_updates patch the next plan avoids, and a MoveBase goal driven on the
map without a contact."""
import json
import math
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from map_msgs.msg import OccupancyGridUpdate
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetPlan, GetPlanRequest
from std_msgs.msg import String

from path_planning.audit import audit_path
from path_planning.world import Box, build_world
from sim_test_utils import Latest, wait_for_clock

CLEARANCE = 0.3
MAP_SLACK = 0.05 * math.sqrt(2)      # a 5 cm map: walls are where their cells are, within a cell diagonal


def request(gx, gy):
    req = GetPlanRequest()
    req.goal.header.frame_id = "map"
    req.goal.pose.position.x, req.goal.pose.position.y = gx, gy
    req.goal.pose.orientation.w = 1.0
    return req


def points(plan):
    return np.array([(p.pose.position.x, p.pose.position.y) for p in plan.poses]).reshape(-1, 2)


class MapPlanningTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        wait_for_clock(60)
        cls.map = Latest("/map", OccupancyGrid)
        cls.map.wait(60)
        cls.plans = {}
        for r in ("r1", "r2"):
            rospy.wait_for_service(f"/{r}/move_base/make_plan", 60)
            cls.plans[r] = rospy.ServiceProxy(f"/{r}/move_base/make_plan", GetPlan)
        cls.world, _ = build_world(None, "prueba2:4,1,7")

    def test_1_plan_on_the_map_clears_the_true_walls(self):
        for goal in ((-2.5, -0.5), (-0.5, -4.0), (-3.0, 4.0)):
            pts = points(self.plans["r1"](request(*goal)).plan)
            self.assertGreater(len(pts), 1, goal)
            ok, why = audit_path(pts, self.world.walls, CLEARANCE - MAP_SLACK, self.world.bounds)
            self.assertTrue(ok, f"{goal}: {why}")
        self.assertEqual(len(self.plans["r1"](request(0.049, 3.102)).plan.poses), 0)   # Wall_47's cells

    def test_2_both_keeps_the_virtual_obstacles(self):
        v = self.world.virtual
        for start, goal in (((-3.0, 4.0), (-2.5, -0.5)), ((-2.5, -0.5), (-0.5, -4.0))):
            req = request(*goal)
            req.start.header.frame_id = "map"
            req.start.pose.position.x, req.start.pose.position.y = start
            pts = points(self.plans["r2"](req).plan)
            if len(pts):
                ok, why = audit_path(pts, v, CLEARANCE, self.world.bounds)
                self.assertTrue(ok, f"{start} -> {goal}: {why}")
            else:
                self.assertNotEqual(goal, (-2.5, -0.5), "a free query found no path")
        inside = (v[0].cx, v[0].cy)
        self.assertEqual(len(self.plans["r2"](request(*inside)).plan.poses), 0)
        self.assertGreater(len(self.plans["r1"](request(*inside)).plan.poses), 1, "r1 plans on the map alone")

    def test_3_map_update_is_planned_around(self):
        """A 0.6 m block appears (map_msgs/OccupancyGridUpdate) on a planned path: the next plan avoids it."""
        req = request(-0.5, -4.0)
        req.start.header.frame_id = "map"
        req.start.pose.position.x, req.start.pose.position.y = -2.5, -0.5
        before = points(self.plans["r1"](req).plan)
        self.assertGreater(len(before), 2)
        m = self.map.msg
        res, ox, oy = m.info.resolution, m.info.origin.position.x, m.info.origin.position.y
        cx, cy = before[len(before) // 2]
        n = int(round(0.6 / res))
        upd = OccupancyGridUpdate()
        upd.header.frame_id = "map"
        upd.x, upd.y = int((cx - 0.3 - ox) / res), int((cy - 0.3 - oy) / res)
        upd.width = upd.height = n
        upd.data = [100] * (n * n)
        block = Box("update", ox + (upd.x + n / 2) * res, oy + (upd.y + n / 2) * res, n * res, n * res)
        pub = rospy.Publisher("/map_updates", OccupancyGridUpdate, queue_size=1, latch=True)
        pub.publish(upd)
        # wall time: taking the update in is message delivery, not sim progress; with both robots
        # idle the simulator runs free at rtf 0, and 5 s of sim time once passed before it arrived
        deadline = time.time() + 10.0
        while True:
            after = points(self.plans["r1"](req).plan)
            ok, why = audit_path(after, [block], CLEARANCE - MAP_SLACK, self.world.bounds)
            if (ok and len(after) > 1) or time.time() > deadline:
                break
            time.sleep(0.2)
        self.assertGreater(len(after), 1)
        self.assertTrue(ok, why)

    def test_4_move_base_goal_on_the_map(self):
        results = []
        rospy.Subscriber("/r1/planner/result", String, lambda msg: results.append(json.loads(msg.data)))
        c = actionlib.SimpleActionClient("/r1/move_base", MoveBaseAction)
        self.assertTrue(c.wait_for_server(rospy.Duration(30)))
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = "map"
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = -2.5, -0.5
        g.target_pose.pose.orientation.w = 1.0
        c.send_goal(g)
        self.assertTrue(c.wait_for_result(rospy.Duration(150)))
        self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_goal_status_text())
        deadline = time.time() + 10.0       # the result topic and the action's result race each other
        while time.time() < deadline and not any(r.get("final") for r in results):
            time.sleep(0.05)
        finals = [r for r in results if r.get("final")]
        self.assertTrue(finals, "no final result on /r1/planner/result")
        final = finals[-1]
        self.assertTrue(final["arrived"])
        self.assertEqual(final["contacts"], 0)


if __name__ == "__main__":
    rospy.init_node("test_map_planning")
    rostest.rosrun("path_planning", "test_map_planning", MapPlanningTest)
