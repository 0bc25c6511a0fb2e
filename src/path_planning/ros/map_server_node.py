"""map_server: load a map_server YAML + image and serve it.

``map_server mapa.yaml`` — as ros-planning/navigation's map_server: latched ``map``
(nav_msgs/OccupancyGrid) and ``map_metadata``, the ``static_map`` service (nav_msgs/GetMap), frame
``~frame_id`` (default ``map``). The file is read by mapio's map_server rules; a bad file ends the
node at start-up with a message naming the file and the field.
"""
from __future__ import annotations

import sys

import rospy
from nav_msgs.msg import MapMetaData
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.srv import GetMap, GetMapResponse

from path_planning.errors import EXIT_INPUT, PathPlanningError, report
from path_planning.mapio import load_map
from path_planning.ros.map_msgs import metadata, to_msg

USAGE = "usage: map_server <map.yaml>   (private param ~frame_id, default 'map')"


class MapServerNode:
    def __init__(self, grid):
        frame_id = rospy.get_param("~frame_id", "map")
        stamp = rospy.Time.now()
        self.msg = to_msg(grid, stamp, frame_id)
        self.meta = metadata(grid, stamp)
        self.map_pub = rospy.Publisher("map", OccupancyGridMsg, queue_size=1, latch=True)
        self.meta_pub = rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True)
        self.service = rospy.Service("static_map", GetMap, self.on_get_map)
        self.meta_pub.publish(self.meta)
        self.map_pub.publish(self.msg)
        rospy.loginfo("map_server: read a %d x %d map @ %.3f m/cell from %s", grid.width, grid.height,
                      grid.resolution, grid.source)

    def on_get_map(self, _req):
        return GetMapResponse(map=self.msg)


def main(argv=None):
    args = rospy.myargv(argv if argv is not None else sys.argv)[1:]
    if len(args) != 1 or args[0].startswith("-"):
        print(USAGE, file=sys.stderr)
        sys.exit(EXIT_INPUT)
    try:
        grid = load_map(args[0])  # before init_node: a bad file fails even without a master
    except PathPlanningError as exc:
        sys.exit(report("map_server", exc))
    rospy.init_node("map_server")
    MapServerNode(grid)
    rospy.spin()
