#!/usr/bin/python3
"""rostest: planner nodes started with bad parameters exit at once, naming the value and the fix."""
import os
import subprocess
import unittest

import rospy
import rostest

CASES = [
    (["_algorithm:=rrt", "_sigma:=5"], ["sigma=5", "[0.1, 0.9]"]),
    (["_algorithm:=dijkstra"], ["algorithm='dijkstra'", "rrt, prm"]),
    (["_obstacles:=nope"], ["unknown obstacle set 'nope'", "prueba3"]),
    (["_goal:=[1, x]"], ["~goal=", "two numbers"]),
    (["_sigam:=0.5"], ["unknown parameter ~sigam", "did you mean ~sigma?"]),          # a misspelt launch arg
    (["_planner:={rrt: {sigam: 0.5}}"], ["unknown parameter 'rrt.sigam'", "did you mean 'rrt.sigma'?"]),  # fleet file
]


class BadParamsTest(unittest.TestCase):
    def test_bad_params_exit_with_message(self):
        for i, (args, needles) in enumerate(CASES):
            cmd = ["rosrun", "path_planning", "planner_node", f"__name:=bad_planner_{i}", "__ns:=/r9"] + args
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60,
                               env=dict(os.environ), text=True)
            self.assertEqual(p.returncode, 2, f"{args}: exit {p.returncode}\n{p.stdout}")
            for needle in needles:
                self.assertIn(needle, p.stdout, f"{args}: message lacks {needle!r}:\n{p.stdout}")


if __name__ == "__main__":
    rospy.init_node("test_bad_params")
    rostest.rosrun("path_planning", "test_bad_params", BadParamsTest)
