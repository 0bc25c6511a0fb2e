#!/usr/bin/python3
"""rostest: with rtf 1 the sim node's /clock advances at wall speed (within 10 %), its first
value is not zero, and it comes at the simulator's clock_rate of sim time (no lower than the
controllers' rate: each control tick wakes on a /clock)."""
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock

from path_planning.control import ControllerParams
from path_planning.sim.params import SimParams


class SimClockTest(unittest.TestCase):
    def test_clock_at_wall_speed(self):
        first = rospy.wait_for_message("/clock", Clock, timeout=30)
        self.assertFalse(first.clock.is_zero(), "first /clock is time 0")
        samples = []
        sub = rospy.Subscriber("/clock", Clock, lambda m: samples.append((time.time(), m.clock.to_sec())))
        time.sleep(6.0)
        sub.unregister()
        w = [s for s in samples if s[0] >= samples[0][0] + 1.0]  # skip the first second
        rate = (w[-1][1] - w[0][1]) / (w[-1][0] - w[0][0])
        self.assertAlmostEqual(rate, 1.0, delta=0.10, msg=f"/clock advances at {rate:.3f} x wall time")
        stamps = [s[1] for s in samples]
        self.assertEqual(stamps, sorted(stamps), "/clock went backwards")
        hz = (len(w) - 1) / (w[-1][1] - w[0][1])  # messages per second of sim time
        self.assertAlmostEqual(hz, SimParams().clock_rate, delta=0.1 * SimParams().clock_rate,
                               msg=f"/clock at {hz:.1f} Hz of sim time")
        self.assertGreaterEqual(hz, 0.95 * ControllerParams().rate, f"/clock at {hz:.1f} Hz of sim time")


if __name__ == "__main__":
    rospy.init_node("test_sim_clock")
    rostest.rosrun("path_planning", "test_sim_clock", SimClockTest)
