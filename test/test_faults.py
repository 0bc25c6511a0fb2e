#!/usr/bin/python3
"""rostest, issue 13's faults under the real nodes (param ``~scenario``):

* ``box``: a box dropped through the simulator's ~add_box (which announces it on /clicked_point, as
  rviz's "Publish Point" does) across r1's path mid-drive: the simulator places it, r1's obstacle
  layer takes it, r1 replans and arrives with 0 contacts;
* ``killed_planner``: r1's planner killed mid-run: r2 arrives, and logs that r1 went silent;
* ``unknown_wall``: the simulator's world has a wall across r1's path that the planners' lacks:
  r1's laser sees it, r1 replans and arrives, with at most the first touch;
* ``cpu_load``: Prueba 1 beside two CPU-burning processes: both arrive, 0 contacts, and the
  goal error (taken at rest) stays within 0.1 m.
"""
import json
import subprocess
import sys
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from nav_msgs.msg import Odometry, Path
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

from path_planning.srv import AddBox

from sim_test_utils import wait_until


class FaultsTest(unittest.TestCase):
    def setUp(self):
        self.results = {"r1": [], "r2": []}
        self.truth, self.plan, self.logs = {}, {}, []
        for r in ("r1", "r2"):
            rospy.Subscriber(f"/{r}/planner/result", String, lambda m, r=r: self.results[r].append(json.loads(m.data)))
            rospy.Subscriber(f"/{r}/ground_truth", Odometry, self._on_truth, callback_args=r)
            rospy.Subscriber(f"/{r}/plan", Path, self._on_plan, callback_args=r)
        rospy.Subscriber("/rosout", Log, lambda m: self.logs.append(m.msg))

    def _on_truth(self, msg, r):
        self.truth[r] = np.array([msg.pose.pose.position.x, msg.pose.pose.position.y])

    def _on_plan(self, msg, r):
        self.plan[r] = np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses]).reshape(-1, 2)

    def final(self, r):
        done = [x for x in self.results[r] if x.get("final")]
        return done[-1] if done else None

    def driven(self, r, metres):
        start = self.truth[r].copy()
        wait_until(lambda: np.hypot(*(self.truth[r] - start)) > metres, 120, f"{r} driving {metres} m")

    def test_fault(self):
        scenario = rospy.get_param("~scenario")
        wait_until(lambda: len(self.truth) == 2 and len(self.plan.get("r1", [])) > 1, 120, "both robots and r1's plan")
        if scenario == "box":
            self.driven("r1", 0.5)
            path, here = self.plan["r1"], self.truth["r1"]
            seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            s0 = cum[int(np.argmin(np.linalg.norm(path - here, axis=1)))]
            s = s0 + 1.5                               # 1.5 m ahead along the path
            point = [np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])]
            rospy.wait_for_service("/sim/add_box", timeout=30)
            placed = rospy.ServiceProxy("/sim/add_box", AddBox)(*point)
            self.assertTrue(placed.success, placed.message)
            wait_until(lambda: self.final("r1") is not None, 200, "r1's result")
            res = self.final("r1")
            self.assertTrue(res["arrived"], res)
            self.assertEqual(res["contacts"], 0, res)
            self.assertGreaterEqual(res["replans"], 1, res)
            self.assertTrue(any("r1: obstacle clicked_1" in m for m in self.logs), "r1 did not say why it replanned")
        elif scenario == "killed_planner":
            self.driven("r1", 0.3)
            rosnode.kill_nodes(["/r1/planner"])
            wait_until(lambda: self.final("r2") is not None, 250, "r2's result")
            res = self.final("r2")
            self.assertTrue(res["arrived"], res)
            self.assertEqual(res["contacts"], 0, res)
            self.assertTrue(any("r2: r1 went silent" in m for m in self.logs), "r2 did not log that r1 went silent")
        elif scenario == "unknown_wall":
            wait_until(lambda: self.final("r1") is not None, 250, "r1's result")
            res = self.final("r1")
            self.assertTrue(res["arrived"], res)
            self.assertLessEqual(res["contacts"], 1, res)
            self.assertGreaterEqual(res["replans"], 1, res)
            self.assertTrue(any(m.startswith("r1: obstacle laser_") and "not in the world file" in m for m in self.logs),
                            "r1 did not say it saw the unknown wall")
        elif scenario == "cpu_load":
            burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
            try:
                wait_until(lambda: all(self.final(r) is not None for r in ("r1", "r2")), 250, "both results")
            finally:
                for b in burners:
                    b.kill()
                    b.wait()
            for r in ("r1", "r2"):
                res = self.final(r)
                self.assertTrue(res["arrived"], res)
                self.assertEqual(res["contacts"], 0, res)
                self.assertLess(res["goal_error"], 0.1, res)
        else:
            self.fail(f"unknown scenario {scenario!r}")


if __name__ == "__main__":
    rospy.init_node("test_faults")
    rostest.rosrun("path_planning", "test_faults", FaultsTest)
