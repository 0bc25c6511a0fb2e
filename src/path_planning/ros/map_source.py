"""The planner node's map source: ``~map_source`` ``world`` (the SDF world, the default), ``map``
(the OccupancyGrid on ``~map_topic``, default ``/map``, from the map server or the mapper, with its
``<topic>_updates`` patches) or ``both`` (the grid plus the virtual obstacles). ``~allow_unknown``
lets plans cross unknown cells (exploration). Every new map is inflated by the planner's clearance
(:mod:`path_planning.navmap`); when it blocks the path being driven, the robot replans from where it
is, and stops if there is no way left. ``~replan_slack`` (m, default 0.1): the path counts as
blocked only where it passes within clearance − slack of the new map's obstacles (as a costmap's
lethal core inside its inflation): walls appearing a cell off do not make the robot replan at every
map.
"""
from __future__ import annotations

import threading
import time

import rospy
from map_msgs.msg import OccupancyGridUpdate
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg

from path_planning.mapio import MapError
from path_planning.mission import State
from path_planning.params import ParamError
from path_planning.navmap import MAP_SOURCES, apply_update, checker_for, first_blocked
from path_planning.ros.map_msgs import from_msg
from path_planning.world import World


class MapSource:
    def __init__(self, node):
        self.node = node
        self.source = str(rospy.get_param("~map_source", "world"))
        if self.source not in MAP_SOURCES:
            raise ParamError(f"~map_source={self.source!r} must be one of {', '.join(MAP_SOURCES)}")
        self.allow_unknown = bool(rospy.get_param("~allow_unknown", False))
        self.topic = rospy.resolve_name(str(rospy.get_param("~map_topic", "/map")))
        self.slack = float(rospy.get_param("~replan_slack", 0.1))
        if not 0 <= self.slack < node.params.clearance:
            raise ParamError(f"~replan_slack={self.slack} must be in [0, clearance {node.params.clearance})")
        self._lock = threading.Lock()
        self.grid = None
        self._pending = None
        self.maps = 0
        if self.source == "world":
            return
        walls = node.world.walls
        node.world = node.mission.world = World(node.world.virtual, node.world.bounds, node.world.source)
        rospy.loginfo("%s: planning on the map from %s (%s, allow_unknown %s); the %d walls of %s are not used",
                      node.robot, self.topic, self.source, self.allow_unknown, len(walls), node.world.source)
        if self.source == "map" and node.world.virtual:
            rospy.logwarn("%s: ~map_source=map ignores the %d virtual obstacles of '%s' (%s); "
                          "use map_source:=both to keep them", node.robot, len(node.world.virtual),
                          node.obstacles, ", ".join(b.name for b in node.world.virtual))
        rospy.Subscriber(self.topic, OccupancyGridMsg, self._on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber(self.topic + "_updates", OccupancyGridUpdate, self._on_update, queue_size=10)

    # -- map callbacks -----------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGridMsg) -> None:
        frame = msg.header.frame_id.strip("/")
        if frame not in ("", self.node.frame):
            rospy.logerr_throttle(10, f"{self.node.robot}: map on {self.topic} is in frame '{frame}', not "
                                      f"'{self.node.frame}': ignored")
            return
        self._use(from_msg(msg))

    def _on_update(self, msg: OccupancyGridUpdate) -> None:
        with self._lock:
            grid = self.grid
        if grid is None:
            rospy.logwarn("%s: map update on %s_updates before any map: ignored", self.node.robot, self.topic)
            return
        try:
            self._use(apply_update(grid, msg.x, msg.y, msg.width, msg.height, msg.data))
        except MapError as exc:
            rospy.logerr("%s: %s_updates: %s", self.node.robot, self.topic, exc)

    def _use(self, grid) -> None:
        checker = checker_for(self.source, self.node.world, grid, self.node.params.clearance, self.allow_unknown)
        with self._lock:
            self.grid, self._pending = grid, checker
            self.maps += 1

    # -- the control loop's side -------------------------------------------------------------------
    def wait(self, timeout: float = 300.0) -> None:
        """Until the first map arrived (source map/both); RuntimeError naming the topic after ``timeout``."""
        if self.source == "world":
            return
        deadline = time.time() + timeout
        rospy.loginfo("%s: waiting for a map on %s (map_source %s)", self.node.robot, self.topic, self.source)
        while self._pending is None and self.maps == 0:
            if rospy.is_shutdown():
                return
            if time.time() > deadline:
                raise RuntimeError(f"{self.node.robot}: no map on {self.topic} after {timeout:.0f} s "
                                   f"(~map_source={self.source}: start a map server or the mapper)")
            time.sleep(0.05)
        self.tick(None)

    def tick(self, pose) -> None:
        """Plan on the newest map; replan when it blocks the rest of the path being driven."""
        with self._lock:
            checker, self._pending = self._pending, None
        if checker is None:
            return
        m = self.node.mission
        m.use_checker(checker)
        if pose is None or m.state != State.DRIVING or m.goal is None:
            return
        rest = m.remaining(pose)
        k = first_blocked(checker.with_clearance(checker.clearance - self.slack) if self.slack else checker, rest)
        if k is None:
            return
        rospy.logwarn("%s: the new map blocks the path at (%.2f, %.2f): replanning to (%.2f, %.2f)",
                      self.node.robot, rest[k][0], rest[k][1], m.goal[0], m.goal[1])
        self.node.start_goal(m.goal.copy(), pose)   # no path: the mission stops (move_base aborts)
