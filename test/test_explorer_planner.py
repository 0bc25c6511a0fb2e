#!/usr/bin/python3
"""rostest: r2's planner dies (SIGKILL) while r1 and r2 explore mundo (mapping.launch, rtf 0). The
explorer must log that /r2/move_base is gone, blacklist no goal of r2's after it (nothing was wrong
with the goal), send r2 nothing more, and keep sending r1 new frontiers."""
import os
import signal
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

from sim_test_utils import pid_of, wait_until


class ExplorerPlannerTest(unittest.TestCase):
    def test_the_explorer_goes_on_without_a_robot_whose_planner_died(self):
        logs = []
        rospy.Subscriber("/rosout", Log, lambda m: logs.append(m.msg) if m.name == "/explorer" else None)
        wait_until(lambda: any("r2 -> frontier" in m for m in logs), 150, "a goal for r2")
        os.kill(pid_of("/r2/planner"), signal.SIGKILL)
        wait_until(lambda: any("/r2/move_base is gone" in m for m in logs), 60, "the explorer seeing r2's planner gone")
        gone = next(i for i, m in enumerate(logs) if "/r2/move_base is gone" in m)
        wait_until(lambda: sum("r1 -> frontier" in m for m in logs[gone:]) >= 2, 150, "two more goals for r1")
        after = logs[gone:]
        self.assertEqual([m for m in after if "r2" in m and ("blacklisted" in m or "-> frontier" in m)], [], after)


if __name__ == "__main__":
    rospy.init_node("test_explorer_planner")
    rostest.rosrun("path_planning", "test_explorer_planner", ExplorerPlannerTest)
