#!/usr/bin/python3
"""rostest: the sim node refuses bad input — a missing or malformed .world, a robot spawned inside
a wall or on another robot, a misspelt parameter — exiting non-zero with a message that names the
file, robot or pose. Each case starts the real node against the test's master."""
import os
import subprocess
import sys
import tempfile
import unittest

import roslib.packages
import rospy
import rostest

MUNDO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "worlds", "mundo.world")


def run_sim(case, *args):
    node = roslib.packages.find_node("path_planning", "sim_node")[0]
    cmd = [node, f"__name:=sim_bad_{case}"] + list(args)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=45)
    return p.returncode, p.stdout


class SimBadInputTest(unittest.TestCase):
    def assertFails(self, case, args, words):
        rc, out = run_sim(case, *args)
        self.assertNotEqual(rc, 0, f"sim node exited 0 on {case}:\n{out}")
        for w in words:
            self.assertIn(w, out, f"message for {case} does not name '{w}':\n{out}")

    def test_missing_world(self):
        self.assertFails("missing", ["_world:=/nonexistent/nowhere.world"], ["/nonexistent/nowhere.world", "not found"])

    def test_malformed_world(self):
        with tempfile.NamedTemporaryFile("w", suffix=".world", delete=False) as f:
            f.write("<sdf version='1.6'><world name='default'><model name='m'>")
        try:
            self.assertFails("malformed", [f"_world:={f.name}"], [f.name, "malformed"])
        finally:
            os.unlink(f.name)

    def test_robot_inside_wall(self):
        # Wall_47's centre in mundo.world
        self.assertFails("in_wall", [f"_world:={MUNDO}", "_robots:=[{name: r1, x: 0.0, y: 0.0}, {name: r9, x: 0.049, y: 3.102}]"],
                         ["r9", "Wall_47", "x=0.049", "y=3.102", "mundo.world"])

    def test_robot_on_robot(self):
        self.assertFails("on_robot", ["_robots:=[{name: r1, x: 0.0, y: 0.0}, {name: r2, x: 0.03, y: 0.0}]"],
                         ["robot 'r2'", "x=0.030", "overlaps robot 'r1'"])

    def test_misspelt_parameter(self):
        self.assertFails("param", ["_rft:=0.0"], ["unknown parameter", "rft"])


if __name__ == "__main__":
    rospy.init_node("test_sim_bad_input")
    rostest.rosrun("path_planning", "test_sim_bad_input", SimBadInputTest)
