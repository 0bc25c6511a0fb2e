#!/usr/bin/python3
"""rostest: at rtf 0 the simulator waits for a driven robot's next cmd_vel (lockstep). After one
non-zero command and silence, /clock stands still (the lag, 0.11 s, is long spent) for the rest of
that wall second, well within the 2 s timeout; a zero command lets it run free again, and so does a
controller that leaves. A mapper that reports on /r1/scan_mapped holds each scan until it is done
with the previous one, and holds nothing once it is gone."""
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header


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

    def publisher(self, topic="/r1/cmd_vel", kind=Twist):
        """A publisher on ``topic`` once the simulator subscribes it."""
        pub = rospy.Publisher(topic, kind, queue_size=10)
        deadline = time.time() + 20
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, f"the simulator does not subscribe {topic}")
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

    def test_a_mapper_holds_each_scan_until_it_is_done_with_the_last_and_nothing_once_gone(self):
        pub = self.publisher("/r1/scan_mapped", Header)
        deadline = time.time() + 20
        state = {"answer": False, "last": None}

        def on_scan(msg):
            state["last"] = msg.header
            if state["answer"]:
                pub.publish(msg.header)
        sub = rospy.Subscriber("/r1/scan", LaserScan, on_scan, queue_size=10)
        while state["last"] is None and time.time() < deadline:
            time.sleep(0.05)
        pub.publish(state["last"])                 # done with one scan, then silent: followed from now on
        time.sleep(0.3)
        self.assertLess(self.advance(0.7), 0.25, "the clock ran more than a scan period past the mapper")
        state["answer"] = True                     # a mapper that keeps up
        pub.publish(state["last"])
        self.assertGreater(self.advance(0.7), 1.0, "a mapper that answers every scan still holds the clock")
        state["answer"] = False
        time.sleep(0.3)
        self.assertLess(self.advance(0.7), 0.25, "the clock ran on without the mapper")
        pub.unregister()                           # the mapper left
        time.sleep(0.5)
        self.assertGreater(self.advance(0.5), 2.0, "a mapper that left still holds the clock")
        sub.unregister()


if __name__ == "__main__":
    rospy.init_node("test_sim_lockstep")
    rostest.rosrun("path_planning", "test_sim_lockstep", SimLockstepTest)
