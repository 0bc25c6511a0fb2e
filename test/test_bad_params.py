#!/usr/bin/python3
"""rostest: planner and mapper nodes started with bad parameters exit at once, naming the value and the fix."""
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

MAPPER_CASES = [
    (["_reloc_groth:=0.1"], ["unknown parameter '~reloc_groth'", "did you mean '~reloc_growth'?"]),
    (["_matcher:={reloc_yaw_gyr: 0.1}"], ["unknown parameter '~matcher.reloc_yaw_gyr'",
                                           "did you mean '~matcher.reloc_yaw_gyro'?"]),
    (["_trusted_points:=many"], ["~trusted_points='many' must be an integer"]),
    (["_matcher:={reloc_turn_gyro: 0.1}"], ["'reloc_turn_gyro' (0.1 rad) must not exceed 'reloc_yaw_gyro'"]),
    (["_mapping_rate:=5"], ["unknown parameter '~mapping_rate'"]),
]


class BadParamsTest(unittest.TestCase):
    def _check(self, node, cases, *extra):
        for i, (args, needles) in enumerate(cases):
            cmd = ["rosrun", "path_planning", node, f"__name:=bad_{node}_{i}", "__ns:=/r9", *extra] + args
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60,
                               env=dict(os.environ), text=True)
            self.assertEqual(p.returncode, 2, f"{args}: exit {p.returncode}\n{p.stdout}")
            for needle in needles:
                self.assertIn(needle, p.stdout, f"{args}: message lacks {needle!r}:\n{p.stdout}")

    def test_bad_planner_params_exit_with_message(self):
        self._check("planner_node", CASES)

    def test_bad_mapper_params_exit_with_message(self):
        self._check("mapper", MAPPER_CASES, "_robots:=[r9]")


if __name__ == "__main__":
    rospy.init_node("test_bad_params")
    rostest.rosrun("path_planning", "test_bad_params", BadParamsTest)
