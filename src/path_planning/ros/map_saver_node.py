"""map_saver: save the next ``map`` (nav_msgs/OccupancyGrid) as ``<mapname>.pgm`` + ``<mapname>.yaml``.

``map_saver [--occ 65] [--free 25] [-f mapname]`` — the arguments and the output of
ros-planning/navigation's map_saver (mapio.save_map writes them byte for byte), then exits.
"""
from __future__ import annotations

import argparse
import sys

import rospy
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from path_planning.mapio import MapError, save_map
from path_planning.ros.map_msgs import from_msg
from path_planning.ros.faults import init_node


def parse_args(argv):
    p = argparse.ArgumentParser(prog="map_saver", description="Save the map topic as PGM + YAML (map_saver format).")
    p.add_argument("--occ", type=int, default=65, help="occupied threshold, 1..100 (default 65)")
    p.add_argument("--free", type=int, default=25, help="free threshold, 0..100, below --occ (default 25)")
    p.add_argument("-f", dest="mapname", default="map", help="map name, may include a path (default 'map')")
    a = p.parse_args(argv)
    if not 1 <= a.occ <= 100:
        p.error(f"--occ {a.occ} must be in 1..100")
    if not 0 <= a.free <= 100:
        p.error(f"--free {a.free} must be in 0..100")
    if not a.free < a.occ:
        p.error(f"--free {a.free} must be below --occ {a.occ}")
    return a


class MapSaverNode:
    """Saves the first map it receives, then signals shutdown."""

    def __init__(self, mapname: str, occ: int, free: int):
        self.mapname, self.occ, self.free = mapname, occ, free
        self.saved = False
        self.error = None
        rospy.loginfo("map_saver: waiting for the map")
        self.sub = rospy.Subscriber("map", OccupancyGridMsg, self.on_map, queue_size=1)

    def on_map(self, msg: OccupancyGridMsg) -> None:
        if self.saved:
            return
        grid = from_msg(msg)
        rospy.loginfo("map_saver: received a %d x %d map @ %.3f m/pix", grid.width, grid.height, grid.resolution)
        try:
            pgm, yml = save_map(grid, self.mapname, self.occ, self.free)
        except (MapError, OSError) as exc:
            self.error = f"map_saver: cannot write {self.mapname}.pgm/.yaml: {exc}"
            rospy.logerr(self.error)
        else:
            rospy.loginfo("map_saver: wrote %s and %s", pgm, yml)
        self.saved = True
        self.sub.unregister()
        rospy.signal_shutdown("map saved")


def main(argv=None):
    args = parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    init_node("map_saver", anonymous=True)
    node = MapSaverNode(args.mapname, args.occ, args.free)
    rospy.spin()
    sys.exit(1 if node.error or not node.saved else 0)
