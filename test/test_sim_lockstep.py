#!/usr/bin/python3
"""rostest: at rtf 0 the simulator waits for a driven robot's next cmd_vel (lockstep). After one
non-zero command and silence, /clock stands still (the lag, 0.06 s, is long spent) for the rest of
that wall second, well within the 2 s timeout; a zero command lets it run free again, and so does a
controller that leaves."""
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock


class SimLockstepTest(unittest.TestCase):
    def setUp(self):
        self.clock = None
        self.sub = rospy.Subscriber("/clock", Clock, self._on_clock)
        deadline = time.time() + 20
        while self.clock is None and time.time() < deadline:
            time.sleep(0.05)
        self.assertIsNotNone(self.clock, "no /clock")

    def tearDown(self):
        self.sub.unregister()

    def _on_clock(self, msg):
        self.clock = msg.clock.to_sec()

    def advance(self, wall: float) -> float:
        """How far /clock moves in ``wall`` s of wall time."""
        t0 = self.clock
        time.sleep(wall)
        return self.clock - t0

    def publisher(self):
        pub = rospy.Publisher("/r1/cmd_vel", Twist, queue_size=1)
        deadline = time.time() + 20
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, "the simulator does not subscribe /r1/cmd_vel")
        return pub

    def drive_once(self, pub) -> float:
        """One non-zero command, then silence: how far /clock moves from 0.3 to 1.0 s after it."""
        cmd = Twist()
        cmd.linear.x = 0.1
        pub.publish(cmd)
        time.sleep(0.3)
        return self.advance(0.7)

    def test_a_driven_robot_holds_the_clock_until_a_stop(self):
        self.assertGreater(self.advance(0.5), 2.0, "nothing driven: rtf 0 should run free")
        pub = self.publisher()
        self.assertLess(self.drive_once(pub), 0.01, "the clock ran on without the robot's next command")
        pub.publish(Twist())                       # told to stop: nothing to wait for
        time.sleep(0.2)
        self.assertGreater(self.advance(0.5), 2.0, "a stopped robot still holds the clock")

    def test_a_controller_that_leaves_holds_nothing(self):
        pub = self.publisher()
        self.assertLess(self.drive_once(pub), 0.01)
        pub.unregister()
        time.sleep(0.5)
        self.assertGreater(self.advance(0.5), 2.0, "a disconnected controller still holds the clock")


if __name__ == "__main__":
    rospy.init_node("test_sim_lockstep")
    rostest.rosrun("path_planning", "test_sim_lockstep", SimLockstepTest)
