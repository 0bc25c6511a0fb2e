"""Two or more robots on crossing paths: fixed-priority reservation of the remaining path.

Every robot announces its *remaining* path (from where it is to its goal). A robot yields to every
robot of higher priority (a lower ``priority`` number): it does not enter a stretch of its own path
that passes within ``safe_distance`` of a higher-priority robot's remaining path, and waits before
it until that robot has gone by (its remaining path no longer comes near). A robot already inside
such a stretch keeps moving, to get out of it. As a last guard, any robot stops while another robot
is closer than ``stop_distance`` in front of it. Priorities are fixed, so two robots never wait for
each other: the highest-priority robot never yields on a reservation, and the others only wait for
robots that are moving on.

A robot parked on the goal of its path announces a one-point path, so that others keep clear of it.
A robot that waits for a parked robot would wait for ever: ``blocked_by_parked`` names it, and the
caller replans with :func:`parked_obstacles` added to its world. ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Optional, Sequence

import numpy as np

from path_planning.errors import ParamError
from path_planning.geometry import closest_on_polyline, point_to_polyline

@dataclass(frozen=True)
class CoordinationParams:
    safe_distance: float = 0.5    # m, centre to path; > 2 x the Burger's 0.11 m half-diagonal + margins
    stop_distance: float = 0.4    # m, centre to centre, ahead of the robot: emergency stop
    lookahead: float = 0.25       # m, how far ahead of the robot a conflict makes it wait
    resolution: float = 0.05      # m, sampling of the own path

    def __post_init__(self):
        for name in ("safe_distance", "stop_distance", "lookahead", "resolution"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ParamError(f"coordination param {name}={v!r} must be a positive number")


@dataclass(frozen=True)
class Peer:
    """What a robot knows of another: its priority, pose (x, y, theta) and remaining path."""

    name: str
    priority: int
    pose: Sequence[float]
    remaining: np.ndarray   # (K, 2), K >= 1
    parked: bool = False    # arrived (or idle): it will not move on by itself


def remaining_path(path: np.ndarray, position: Sequence[float]) -> np.ndarray:
    """The rest of ``path`` from its point closest to ``position`` (prefixed by that point)."""
    path = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(path) == 1:
        return path.copy()
    closest, dist = closest_on_polyline(np.asarray(position[:2], dtype=float), path)
    i = int(np.argmin(dist[0]))
    return np.vstack([closest[0, i], path[i + 1:]])


class Coordinator:
    """Decides, at each control step, whether a robot may move (speed scale 1) or must wait (0)."""

    def __init__(self, name: str, priority: int, params: Optional[CoordinationParams] = None):
        self.name = name
        self.priority = int(priority)
        self.params = params or CoordinationParams()
        self.reason = ""
        self.blocked_by_parked: Optional[str] = None

    def speed_scale(self, pose: Sequence[float], own_remaining: np.ndarray, peers: Dict[str, Peer]) -> float:
        """1.0 to go on, 0.0 to wait; ``self.reason`` says whom the robot waits for."""
        p = self.params
        x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
        self.reason = ""
        self.blocked_by_parked = None
        for peer in peers.values():
            if peer.name == self.name:
                continue
            dx, dy = peer.pose[0] - x, peer.pose[1] - y
            dist = math.hypot(dx, dy)
            ahead = dx * math.cos(th) + dy * math.sin(th) > 0.0
            if dist < p.stop_distance and ahead and (peer.priority < self.priority or self._peer_in_my_way(peer, own_remaining)):
                self.reason = f"{peer.name} {dist:.2f} m ahead"
                self.blocked_by_parked = peer.name if peer.parked else None
                return 0.0
        own = np.asarray(own_remaining, dtype=float).reshape(-1, 2)
        probe = self._ahead(own, p.lookahead)
        for peer in sorted(peers.values(), key=lambda q: q.priority):
            if peer.name == self.name or peer.priority >= self.priority:
                continue
            d = point_to_polyline(probe, peer.remaining)
            if d[0] >= p.safe_distance and np.any(d < p.safe_distance):
                self.reason = f"yielding to {peer.name} (its path crosses mine ahead)"
                self.blocked_by_parked = peer.name if peer.parked else None
                return 0.0
        return 1.0

    def _peer_in_my_way(self, peer: Peer, own: np.ndarray) -> bool:
        own = np.asarray(own, dtype=float).reshape(-1, 2)
        probe = self._ahead(own, self.params.stop_distance + self.params.lookahead)
        return bool(np.min(np.linalg.norm(probe - np.asarray(peer.pose[:2]), axis=1)) < self.params.stop_distance)

    def _ahead(self, own: np.ndarray, length: float) -> np.ndarray:
        """Points every ``resolution`` along the first ``length`` metres of ``own``."""
        if len(own) == 1:
            return own.copy()
        seg = np.linalg.norm(np.diff(own, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.arange(0.0, min(length, cum[-1]) + 1e-9, self.params.resolution)
        x = np.interp(s, cum, own[:, 0])
        y = np.interp(s, cum, own[:, 1])
        return np.column_stack([x, y])


def parked_obstacles(peers: Dict[str, "Peer"], clearance: float, params: Optional[CoordinationParams] = None):
    """Square virtual obstacles on the parked peers, sized so that a path planned at ``clearance``
    around them passes at least ``safe_distance`` from their centres."""
    from path_planning.world import Box

    p = params or CoordinationParams()
    half = max(p.safe_distance - clearance, 0.0) + 0.05
    return [Box(name=f"robot_{q.name}", cx=float(q.pose[0]), cy=float(q.pose[1]), size_x=2 * half,
                size_y=2 * half, kind="virtual") for q in peers.values() if q.parked]
