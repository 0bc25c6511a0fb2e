"""What a planner node knows of the rest of the fleet, over topics only (robots may run on other hosts).

Every robot's planner publishes ``/rX/planner/reserved`` (nav_msgs/Path: its remaining path, or its
position when parked) when it changes and every ``HEARTBEAT`` s of sim time, and ``/rX/planner/status``
(std_msgs/String, latched JSON: ``priority``, ``parked``, ``returning``, ``waiting_for``,
``starving``); the poses come from tf, and a peer's announced path is cut at where tf says the peer
is now (the stretch it has driven since is not reserved). Announcing at every tick instead, eight
robots sent each other 280 paths per second of sim time, more than their /tf and /clock together. The fleet's robots are the
node's ``~robots`` or, when not given, the ``/fleet/robots`` parameter that the fleet launch sets, so
a planner started by a second roslaunch on another host finds its peers through the master. A peer
that stops announcing its path (:mod:`path_planning.liveness`) is parked where it stands, and logged.
"""
from __future__ import annotations

import json
import time
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np
import rospy
from nav_msgs.msg import Path
from std_msgs.msg import String

from path_planning.coordination import Peer, bounding_box, remaining_path
from path_planning.errors import ParamError
from path_planning.liveness import Liveness
from path_planning.ros.conversions import path_points

HEARTBEAT = 0.5   # s of sim time between announcements of an unchanged path: four per liveness timeout

def fleet_robots(robot: str) -> List[str]:
    """The fleet's robot names in priority order: ``~robots``, else ``/fleet/robots``, else only this one."""
    robots = rospy.get_param("~robots", None)
    if robots in (None, "", []):
        robots = rospy.get_param("/fleet/robots", None)
    if robots in (None, "", []):
        rospy.logwarn("%s: neither ~robots nor /fleet/robots is set: no peers to coordinate with", robot)
        robots = [robot]
    if isinstance(robots, str):
        robots = [r for r in robots.replace(",", " ").split() if r]
    robots = [str(r) for r in robots]
    if robot not in robots:
        robots.append(robot)
    return robots


def fleet_names(wait: float = 30.0) -> List[str]:
    """``~robots``, else ``/fleet/robots`` as soon as the fleet's launch file (started beside this
    node) has set it; an error after ``wait`` s of wall time (start-up, not a throttle)."""
    robots = rospy.get_param("~robots", None)
    deadline = time.monotonic() + wait
    while robots in (None, "", []) and not rospy.is_shutdown():
        robots = rospy.get_param("/fleet/robots", None)
        if robots in (None, "", []):
            if time.monotonic() > deadline:
                raise ParamError(f"neither ~robots nor /fleet/robots (the fleet launch's) was set within {wait:g} s")
            time.sleep(0.2)
    return [str(r) for r in robots or []]


class FleetPeers:
    """Subscribes to every peer's reserved path and status; publishes this robot's status."""

    def __init__(self, robot: str, robots: List[str], priority: int, pose_of: Callable[[str], Optional[np.ndarray]]):
        self.robot, self.robots, self.priority, self.pose_of = robot, robots, int(priority), pose_of
        self.paths: Dict[str, Tuple[np.ndarray, tuple]] = {}   # announced path, its bounding box
        self.status: Dict[str, dict] = {}
        self._last = None
        self.liveness = Liveness()
        self.pub_status = rospy.Publisher("planner/status", String, queue_size=1, latch=True)
        for other in robots:
            if other != robot:
                rospy.Subscriber(f"/{other}/planner/reserved", Path, self._on_path, callback_args=other, queue_size=1)
                rospy.Subscriber(f"/{other}/planner/status", String, self._on_status, callback_args=other, queue_size=5)

    def _on_path(self, msg: Path, name: str):
        self.liveness.heard(name, rospy.get_time(), time.monotonic())
        pts = path_points(msg)
        self.paths[name] = pts, (bounding_box(pts) if len(pts) else None)

    def _on_status(self, msg: String, name: str):
        try:
            self.status[name] = json.loads(msg.data)
        except ValueError:
            rospy.logwarn_throttle(10.0, "%s: unreadable status from %s: %r", self.robot, name, msg.data[:80])

    def peers(self) -> Dict[str, Peer]:
        """The peers whose pose tf knows, with their announced path, priority and mode."""
        out = {}
        now, wall = rospy.get_time(), time.monotonic()
        for name, silent, ago in self.liveness.changes(now, wall):
            if silent:
                rospy.logwarn("%s: %s went silent (no path announced for %.1f s): its reservation is void, "
                              "treating it as parked", self.robot, name, ago)
            else:
                rospy.loginfo("%s: %s is announcing its path again", self.robot, name)
        for other in self.robots:
            if other == self.robot:
                continue
            pose = self.pose_of(other)
            if pose is None:
                continue
            rem, box = self.paths.get(other, (None, None))
            if rem is None or not len(rem):
                rem, box = pose[:2].reshape(1, 2), None
            elif len(rem) > 1:
                rem = remaining_path(rem, pose)   # the box of the whole announced path still bounds it
            st = self.status.get(other, {})
            silent = self.liveness.silent(other, now, wall)
            if silent:
                rem, box = pose[:2].reshape(1, 2), None
            out[other] = Peer(other, int(st.get("priority", self.robots.index(other))), pose, rem,
                              parked=silent or bool(st.get("parked", len(rem) <= 1)),
                              returning=bool(st.get("returning", False)), starving=bool(st.get("starving", False)),
                              bounds=box)
        return out

    def publish_status(self, mission) -> None:
        """This robot's status, when it changed."""
        st = {"priority": self.priority, "parked": mission.state.value != "driving", "returning": mission.returning,
              "waiting_for": mission.waiting_for, "siding": mission.siding is not None, "starving": mission.starving}
        if st != self._last:
            self.pub_status.publish(String(data=json.dumps(st)))
            self._last = st
