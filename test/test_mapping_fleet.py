#!/usr/bin/python3
"""rostest: mapping.launch with a fleet file of three robots maps with all three: the fleet launch
names them in /fleet/robots, the mapper localizes each (``/ROBOT/mapped_pose``), every robot's
planner serves move_base and every robot drives off its spawn on the explorer's goals."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry


class MappingFleetTest(unittest.TestCase):
    def test_every_robot_of_the_fleet_explores(self):
        robots = rospy.get_param("~robots")
        rospy.wait_for_message("/map", OccupancyGrid, timeout=60)
        self.assertEqual(rospy.get_param("/fleet/robots"), robots)
        for r in robots:
            rospy.wait_for_message(f"/{r}/mapped_pose", PoseStamped, timeout=30)
        start = {r: rospy.wait_for_message(f"/{r}/odom", Odometry, timeout=10).pose.pose.position for r in robots}
        moved = {r: 0.0 for r in robots}

        def on_odom(msg, r):
            p = msg.pose.pose.position
            moved[r] = max(moved[r], math.hypot(p.x - start[r].x, p.y - start[r].y))

        subs = [rospy.Subscriber(f"/{r}/odom", Odometry, on_odom, callback_args=r) for r in robots]
        t_end = rospy.get_time() + 60.0     # sim time
        while not rospy.is_shutdown() and rospy.get_time() < t_end and min(moved.values()) < 0.5:
            rospy.sleep(0.5)
        for s in subs:
            s.unregister()
        self.assertTrue(all(d >= 0.5 for d in moved.values()), f"robots that did not drive 0.5 m in 60 s: {moved}")


if __name__ == "__main__":
    rospy.init_node("test_mapping_fleet")
    rostest.rosrun("path_planning", "test_mapping_fleet", MappingFleetTest)
