"""A node that shows the planning world in Rviz: its obstacle footprints and a virtual obstacle set, latched.

Useful on its own (look at a world or an obstacle set without starting planners, or over a bag).
"""
from __future__ import annotations

import sys

import rospy
from visualization_msgs.msg import MarkerArray

from path_planning.ros.markers import marker_array, world_markers
from path_planning.errors import PathPlanningError, report
from path_planning.world import build_world, parse_bounds
from path_planning.ros.faults import init_node


class WorldMarkersNode:
    """Publishes ``~markers`` (latched MarkerArray) for ``~world`` + ``~obstacles``."""

    def __init__(self):
        self.world_path = rospy.get_param("~world", "") or None
        self.obstacles = rospy.get_param("~obstacles", "none")
        self.frame_id = rospy.get_param("~frame_id", "map")
        world, oset = build_world(self.world_path, self.obstacles, bounds=parse_bounds(rospy.get_param("~bounds", "")),
                                  warn=rospy.logwarn)
        self.world = world
        self.pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        self.pub.publish(marker_array(world_markers(world, self.frame_id), self.frame_id))
        rospy.loginfo("world_markers: %d walls, %d round and %d other footprints, %d virtual obstacles (set '%s') on %s",
                      len(world.walls), len(world.circles), len(world.polygons), len(world.virtual), oset.name,
                      self.pub.resolved_name)


def main(argv=None):
    init_node("world_markers")
    try:
        WorldMarkersNode()
    except PathPlanningError as exc:
        sys.exit(report("world_markers", exc, rospy.logfatal))
    rospy.spin()
