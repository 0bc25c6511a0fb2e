"""The exploration node: drives every robot along its waypoint route on the mapper's pose estimate
(``/<robot>/mapped_pose``) until the routes are done or ``/map`` stops growing, then stops the
robots, saves the map (``~map_file``, map_saver format) and exits.

Params: ``~robots``, ``~routes`` ({robot: [[x, y], ...]}, default: the routes for mundo.world in
``path_planning.mapping.exploration``), ``~growth_window`` (s), ``~min_growth`` (m²), ``~max_time``
(s of sim time), ``~map_file`` (mapname without extension; empty: do not save).
"""
from __future__ import annotations

import os
import sys
import threading

import rospy
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from path_planning.errors import MapError, ParamError, PathPlanningError, report
from path_planning.mapio import save_map
from path_planning.mapping.exploration import (DEFAULT_ROUTES, GrowthMonitor, WaypointFollower,
                                               parse_routes)
from path_planning.ros.fleet_peers import fleet_names
from path_planning.ros.map_msgs import from_msg
from path_planning.ros.conversions import pose2d_of
from path_planning.ros.faults import init_node


class ExplorerNode:
    def __init__(self):
        self.robots = fleet_names()
        raw = rospy.get_param("~routes", None)
        routes = parse_routes(raw, "~routes") if raw else DEFAULT_ROUTES
        missing = [r for r in self.robots if r not in routes]
        if missing:
            raise ParamError(f"~routes has no route for robot(s) {', '.join(missing)}")
        self.growth = GrowthMonitor(float(rospy.get_param("~growth_window", 30.0)),
                                    float(rospy.get_param("~min_growth", 0.5)))
        self.max_time = float(rospy.get_param("~max_time", 600.0))
        self.map_file = rospy.get_param("~map_file", "")
        self.followers = {r: WaypointFollower(routes[r]) for r in self.robots}
        self.lock = threading.Lock()
        self.map_msg = None
        self.done = False
        self.saved = True   # false once a save failed
        self.start = None
        self.cmd_pubs = {r: rospy.Publisher(f"/{r}/cmd_vel", Twist, queue_size=1) for r in self.robots}
        for r in self.robots:
            rospy.Subscriber(f"/{r}/mapped_pose", PoseStamped, self.on_pose, callback_args=r, queue_size=1)
        rospy.Subscriber("/map", OccupancyGridMsg, self.on_map, queue_size=1, buff_size=1 << 20)
        rospy.loginfo("explorer: %s", ", ".join(f"{r}: {len(routes[r])} waypoints" for r in self.robots))

    def on_pose(self, msg: PoseStamped, robot: str) -> None:
        if self.done:
            return
        f = self.followers[robot]
        before = f.index
        v, w = f.command(pose2d_of(msg))
        if f.index != before:
            rospy.loginfo("explorer: %s reached waypoint %d/%d", robot, f.index, len(f.route))
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = v, w
        self.cmd_pubs[robot].publish(cmd)

    def on_map(self, msg: OccupancyGridMsg) -> None:
        with self.lock:
            self.map_msg = msg
        t = msg.header.stamp.to_sec()
        if self.start is None:
            self.start = t
        known = sum(1 for v in msg.data if v >= 0) * msg.info.resolution ** 2
        stopped = self.growth.update(t, known)
        routes_done = all(f.done for f in self.followers.values())
        timeout = t - self.start > self.max_time
        if not self.done and (stopped or routes_done or timeout):
            reason = "routes done" if routes_done else ("map stopped growing" if stopped else "max_time reached")
            rospy.loginfo("explorer: %s after %.0f s, %.1f m² mapped", reason, t - self.start, known)
            self.finish()

    def finish(self) -> None:
        self.done = True
        for p in self.cmd_pubs.values():
            p.publish(Twist())
        if self.map_file:
            with self.lock:
                grid = from_msg(self.map_msg)
            self.saved = save_map_file(grid, self.map_file, "explorer")
        rospy.signal_shutdown("exploration finished")


def save_map_file(grid, map_file: str, who: str) -> bool:
    """Save ``grid`` as MAPNAME.pgm + MAPNAME.yaml (map_saver format), the YAML naming the image
    relatively (as ``cd maps && map_saver -f mapa``); logs where it went or why not."""
    folder, name = os.path.split(os.path.abspath(map_file))
    try:
        os.chdir(folder)
        pgm, yml = save_map(grid, name)
    except (MapError, OSError) as exc:
        rospy.logerr("%s: cannot save the map to %s: %s", who, map_file, exc)
        return False
    rospy.loginfo("%s: map saved to %s and %s", who, os.path.join(folder, pgm), os.path.join(folder, yml))
    return True


def main(argv=None):
    init_node("explorer")
    try:
        node = ExplorerNode()
    except PathPlanningError as exc:
        sys.exit(report("explorer", exc, rospy.logfatal))
    rospy.spin()
    if not node.saved:   # the map the run was for is lost
        sys.exit(1)
