#!/usr/bin/python3
"""rostest: the simulator holds sim time for 3.5 s of wall time, waiting for a mapper (this test,
answering /r1/scan_mapped for each scan, then silent while r1 drives, then answering again). The
simulator must say so on /sim/holding, naming r1's scan; the planners must log that it holds, not
that it died, and must not stop their robots (a zero cmd_vel) for it; r1 then arrives."""
import json
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header, String

from sim_test_utils import wait_until

SILENT = 3.5   # s of wall time, beyond the planners' 2 s /clock timeout


class SimHeldTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.logs, self.holding, self.results, self.zeros = [], [], [], []
        self.answer, self.driving, self.last_scan, self.answered = True, False, None, 0
        self.pub = rospy.Publisher("/r1/scan_mapped", Header, queue_size=10)
        rospy.Subscriber("/rosout", Log, lambda m: self.logs.append((time.monotonic(), m.name, m.level, m.msg)))
        rospy.Subscriber("/sim/holding", String, lambda m: self.holding.append(m.data))
        rospy.Subscriber("/r1/planner/result", String, lambda m: self.results.append(json.loads(m.data)))
        for r in ("r1", "r2"):
            rospy.Subscriber(f"/{r}/cmd_vel", Twist, self._on_cmd, callback_args=r)
        rospy.Subscriber("/r1/scan", LaserScan, self._on_scan, queue_size=10)

    def _on_cmd(self, msg, robot):
        moving = msg.linear.x != 0.0 or msg.angular.z != 0.0
        if robot == "r1" and moving:
            self.driving = True
        if not moving:
            self.zeros.append((time.monotonic(), robot))

    def _on_scan(self, msg):
        with self.lock:
            self.last_scan = msg.header
            if self.answer:
                self.pub.publish(msg.header)
                self.answered += self.pub.get_num_connections() > 0   # reached the simulator

    def test_a_held_simulator_is_not_taken_for_dead(self):
        # r1 sets off at the start: the simulator must have heard this mapper before it goes silent
        wait_until(lambda: self.driving and self.answered >= 3, 120, "r1 to drive, 3 scans answered to the simulator")
        with self.lock:
            self.answer = False
        t0 = time.monotonic()
        time.sleep(SILENT)
        with self.lock:
            self.answer = True
            self.pub.publish(self.last_scan)          # done with the scan it was due to finish
        t1 = time.monotonic()
        time.sleep(0.5)
        self.assertGreaterEqual(sum("r1's scan" in h for h in self.holding), 4, self.holding)
        zeros = [(round(t - t0, 2), r) for t, r in self.zeros if t0 <= t <= t1 + 0.5]
        self.assertEqual(zeros, [], "a robot was stopped while the simulator held sim time")
        said = [(name, msg) for t, name, level, msg in self.logs if t0 <= t]
        self.assertFalse([s for s in said if "no /clock" in s[1]], said)
        self.assertTrue([s for s in said if s[0] == "/r1/planner" and "the simulator holds sim time" in s[1]], said)
        wait_until(lambda: any(r.get("final") for r in self.results), 150, "r1's final result")
        res = [r for r in self.results if r.get("final")][-1]
        self.assertTrue(res["arrived"], res)


if __name__ == "__main__":
    rospy.init_node("test_sim_held")
    rostest.rosrun("path_planning", "test_sim_held", SimHeldTest)
