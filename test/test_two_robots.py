#!/usr/bin/python3
"""rostest: both planner nodes plan and drive their robots to their goals, with no contact.

Params (private): ``sim_time_limit`` (s of sim time from both robots' first plans by which both
must have arrived: at rtf 0 the simulator runs free while the nodes start, so sim time at start-up
depends on how busy the host is; a CI run on a loaded host reached 150 s before they drove),
``goal_tolerance`` (m), ``expect_markers`` (check every marker type on both robots' topics),
``wall_marker`` (the walls' marker type to expect: CUBE, CYLINDER).
"""
import json
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Path
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

ROBOTS = ("r1", "r2")


class TwoRobotsTest(unittest.TestCase):
    def setUp(self):
        self.results = {}
        self.markers = {}
        self.contacts = {}
        self.plans = {}
        self.growth = {r: [] for r in ROBOTS}   # (sim time, nodes drawn) of every markers message
        for r in ROBOTS:
            rospy.Subscriber(f"/{r}/planner/result", String, self._on_result, callback_args=r)
            rospy.Subscriber(f"/{r}/planner/markers", MarkerArray, self._on_markers, callback_args=r)
            rospy.Subscriber(f"/{r}/plan", Path, self._on_plan, callback_args=r)
        rospy.Subscriber("/sim/contacts", DiagnosticArray, self._on_contacts)

    def _on_result(self, msg, robot):
        data = json.loads(msg.data)
        if data.get("final"):
            self.results[robot] = data

    def _on_markers(self, msg, robot):
        self.markers[robot] = msg
        nodes = [m for m in msg.markers if m.ns == f"{robot}/nodes"]
        if nodes:
            self.growth[robot].append((rospy.get_time(), len(nodes[0].points)))

    def _on_plan(self, msg, robot):
        self.plans[robot] = msg

    def _on_contacts(self, msg):
        for st in msg.status:
            count = [int(kv.value) for kv in st.values if kv.key == "count"]
            if count:
                self.contacts[st.name] = count[0]

    def test_both_robots_arrive_without_contact(self):
        limit = rospy.get_param("~sim_time_limit", 200.0)
        tol = rospy.get_param("~goal_tolerance", 0.1)
        deadline = time.time() + 240.0          # wall-clock guard; the bound that matters is sim time
        while time.time() < deadline and len(self.plans) < len(ROBOTS) and len(self.results) < len(ROBOTS):
            time.sleep(0.1)
        t0 = rospy.Time.now().to_sec()          # both planned (or both ended without a plan)
        while time.time() < deadline and len(self.results) < len(ROBOTS):
            if rospy.Time.now().to_sec() - t0 > limit:
                break
            time.sleep(0.2)
        sim_t = rospy.Time.now().to_sec() - t0
        self.assertEqual(sorted(self.results), list(ROBOTS),
                         f"results {sim_t:.0f} s of sim time after both plans (limit {limit:.0f} s): {self.results}")
        for r, res in self.results.items():
            self.assertTrue(res["success"], f"{r}: {res['status']} {res['reason']}")
            self.assertTrue(res["arrived"], f"{r} did not arrive: {res}")
            self.assertLessEqual(res["goal_error"], tol, f"{r} goal error {res['goal_error']:.3f} m")
            self.assertEqual(res["contacts"], 0, f"{r} touched something: {res}")
            self.assertGreater(res["path_length"], 0.0)
            self.assertGreaterEqual(res["driven_distance"], 0.8 * res["path_length"])
        self.assertLessEqual(sim_t, limit)
        time.sleep(0.5)
        self.assertEqual(set(self.contacts), set(ROBOTS), f"contacts seen: {self.contacts}")
        self.assertEqual(sum(self.contacts.values()), 0, f"the simulator counted contacts: {self.contacts}")
        if rospy.get_param("~expect_growth", False):
            self._check_growth()
        if rospy.get_param("~expect_crossing", False):
            self._check_paths_cross()
        if rospy.get_param("~expect_markers", True):
            for r in ROBOTS:
                self._check_markers(r)
                self.assertGreater(len(self.plans[r].poses), 1)
                self.assertEqual(self.plans[r].header.frame_id, "map")

    def _check_growth(self):
        """visualize_growth: the tree is drawn growing, frame by frame, at no more than 10 Hz of sim time."""
        for r in ROBOTS:
            counts = [n for _, n in self.growth[r]]
            # The first plan's drawing ends where the count first drops: a replan (giving way, a
            # blocked path) publishes a new tree after it.
            end = next((i for i in range(1, len(counts)) if counts[i] < counts[i - 1]), len(counts))
            frames, counts = self.growth[r][:end], counts[:end]
            self.assertGreaterEqual(len(set(counts)), 5, f"{r}: only {len(set(counts))} distinct tree frames: {counts}")
            self.assertLess(counts[0], counts[-1])
            mean_gap = (frames[-1][0] - frames[0][0]) / (len(frames) - 1)   # sim time, as received
            self.assertGreater(mean_gap, 0.09, f"{r}: frames {mean_gap:.3f} s apart (> 10 Hz)")
            self.assertLess(self.results[r]["plan_time_s"], 0.5, "drawing leaked into the planning time")

    def _check_paths_cross(self):
        """The two planned paths intersect, so the scenario really tests the coordination."""
        a = [(p.pose.position.x, p.pose.position.y) for p in self.plans["r1"].poses]
        b = [(p.pose.position.x, p.pose.position.y) for p in self.plans["r2"].poses]

        def cross(p1, p2, q1, q2):
            def orient(a, b, c):
                return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
            return (orient(p1, p2, q1) * orient(p1, p2, q2) < 0) and (orient(q1, q2, p1) * orient(q1, q2, p2) < 0)

        self.assertTrue(any(cross(a[i], a[i + 1], b[j], b[j + 1])
                            for i in range(len(a) - 1) for j in range(len(b) - 1)), "the paths do not cross")

    def _check_markers(self, robot):
        arr = self.markers[robot]
        self.assertEqual(arr.markers[0].action, Marker.DELETEALL)
        kinds = {(m.ns, m.type) for m in arr.markers[1:]}
        walls = getattr(Marker, rospy.get_param("~wall_marker", "CUBE"))   # CYLINDER in a world of pillars
        for ns, kind in (("walls", walls), (f"{robot}/nodes", Marker.SPHERE_LIST),
                         (f"{robot}/edges", Marker.LINE_LIST), (f"{robot}/start", Marker.POINTS),
                         (f"{robot}/goal", Marker.POINTS), (f"{robot}/path", Marker.LINE_STRIP)):
            self.assertIn((ns, kind), kinds, f"{robot}: no {ns} marker; got {sorted(kinds)}")
        for m in arr.markers:
            self.assertEqual(m.header.frame_id, "map")
        path = [m for m in arr.markers if m.ns == f"{robot}/path"][0]
        expected = {"r1": (1.0, 0.0, 0.0), "r2": (0.0, 0.0, 0.0)}[robot]
        self.assertEqual((path.color.r, path.color.g, path.color.b), expected)


if __name__ == "__main__":
    rospy.init_node("test_two_robots")
    rostest.rosrun("path_planning", "test_two_robots", TwoRobotsTest)
