"""Frontier exploration of any world, explore_lite's way, for every robot of ``~robots`` on one
shared map (``~map_topic``, the mapper's ``/map``).

Every ``1/~planner_frequency`` s of sim time: the frontiers of the map as seen from the robots (tf
``map → <robot>/base_footprint``, :mod:`path_planning.mapping.frontiers`); a robot without a goal
gets the cheapest frontier no other robot is heading for, sent as a MoveBase goal to
``/<robot>/move_base`` (the explorer is an actionlib client like any other). A goal is blacklisted
when move_base aborts it, when the robot gets no closer to it (along the map's free cells nor in a
straight line) for ``~progress_timeout`` s, or once
reached (a frontier left where a robot stood cannot be seen from there); a robot whose frontier got
explored on the way is sent to the next one; a robot whose move_base server left (its planner
died) gets no goals until it is back, and its goal goes to the others. When no frontier is left
(on two successive maps), the robots stop, the map is saved to ``~map_file`` (map_saver format)
and the node exits (with a warning naming any robot the package's mapper has lost then, from
``/mapper/scans``); after ``~max_time`` s it stops regardless, saying what was left. No new map for
``~map_timeout`` s of sim time (the mapper stopped or died) ends the exploration unfinished: an
error, the robots stopped, no map saved, exit status 1; so does a map that cannot be saved.

Frontier parameters (private, all optional): ``~potential_scale``, ``~gain_scale``,
``~min_frontier_size``, ``~clearance``, ``~goal_reach``, ``~separation``, ``~blacklist_radius``,
``~region`` ([x_min, x_max, y_min, y_max]); an unknown private parameter is an error.
"""
from __future__ import annotations

import difflib
import json
import math
import sys
import threading
import time
from dataclasses import dataclass, fields
from typing import List, Optional, Tuple

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from std_msgs.msg import String

from path_planning.errors import ParamError, PathPlanningError, report
from path_planning.mapping.frontiers import (FrontierMap, FrontierParams, assign, closer, frontier_near,
                                             goal_distances, open_frontiers, return_goal)
from path_planning.ros.explorer_node import save_map_file
from path_planning.ros.fleet_peers import fleet_names
from path_planning.ros.map_msgs import from_msg
from path_planning.ros.faults import init_node

FAR = (math.inf, math.inf)   # no distance to a new goal yet
NODE_KEYS = {"robots", "map_topic", "map_file", "planner_frequency", "progress_timeout", "max_time", "frame_id",
             "map_timeout"}
FRONTIER_KEYS = {f.name for f in fields(FrontierParams)}
ENDED = {GoalStatus.ABORTED: "aborted", GoalStatus.REJECTED: "rejected", GoalStatus.LOST: "lost"}


class GoalClient(actionlib.SimpleActionClient):
    """A SimpleActionClient whose replaced goals end quietly. Sending a robot its next frontier
    while it drives to the last preempts the last at the server, which then reports it PREEMPTED;
    SimpleActionClient logs every such report as an error ("Got a transition callback on a goal
    handle that we're not tracking": nine in 45 s of exploration) although nothing went wrong."""

    def _handle_transition(self, gh):
        if gh == self.gh:
            super()._handle_transition(gh)

    def _handle_feedback(self, gh, feedback):
        if gh == self.gh:
            super()._handle_feedback(gh, feedback)


@dataclass
class Robot:
    name: str
    client: GoalClient
    goal: Optional[tuple] = None
    best: Tuple[float, float] = FAR  # closest it got to the goal, m: (along the map's free cells, straight)
    last_progress: float = 0.0      # sim time of the last 0.1 m of progress
    goals: int = 0
    gone: bool = False              # its move_base server left (its planner died): no goals for it
    returning: bool = False         # its goal is where the mapper last trusted it, not a frontier
    returned: Optional[int] = None  # the mapper's loss (its ``losses``) it was last sent back for

    def server_connected(self) -> bool:
        """Its move_base server still takes goals (the goal topic has a subscriber)."""
        return self.client.action_client.pub_goal.get_num_connections() > 0


def read_params():
    raw = dict(rospy.get_param("~", {}))
    unknown = sorted(set(raw) - NODE_KEYS - FRONTIER_KEYS)
    if unknown:
        hints = [f"~{k}" + (f" (did you mean ~{m[0]}?)" if (m := difflib.get_close_matches(k, NODE_KEYS | FRONTIER_KEYS, 1))
                            else "") for k in unknown]
        raise ParamError(f"unknown parameter(s) {', '.join(hints)}")
    fp = {k: raw[k] for k in FRONTIER_KEYS if k in raw}
    if "region" in fp:
        fp["region"] = tuple(float(v) for v in fp["region"]) if fp["region"] not in (None, "", []) else None
    return raw, FrontierParams(**fp)


