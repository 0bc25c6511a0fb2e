#!/usr/bin/python3
"""rostest: a short mapping run publishes a thesis-format /map that lies on the world's walls, and
map_server's static_map serves the committed map exactly as the file loads."""
import os
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
import tf2_ros
from nav_msgs.msg import MapMetaData, Odometry, OccupancyGrid
from nav_msgs.srv import GetMap

from path_planning.mapio import load_map
from path_planning.mapping.metrics import map_quality
from path_planning.ros.map_msgs import from_msg
from path_planning.world import load_world, package_root


class MappingRunTest(unittest.TestCase):
    def test_map_from_a_short_run_lies_on_the_walls(self):
        rospy.wait_for_message("/r1/mapped_pose", PoseStamped, timeout=30)
        rospy.wait_for_message("/r2/mapped_pose", PoseStamped, timeout=30)
        deadline = time.time() + 30
        grid = None
        while time.time() < deadline:  # wait until both robots' surroundings are in
            grid = from_msg(rospy.wait_for_message("/map", OccupancyGrid, timeout=10))
            if np.count_nonzero(grid.data == 100) > 300:
                break
        self.assertEqual((grid.width, grid.height), (400, 400))
        self.assertAlmostEqual(grid.resolution, 0.05, places=6)
        self.assertEqual(grid.origin, (-10.0, -10.0, 0.0))
        self.assertEqual(grid.frame_id, "map")
        self.assertTrue(set(np.unique(grid.data)) <= {-1, 0, 100})
        q = map_quality(grid, load_world(os.path.join(package_root(), "worlds", "mundo.world")))
        self.assertGreater(q.occupied_cells, 300, q)
        self.assertGreater(q.precision, 0.9, q)
        free = np.count_nonzero(grid.data == 0) * 0.05 ** 2
        self.assertGreater(free, 10.0, "m² of free space")
        meta = rospy.wait_for_message("/map_metadata", MapMetaData, timeout=10)
        self.assertEqual((meta.width, meta.height), (400, 400))
        # the simulator's perfect map -> odom is off: the mapper's corrected one links the robots to map
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        truth = rospy.wait_for_message("/r1/ground_truth", Odometry, timeout=10).pose.pose.position
        t = buf.lookup_transform("map", "r1/base_footprint", rospy.Time(0), rospy.Duration(10.0))
        self.assertEqual(t.header.frame_id, "map")
        self.assertLess(np.hypot(t.transform.translation.x - truth.x, t.transform.translation.y - truth.y), 0.3)

    def test_static_map_serves_the_committed_map(self):
        rospy.wait_for_service("/static/static_map", timeout=30)
        served = from_msg(rospy.ServiceProxy("/static/static_map", GetMap)().map)
        expect = load_map(os.path.join(package_root(), "maps", "mapa.yaml"))
        self.assertTrue(np.array_equal(served.data, expect.data))
        self.assertEqual(served.origin, expect.origin)
        latched = from_msg(rospy.wait_for_message("/static/map", OccupancyGrid, timeout=10))
        self.assertTrue(np.array_equal(latched.data, expect.data))


if __name__ == "__main__":
    rospy.init_node("test_mapping_node")
    rostest.rosrun("path_planning", "test_mapping_run", MappingRunTest)
