#!/usr/bin/python3
"""rostest: a world of shapes as markers — round footprints as CYLINDERs (their radius), meshes as
closed LINE_STRIP outlines, on the world_markers node and on both planners' marker topics.

Params (private): ``cylinders`` and ``outlines`` (how many of each the world has); ``skip_reason``
(skip, saying why: the world's data is absent)."""
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray


class ShapeMarkersTest(unittest.TestCase):
    def setUp(self):
        if rospy.get_param("~skip_reason", ""):
            self.skipTest(rospy.get_param("~skip_reason"))

    def check(self, topic, ns):
        msg = rospy.wait_for_message(topic, MarkerArray, timeout=45)
        walls = [m for m in msg.markers if m.ns == ns]
        cyl = [m for m in walls if m.type == Marker.CYLINDER]
        lines = [m for m in walls if m.type == Marker.LINE_STRIP]
        self.assertEqual(len(cyl), rospy.get_param("~cylinders"), topic)
        self.assertEqual(len(lines), rospy.get_param("~outlines"), topic)
        for m in cyl:
            self.assertAlmostEqual(m.scale.x, 0.30, places=6)      # the pillars: r 0.15
        for m in lines:
            self.assertGreaterEqual(len(m.points), 4)
            self.assertEqual((m.points[0].x, m.points[0].y), (m.points[-1].x, m.points[-1].y))
        self.assertEqual(len({m.id for m in walls}), len(walls), "marker ids must be unique")

    def test_world_markers_node(self):
        self.check("/world_markers/markers", "walls")

    def test_planner_markers(self):
        for r in ("r1", "r2"):
            msg = rospy.wait_for_message(f"/{r}/planner/markers", MarkerArray, timeout=45)
            ns = {m.ns for m in msg.markers if m.type == Marker.CYLINDER}
            self.assertEqual(len(ns), 1, ns)
            self.check(f"/{r}/planner/markers", ns.pop())


if __name__ == "__main__":
    rospy.init_node("test_shape_markers")
    rostest.rosrun("path_planning", "test_shape_markers", ShapeMarkersTest)