class FrontierExplorerNode:
    def __init__(self):
        raw, self.params = read_params()
        names = list(raw["robots"]) if "robots" in raw else fleet_names()
        if not names or not all(isinstance(r, str) and r for r in names):
            raise ParamError(f"~robots must be a non-empty list of robot names, got {names!r}")
        self.frame = str(raw.get("frame_id", "map"))
        self.map_file = str(raw.get("map_file", ""))
        self.period = 1.0 / float(raw.get("planner_frequency", 1.0))
        self.progress_timeout = float(raw.get("progress_timeout", 30.0))
        self.max_time = float(raw.get("max_time", 1800.0))
        self.map_timeout = float(raw.get("map_timeout", 30.0))   # the mapper publishes every 2 s of sim time
        if not (self.period > 0 and self.progress_timeout > 0 and self.max_time > 0 and self.map_timeout > 0):
            raise ParamError("~planner_frequency, ~progress_timeout, ~max_time and ~map_timeout must be > 0")
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.lock = threading.Lock()
        self.map_msg = None
        self.map_at = None               # sim time the last map came
        self.failed = False
        self.blacklist: List[tuple] = []
        self.empty_since = None          # stamp of the first map with no frontier left
        self.done = False
        self.start = None
        rospy.Subscriber(str(raw.get("map_topic", "/map")), OccupancyGridMsg, self.on_map, queue_size=1,
                         buff_size=1 << 24)
        self.mapper_state = {}           # the package's mapper's /mapper/scans (none with another mapper)
        self.no_mapper_state_warned = False
        rospy.Subscriber("/mapper/scans", String, self.on_mapper_state, queue_size=1)
        self.robots = {}
        for r in names:
            c = GoalClient(f"/{r}/move_base", MoveBaseAction)
            rospy.loginfo("explorer: waiting for /%s/move_base", r)
            deadline = time.time() + 120.0
            while not c.wait_for_server(rospy.Duration(1.0)):
                if rospy.is_shutdown() or time.time() > deadline:
                    raise RuntimeError(f"explorer: no move_base action server at /{r}/move_base "
                                       f"(start the planner nodes: planner.launch.xml)")
            self.robots[r] = Robot(r, c)
        rospy.loginfo("explorer: exploring with %s, %s", ", ".join(names), self.params)
        self.timer = rospy.Timer(rospy.Duration(self.period), self.cycle)

    def on_map(self, msg: OccupancyGridMsg) -> None:
        with self.lock:
            self.map_msg, self.map_at = msg, rospy.get_time()

    def pose(self, r: str):
        try:
            t = self.tf.lookup_transform(self.frame, f"{r}/base_footprint", rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        return t.transform.translation.x, t.transform.translation.y

    # -- the cycle -----------------------------------------------------------------------------------
    def cycle(self, _event) -> None:
        if self.done:
            return
        with self.lock:
            msg, map_at = self.map_msg, self.map_at
        now = rospy.get_time()
        if msg is None:
            return
        if now - map_at > self.map_timeout:
            rospy.logerr("explorer: no new map on ~map_topic for %.0f s of sim time (~map_timeout %.0f s): the "
                         "mapper stopped or died; exploration ends unfinished and the map is not saved",
                         now - map_at, self.map_timeout)
            self.failed = True
            self.stop()
            return
        if self.start is None:
            self.start = now
        poses = {r: self.pose(r) for r in self.robots}
        missing = [r for r, p in poses.items() if p is None]
        if missing:
            rospy.logwarn_throttle(10, f"explorer: no pose of {', '.join(missing)} ({self.frame} -> "
                                       f"<robot>/base_footprint): waiting")
            return
        self._check_servers()
        fmap = FrontierMap(from_msg(msg), poses, self.params)
        retarget = self._follow_up(fmap, poses, now)
        self._send_lost_back(now)
        needing = [r for r, s in self.robots.items() if s.goal is None and not s.gone]
        kept = {r: s.goal for r, s in self.robots.items() if s.goal is not None and not s.returning}
        got = assign(fmap, needing, kept, self.blacklist, self.params)
        for r, f in got.items():
            self._send(self.robots[r], f, now)
        for r in needing:
            if r not in got:
                why = ("it stands on no free cell of the map (none within 0.5 m)" if fmap.start_cells.get(r) is None
                       else "no open frontier is reachable from it or left for it")
                rospy.loginfo_throttle(10, f"explorer: {r} has no frontier: {why}")
        for r in retarget:
            if self.robots[r].goal is None:
                self.robots[r].client.cancel_goal()     # its frontier is explored and none is left for it
        if now - self.start > self.max_time:
            left = open_frontiers(fmap, self.blacklist, self.params)
            rospy.logwarn("explorer: ~max_time %.0f s reached with %d frontiers left: stopping", self.max_time, len(left))
            self.finish(fmap)
            return
        lost = [r for r, s in self.robots.items()                             # cannot tell what it reaches
                if not s.gone and fmap.start_cells.get(r) is None]
        busy = lost or any(s.goal is not None for s in self.robots.values())
        if busy or open_frontiers(fmap, self.blacklist, self.params):
            self.empty_since = None
        elif self.empty_since is None:
            self.empty_since = msg.header.stamp
        elif msg.header.stamp > self.empty_since:
            self.finish(fmap)

    def _check_servers(self) -> None:
        """A robot whose move_base server left gets no goals, and its goal is free for the others
        (not blacklisted: nothing was wrong with it); it is taken back if its server returns."""
        for r, s in self.robots.items():
            connected = s.server_connected()
            if s.gone == connected:
                s.gone = not connected
                if s.gone:
                    rospy.logwarn("explorer: /%s/move_base is gone (its planner died or left): exploring without "
                                  "%s%s", r, r, "" if s.goal is None else f"; its goal ({s.goal[0]:.2f}, "
                                  f"{s.goal[1]:.2f}) is free for the others")
                    s.goal = None
                else:
                    rospy.logwarn("explorer: /%s/move_base is back: %s explores again", r, r)
        if all(s.gone for s in self.robots.values()):
            rospy.logwarn_throttle(30, "explorer: no robot's move_base is left: waiting for one")

    def _send_lost_back(self, now: float) -> None:
        """With ``return_when_lost`` set, a robot the mapper has lost for that many m goes back where its
        scans last matched the map (once per loss); once relocalized it explores again."""
        if (self.params.return_when_lost and not self.mapper_state and not self.no_mapper_state_warned
                and now - self.start > self.map_timeout):
            self.no_mapper_state_warned = True
            rospy.logwarn("explorer: ~return_when_lost is %.1f m, but nothing said on /mapper/scans for %.0f s (not "
                          "this package's mapper?): no lost robot will be sent back", self.params.return_when_lost,
                          now - self.start)
        for r, s in self.robots.items():
            st = self.mapper_state.get(r)
            if s.gone:
                continue
            if s.returning:
                if not (isinstance(st, dict) and st.get("lost")):
                    rospy.loginfo("explorer: %s relocalized on its way back: exploring again", r)
                    s.client.cancel_goal()
                    s.goal, s.returning = None, False
                continue
            goal = return_goal(st, self.params, s.returned)
            if goal is None:
                continue
            s.client.send_goal(self._goal(goal))   # preempts its frontier goal (not blacklisted: nothing was wrong with it)
            s.goal, s.best, s.last_progress, s.returning, s.returned = goal, FAR, now, True, st["losses"]
            rospy.logwarn("explorer: %s lost by the mapper for %.1f m: back to (%.2f, %.2f), where its scans last "
                          "matched the map, to relocalize there", r, st["lost_distance"], *goal)

    def _follow_up(self, fmap: FrontierMap, poses, now: float) -> List[str]:
        """End, blacklist or keep each robot's goal. Returns the robots whose frontier got explored."""
        retarget = []
        for r, s in self.robots.items():
            if s.goal is None:
                continue
            state = s.client.get_state()
            if s.returning:
                self._follow_return(s, state, goal_distances(fmap, r, poses[r], s.goal), now)
                continue
            if state == GoalStatus.SUCCEEDED:
                # a frontier still there once the robot stood at its goal cannot be seen from there
                rospy.loginfo("explorer: %s reached (%.2f, %.2f)", r, *s.goal)
                self.blacklist.append(s.goal)
                s.goal = None
            elif state in ENDED:
                rospy.logwarn("explorer: %s's goal (%.2f, %.2f) %s (%s): blacklisted", r, *s.goal, ENDED[state],
                              s.client.get_goal_status_text())
                self.blacklist.append(s.goal)
                s.goal = None
            elif state in (GoalStatus.PREEMPTED, GoalStatus.RECALLED):
                rospy.logwarn("explorer: %s's goal (%.2f, %.2f) was preempted by another client", r, *s.goal)
                s.goal = None
            else:
                best = closer(goal_distances(fmap, r, poses[r], s.goal), s.best)
                if best is not None:
                    s.best, s.last_progress = best, now
                elif now - s.last_progress > self.progress_timeout:
                    rospy.logwarn("explorer: %s made no progress to (%.2f, %.2f) for %.0f s: blacklisted",
                                  r, *s.goal, self.progress_timeout)
                    s.client.cancel_goal()
                    self.blacklist.append(s.goal)
                    s.goal = None
                elif frontier_near(fmap, s.goal, max(self.params.goal_reach, 0.5)) is None:
                    rospy.loginfo("explorer: %s's frontier at (%.2f, %.2f) is explored: next one", r, *s.goal)
                    s.goal = None
                    retarget.append(r)
        return retarget

    def _follow_return(self, s: Robot, state, d: Tuple[float, float], now: float) -> None:
        """A way back ends when reached, aborted or stalled (no closer, ``d`` m along the map and in a
        straight line, for the progress timeout; never blacklisted: it is no frontier); the robot
        explores again, lost or not."""
        best = closer(d, s.best)
        if best is not None:
            s.best, s.last_progress = best, now
        ended = {GoalStatus.SUCCEEDED: "reached", GoalStatus.PREEMPTED: "preempted by another client",
                 GoalStatus.RECALLED: "preempted by another client", **ENDED}.get(state)
        if ended is None and now - s.last_progress > self.progress_timeout:
            ended = f"no progress for {self.progress_timeout:.0f} s"
            s.client.cancel_goal()
        if ended is not None:
            st = self.mapper_state.get(s.name)
            lost = "still lost" if isinstance(st, dict) and st.get("lost") else "relocalized"
            rospy.logwarn("explorer: %s's way back to (%.2f, %.2f) %s, %s: exploring again", s.name, *s.goal, ended, lost)
            s.goal, s.returning = None, False

    def _goal(self, xy) -> MoveBaseGoal:
        """A MoveBase goal at ``xy`` in the map frame, heading unset (identity)."""
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = self.frame
        g.target_pose.header.stamp = rospy.Time.now()
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = xy
        g.target_pose.pose.orientation.w = 1.0
        return g

    def _send(self, s: Robot, f, now: float) -> None:
        s.client.send_goal(self._goal(f.goal))
        s.goal, s.best, s.last_progress = f.goal, FAR, now
        s.goals += 1
        rospy.loginfo("explorer: %s -> frontier of %.1f m at (%.2f, %.2f), %.1f m away, cost %.2f", s.name, f.size,
                      f.goal[0], f.goal[1], f.distance[s.name], f.cost(s.name, self.params))

    def stop(self) -> None:
        """No more goals: cancel the robots' (their planners stop them)."""
        self.done = True
        self.timer.shutdown()
        for s in self.robots.values():
            if s.goal is not None:
                s.client.cancel_goal()

    def on_mapper_state(self, msg: String) -> None:
        try:
            self.mapper_state = json.loads(msg.data)
        except ValueError:
            rospy.logwarn("explorer: /mapper/scans is not JSON: %.80s", msg.data)

    def lost_robots(self) -> List[str]:
        """The robots the mapper had lost at its last map, with how far each drove since."""
        return [f"{r} ({st.get('lost_distance', 0.0):.1f} m)" for r, st in sorted(self.mapper_state.items())
                if isinstance(st, dict) and st.get("lost")]

    def finish(self, fmap: FrontierMap) -> None:
        self.stop()
        known = int((fmap.free | (fmap.grid.data >= 65)).sum()) * fmap.res ** 2
        rospy.loginfo("explorer: exploration finished after %.0f s of sim time: %.1f m² known, %s; %d goals "
                      "blacklisted, %d frontiers without a reachable goal", rospy.get_time() - self.start, known,
                      ", ".join(f"{s.name} {s.goals} goals" for s in self.robots.values()), len(self.blacklist),
                      len(fmap.unreachable))
        lost = self.lost_robots()
        if lost:
            rospy.logwarn("explorer: the map is saved while the mapper has lost %s: the walls mapped since "
                          "are at poses it could not check against the map", ", ".join(lost))
        if self.map_file and not save_map_file(fmap.grid, self.map_file, "explorer"):
            self.failed = True   # the map the run was for is lost: exit 1
        rospy.signal_shutdown("exploration finished")


def main(argv=None):
    init_node("explorer")
    try:
        node = FrontierExplorerNode()
    except (PathPlanningError, TypeError) as exc:   # TypeError: a parameter of the wrong type
        sys.exit(report("explorer", exc, rospy.logfatal))
    except RuntimeError as exc:
        rospy.logfatal(str(exc))
        sys.exit(1)
    while not rospy.is_shutdown() and not node.failed:
        time.sleep(0.2)
    if node.failed:   # no new map, or it could not be saved
        time.sleep(0.5)   # the cancels go out
        rospy.signal_shutdown("exploration failed")
        sys.exit(1)
