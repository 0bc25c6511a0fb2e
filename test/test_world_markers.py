#!/usr/bin/python3
"""rostest: the world_markers node publishes the walls and obstacles of mundo.world + prueba3."""
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray


class WorldMarkersTest(unittest.TestCase):
    def test_markers(self):
        msg = rospy.wait_for_message("/world_markers/markers", MarkerArray, timeout=30)
        first, rest = msg.markers[0], msg.markers[1:]
        self.assertEqual(first.action, Marker.DELETEALL)
        walls = [m for m in rest if m.ns == "walls"]
        obstacles = [m for m in rest if m.ns == "obstacles"]
        self.assertEqual(len(walls), 13)
        self.assertEqual(len(obstacles), 20)
        for m in rest:
            self.assertEqual(m.type, Marker.CUBE)
            self.assertEqual(m.header.frame_id, "map")
            self.assertEqual(m.color.a, 1.0)
        self.assertTrue(all(m.color.b == 1.0 for m in walls), "walls must be white")
        self.assertTrue(all(m.color.b == 0.0 and m.color.r == 1.0 for m in obstacles), "obstacles must be yellow")
        # Wall_47 (vertical, 2.25 m long) as the thesis world has it
        w = min(walls, key=lambda m: (m.pose.position.x - 0.049) ** 2 + (m.pose.position.y - 3.102) ** 2)
        self.assertAlmostEqual(w.pose.position.x, 0.049, places=3)
        self.assertAlmostEqual(w.scale.x, 2.25, places=3)


if __name__ == "__main__":
    rospy.init_node("test_world_markers")
    rostest.rosrun("path_planning", "test_world_markers", WorldMarkersTest)
