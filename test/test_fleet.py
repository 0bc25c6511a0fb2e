#!/usr/bin/python3
"""rostest: every robot of the fleet (``/fleet/robots``) plans, drives to its goal and arrives with
no contact. Params (private): ``sim_time_limit`` (s of sim time all must have arrived by),
``goal_tolerance`` (m), ``expect`` (robots whose result must arrive: default every fleet robot),
``set_off_by`` (s of sim time: each robot's final result came at most this long after its drive
time: it set off at the start, not after sim time ran on while the nodes started; 0: unchecked)."""
import json
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import String


class FleetTest(unittest.TestCase):
    def setUp(self):
        deadline = time.time() + 60.0
        while not rospy.has_param("/fleet/robots") and time.time() < deadline:
            time.sleep(0.1)
        self.robots = list(rospy.get_param("~expect", rospy.get_param("/fleet/robots")))
        self.results, self.contacts, self.received = {}, {}, {}
        for r in self.robots:
            rospy.Subscriber(f"/{r}/planner/result", String, self._on_result, callback_args=r)
        rospy.Subscriber("/sim/contacts", DiagnosticArray, self._on_contacts)

    def _on_result(self, msg, robot):
        data = json.loads(msg.data)
        if data.get("final"):
            self.results[robot] = data
            self.received[robot] = rospy.get_time()

    def _on_contacts(self, msg):
        for st in msg.status:
            count = [int(kv.value) for kv in st.values if kv.key == "count"]
            if count:
                self.contacts[st.name] = count[0]

    def test_every_robot_arrives_without_contact(self):
        limit = rospy.get_param("~sim_time_limit", 300.0)
        tol = rospy.get_param("~goal_tolerance", 0.1)
        deadline = time.time() + rospy.get_param("~wall_limit", 400.0)   # guard; sim time is the bound
        while time.time() < deadline and rospy.Time.now().to_sec() <= limit and \
                not all(self.results.get(r, {}).get("arrived") for r in self.robots):
            time.sleep(0.2)
        sim_t = rospy.Time.now().to_sec()
        self.assertEqual(sorted(self.results), sorted(self.robots),
                         f"results after {sim_t:.0f} s of sim time (limit {limit:.0f} s): {self.results}")
        for r, res in self.results.items():
            self.assertTrue(res["success"], f"{r}: {res['status']} {res['reason']}")
            self.assertTrue(res["arrived"], f"{r} did not arrive: {res}")
            self.assertLessEqual(res["goal_error"], tol, f"{r} goal error {res['goal_error']:.3f} m")
        set_off_by = rospy.get_param("~set_off_by", 0.0)
        for r, res in self.results.items() if set_off_by else ():
            self.assertLessEqual(self.received[r] - res["drive_time_s"], set_off_by,
                                 f"{r} set off at t={self.received[r] - res['drive_time_s']:.2f} s of sim time")
        time.sleep(1.0)
        self.assertTrue(set(self.robots) <= set(self.contacts), f"contacts seen: {self.contacts}")
        self.assertEqual(sum(self.contacts.values()), 0, f"the simulator counted contacts: {self.contacts}")


if __name__ == "__main__":
    rospy.init_node("test_fleet")
    rostest.rosrun("path_planning", "test_fleet", FleetTest)
