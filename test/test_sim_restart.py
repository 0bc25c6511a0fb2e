#!/usr/bin/python3
"""rostest (issue 13): the simulator killed and restarted under running planners (bringup sim:=false).

The test starts sim.launch itself, lets r1 drive, kills the simulator (SIGKILL, as a crash), waits,
and starts it again: both planners must log that /clock stopped, then that it jumped back (the
restart), resume from where their robots now are within 5 s of sim time, and still be running;
r1 must then arrive (or abort with a reason), never exit quietly.
"""
import json
import os
import signal
import subprocess
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

from sim_test_utils import pid_of, wait_until

SIM = ["roslaunch", "path_planning", "sim.launch", "rtf:=0", "serve_map:=false",
       "x_r1:=3.0", "y_r1:=-2.0", "x_r2:=2.0", "y_r2:=3.0"]


class SimRestartTest(unittest.TestCase):
    def setUp(self):
        self.logs, self.results, self.truth = [], [], None
        rospy.Subscriber("/rosout", Log, lambda m: self.logs.append((m.header.stamp.to_sec(), m.msg)))
        rospy.Subscriber("/r1/planner/result", String, lambda m: self.results.append(json.loads(m.data)))
        rospy.Subscriber("/r1/ground_truth", Odometry, self._on_truth)
        self.sim = self.start_sim()

    def tearDown(self):
        if self.sim.poll() is None:
            self.sim.send_signal(signal.SIGINT)
            self.sim.wait(20)

    def start_sim(self):
        return subprocess.Popen(SIM, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)

    def _on_truth(self, msg):
        self.truth = np.array([msg.pose.pose.position.x, msg.pose.pose.position.y])

    def logged(self, text, robots=("r1", "r2")):
        return all(any(m.startswith(f"{r}:") and text in m for _, m in self.logs) for r in robots)

    def test_planners_carry_on_after_the_simulator_restarts(self):
        wait_until(lambda: self.truth is not None, 120, "the simulator")
        start = self.truth.copy()
        wait_until(lambda: np.hypot(*(self.truth - start)) > 0.5, 120, "r1 driving")
        # the simulator crashes; its launch (sim node required) then takes the rest of sim.launch down
        os.kill(pid_of("/sim"), signal.SIGKILL)
        self.sim.wait(30)
        wait_until(lambda: self.logged("no /clock"), 20, "both planners logging that /clock stopped")
        self.sim = self.start_sim()
        wait_until(lambda: self.logged("jumped back"), 120, "both planners seeing the restart")
        wait_until(lambda: self.logged("simulator restarted: resuming"), 60, "both planners resuming")
        t_jump = min(t for t, m in self.logs if "jumped back" in m)
        t_resume = max(t for t, m in self.logs if "simulator restarted: resuming" in m)
        self.assertLess(t_resume - t_jump, 5.0, "resumed more than 5 s of sim time after the restart")
        for node in ("/r1/planner", "/r2/planner"):
            self.assertTrue(rosnode.rosnode_ping(node, max_count=1), f"{node} is not running")
        wait_until(lambda: any(r.get("final") for r in self.results), 250, "r1's final result")
        res = [r for r in self.results if r.get("final")][-1]
        self.assertTrue(res["arrived"] or (res["status"] == "ABORTED" and res["reason"]), res)


if __name__ == "__main__":
    rospy.init_node("test_sim_restart")
    rostest.rosrun("path_planning", "test_sim_restart", SimRestartTest)
