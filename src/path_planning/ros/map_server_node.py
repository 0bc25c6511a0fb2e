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

from path_planning.errors import EXIT_INPUT, PathPlanningError, UsageError, report
from path_planning.mapio import grid_from_world, load_map
from path_planning.world import load_world
from path_planning.ros.map_msgs import metadata, to_msg
from path_planning.ros.faults import init_node

USAGE = ("usage: map_server <map.yaml> | map_server --world <file.world> [--resolution M]\n"
         "  (a world is rasterized over its bounds: a cell is occupied when its centre is inside a footprint\n"
         "   in the robot's height band; private param ~frame_id, default 'map')")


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


def world_grid(path: str, resolution: float):
    """A world's map: its footprints rasterized over its bounds."""
    world = load_world(path, warn=lambda m: print(f"map_server: {m}", file=sys.stderr))
    x0, x1, y0, y1 = world.bounds
    grid = grid_from_world(world, resolution, origin=(x0, y0), size=(x1 - x0, y1 - y0))
    grid.source = path
    return grid


def _resolution(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise UsageError(f"--resolution {text!r} is not a number of metres") from None


def main(argv=None):
    args = rospy.myargv(argv if argv is not None else sys.argv)[1:]
    world_mode = len(args) in (2, 4) and args[0] == "--world" and (len(args) == 2 or args[2] == "--resolution")
    if not world_mode and (len(args) != 1 or args[0].startswith("-")):
        print(USAGE, file=sys.stderr)
        sys.exit(EXIT_INPUT)
    try:  # before init_node: a bad file fails even without a master
        grid = world_grid(args[1], _resolution(args[3]) if len(args) == 4 else 0.05) if world_mode else load_map(args[0])
    except PathPlanningError as exc:
        sys.exit(report("map_server", exc))
    init_node("map_server")
    MapServerNode(grid)
    rospy.spin()
