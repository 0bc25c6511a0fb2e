"""N robots on crossing, head-on or shared paths: ranked path reservation, giving way to a siding,
and a deadlock detector with a resolution. ROS-free.

Every robot announces its *remaining* path (from where it is to its goal) and its *rank*: robots
still on their way to their goal rank by their fleet priority (a lower number first); parked robots
(arrived or idle) and robots returning to a goal they reached once rank below every robot on its way.
Against every peer of higher rank a robot applies, in order:

1. **Give way.** A robot standing inside the band (``safe_distance``) around a higher-ranked,
   non-parked peer's remaining path is in its way: it drives to a *siding*, a free point outside the
   band of every higher-ranked path (:func:`siding_candidates`), and from there plans to its goal
   again. This is what resolves a head-on swap in a corridor too narrow to pass, a swap of places,
   and a parked robot standing on someone's path.
2. **Reservation.** A robot does not enter the band of a higher-ranked peer's remaining path: it waits
   at its edge until that peer has gone by. A robot already inside a band keeps moving, to get out.
3. **Emergency stop.** A robot stops while a peer is closer than ``stop_distance`` ahead of it (a
   higher-ranked one, or any that stands on its own path ahead).

The top-ranked moving robot never waits on a reservation, every robot in its way leaves it, and an
arrived robot drops below every robot still moving, so every robot arrives in turn. A robot that has
waited or given way for ``starve_after`` s on one goal is *starving* and ranks above every robot that
is not (among themselves by priority) until it arrives: a high-priority robot that keeps receiving
new goals cannot hold a lower one back for ever, and as the top starving robot never waits, each
starving robot arrives in turn. What the rules
cannot foresee (a siding that cannot be reached, a peer that replans onto a robot) shows as a robot
that makes no progress while it waits: :class:`DeadlockDetector` names it and the mission resolves it
(give way to a higher-ranked blocker, replan around a parked one with its corridor blocked).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import ParamError
from path_planning.geometry import nearest_on_polyline, point_to_polyline

@dataclass(frozen=True)
class CoordinationParams:
    safe_distance: float = 0.5    # m, centre to path; > 2 x the Burger's 0.11 m half-diagonal + margins
    stop_distance: float = 0.4    # m, centre to centre, ahead of the robot: emergency stop
    lookahead: float = 0.25       # m, how far ahead of the robot a conflict makes it wait
    resolution: float = 0.05      # m, sampling of the own path
    siding_margin: float = 0.15   # m, a siding lies this much outside every band it avoids
    siding_radius: float = 4.0    # m, sidings are searched this far from the robot
    siding_step: float = 0.15     # m, grid of the siding search
    deadlock_after: float = 6.0   # s of sim time waiting without progress before a deadlock is declared
    progress: float = 0.05        # m, moving this far counts as progress
    starve_after: float = 45.0    # s of sim time waiting or giving way on one goal before a robot ranks first

    def __post_init__(self):
        for name in ("safe_distance", "stop_distance", "lookahead", "resolution", "siding_margin",
                     "siding_radius", "siding_step", "deadlock_after", "progress", "starve_after"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParamError(f"coordination param {name}={v!r} must be a positive number")


@dataclass(frozen=True)
class Peer:
    """What a robot knows of another: priority, pose (x, y, theta), remaining path, and whether it is
    parked (arrived or idle: it will not move on by itself), returning to a goal it reached once, or
    starving (it has waited ``starve_after`` s on its goal)."""

    name: str
    priority: int
    pose: Sequence[float]
    remaining: np.ndarray   # (K, 2), K >= 1
    parked: bool = False
    returning: bool = False
    starving: bool = False
    bounds: Optional[Tuple[float, float, float, float]] = None   # of remaining (x0, y0, x1, y1), when known

    @property
    def box(self) -> Tuple[float, float, float, float]:
        """The bounding box of ``remaining``: ``bounds``, else computed (peers are rebuilt every
        control step, so the node passes the box it computed once per announced path)."""
        return self.bounds if self.bounds is not None else bounding_box(self.remaining)

    @property
    def rank(self) -> Tuple[int, int, int, str]:
        return rank_of(self.priority, self.parked or self.returning, self.name, self.starving)


def rank_of(priority: int, done: bool, name: str, starving: bool = False) -> Tuple[int, int, int, str]:
    """Lower ranks first: robots on their way (starving ones first), by priority, then parked and
    returning ones (the name breaks ties)."""
    return (1 if done else 0, 0 if starving and not done else 1, int(priority), name)


@dataclass
class Decision:
    """One control step's coordination outcome: ``scale`` 1 to go, 0 to wait (``waiting_for`` whom,
    ``reason`` why); ``give_way_to`` names the peers whose band the robot must leave."""

    scale: float = 1.0
    reason: str = ""
    waiting_for: Optional[str] = None
    blocked_by_parked: Optional[str] = None
    give_way_to: List[str] = field(default_factory=list)


SHORT_PATH = 64   # points: a shorter path is searched in plain Python (5 µs for 12 points, numpy 28 µs)


def remaining_path(path: np.ndarray, position: Sequence[float]) -> np.ndarray:
    """The rest of ``path`` from its point closest to ``position`` (prefixed by that point). Every
    control step cuts each driving peer's announced path so."""
    path = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(path) == 1:
        return path.copy()
    if len(path) <= SHORT_PATH:
        i, x, y = _nearest_on_short(path.tolist(), float(position[0]), float(position[1]))
    else:
        i, x, y = nearest_on_polyline(np.asarray(position[:2], dtype=float), path)
    out = np.empty((len(path) - i, 2))
    out[0] = x, y
    out[1:] = path[i + 1:]
    return out


def _nearest_on_short(path: List[List[float]], px: float, py: float) -> Tuple[int, float, float]:
    """geometry.nearest_on_polyline without numpy: (segment, x, y) of the closest point, the first
    of equally close ones."""
    best, bi, bx, by = math.inf, 0, path[0][0], path[0][1]
    ax, ay = path[0]
    for i in range(len(path) - 1):
        ex, ey = path[i + 1]
        dx, dy = ex - ax, ey - ay
        d2 = dx * dx + dy * dy
        t = ((px - ax) * dx + (py - ay) * dy) / d2 if d2 > 1e-12 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        cx, cy = ax + t * dx, ay + t * dy
        d = (px - cx) ** 2 + (py - cy) ** 2
        if d < best:
            best, bi, bx, by = d, i, cx, cy
        ax, ay = ex, ey
    return bi, bx, by


def in_way(point: Sequence[float], peer: Peer, distance: float) -> bool:
    """Whether ``point`` lies within ``distance`` of ``peer``'s remaining path, not counting the
    stretch just behind the peer (a robot following it is not in its way)."""
    rem = np.asarray(peer.remaining, dtype=float).reshape(-1, 2)
    if len(rem) < 2 or _box_gap(point, peer.box) >= distance:
        return False
    p = np.asarray(point[:2], dtype=float)
    if point_to_polyline(p[None], rem)[0] >= distance:
        return False
    if float(np.dot(p - rem[0], rem[1] - rem[0])) >= 0.0:
        return True
    return bool(point_to_polyline(p[None], _from_arc(rem, distance))[0] < distance)


def bounding_box(points) -> Tuple[float, float, float, float]:
    """(x0, y0, x1, y1) of ``points`` (K, 2), K >= 1."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def _box_gap(point: Sequence[float], box: Tuple[float, float, float, float]) -> float:
    """Distance from ``point`` to ``box`` (x0, y0, x1, y1): a lower bound of its distance to a
    polyline inside it, cheap enough to skip the far peers at every control step."""
    dx = max(box[0] - point[0], point[0] - box[2], 0.0)
    dy = max(box[1] - point[1], point[1] - box[3], 0.0)
    return math.hypot(dx, dy)


def _from_arc(poly: np.ndarray, s0: float) -> np.ndarray:
    """The polyline from arc length ``s0`` on (its last point when shorter)."""
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    if s0 >= cum[-1]:
        return poly[-1:].copy()
    start = np.array([np.interp(s0, cum, poly[:, 0]), np.interp(s0, cum, poly[:, 1])])
    return np.vstack([start, poly[cum > s0]])


class Coordinator:
    """Decides, at each control step, whether a robot may move, must wait, or must give way."""

    def __init__(self, name: str, priority: int, params: Optional[CoordinationParams] = None):
        self.name = name
        self.priority = int(priority)
        self.params = params or CoordinationParams()

    def decide(self, pose: Sequence[float], own_remaining: np.ndarray, peers: Dict[str, Peer],
               done: bool = False, siding: Optional[Sequence[float]] = None, starving: bool = False) -> Decision:
        """The decision for a robot at ``pose`` with ``own_remaining`` path; ``done``: it is parked or
        returning (ranks low); ``siding``: the point it is giving way to (checked instead of the pose);
        ``starving``: it has waited ``starve_after`` s on its goal (ranks high)."""
        p = self.params
        me = rank_of(self.priority, done, self.name, starving)
        x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
        others = [q for q in peers.values() if q.name != self.name]
        higher = sorted((q for q in others if q.rank < me), key=lambda q: q.rank)
        out = Decision()
        probe_point = (x, y) if siding is None else siding
        out.give_way_to = [q.name for q in higher if not q.parked and in_way(probe_point, q, p.safe_distance)]
        own = np.asarray(own_remaining, dtype=float).reshape(-1, 2)
        for q in others:
            dx, dy = q.pose[0] - x, q.pose[1] - y
            dist = math.hypot(dx, dy)
            ahead = dx * math.cos(th) + dy * math.sin(th) > 0.0
            if dist < p.stop_distance and ahead and (q.rank < me or self._peer_in_my_way(q, own)):
                return self._wait(out, q, f"{q.name} {dist:.2f} m ahead")
        probe = None   # the path ahead lies within lookahead of the pose
        for q in higher:
            if q.parked or _box_gap((x, y), q.box) >= \
                    p.safe_distance + p.lookahead:
                continue
            if probe is None:
                probe = self._ahead(own, p.lookahead)
            d = point_to_polyline(probe, q.remaining)
            if d[0] >= p.safe_distance and np.any(d < p.safe_distance):
                return self._wait(out, q, f"yielding to {q.name} (its path crosses mine ahead)")
        return out

    @staticmethod
    def _wait(out: Decision, q: Peer, reason: str) -> Decision:
        out.scale, out.reason, out.waiting_for = 0.0, reason, q.name
        out.blocked_by_parked = q.name if q.parked else None
        return out

    def _peer_in_my_way(self, peer: Peer, own: np.ndarray) -> bool:
        """The path ahead comes nearer the peer than the robot is now, and within ``stop_distance``
        (a path leading away from a close peer is not blocked by it)."""
        probe = self._ahead(own, self.params.stop_distance + self.params.lookahead)
        d = np.linalg.norm(probe - np.asarray(peer.pose[:2]), axis=1)
        return bool(len(d) > 1 and np.min(d[1:]) < min(self.params.stop_distance, d[0] - 1e-3))

    def _ahead(self, own: np.ndarray, length: float) -> np.ndarray:
        """Points every ``resolution`` along the first ``length`` metres of ``own``."""
        if len(own) == 1:
            return own.copy()
        seg = np.linalg.norm(np.diff(own, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.arange(0.0, min(length, cum[-1]) + 1e-9, self.params.resolution)
        return np.column_stack([np.interp(s, cum, own[:, 0]), np.interp(s, cum, own[:, 1])])


def siding_candidates(checker, pose: Sequence[float], avoid_paths: Sequence[np.ndarray],
                      avoid_points: Sequence[Sequence[float]], params: Optional[CoordinationParams] = None,
                      radius: Optional[float] = None) -> np.ndarray:
    """Free points (nearest first) within ``radius`` of ``pose`` that lie ``safe_distance +
    siding_margin`` away from every path in ``avoid_paths`` and ``safe_distance`` from every point of
    ``avoid_points`` (other robots, their goals): where a robot can wait while the others pass."""
    p = params or CoordinationParams()
    r = float(radius or p.siding_radius)
    g = np.arange(-r, r + 1e-9, p.siding_step)
    gx, gy = np.meshgrid(g, g)
    pts = np.column_stack([gx.ravel(), gy.ravel()]) + np.asarray(pose[:2], dtype=float)
    d0 = np.linalg.norm(pts - np.asarray(pose[:2], dtype=float), axis=1)
    x0, x1, y0, y1 = checker.bounds   # inside the bounds by a margin: a robot overshoots a little
    m = p.safe_distance
    keep = (d0 <= r) & (pts[:, 0] >= x0 + m) & (pts[:, 0] <= x1 - m) & (pts[:, 1] >= y0 + m) & (pts[:, 1] <= y1 - m)
    for path in avoid_paths:
        keep &= point_to_polyline(pts, path) >= p.safe_distance + p.siding_margin
    for q in avoid_points:
        keep &= np.linalg.norm(pts - np.asarray(q[:2], dtype=float), axis=1) >= p.safe_distance
    pts, d0 = pts[keep], d0[keep]
    if len(pts):
        free = checker.points_free(pts)
        pts, d0 = pts[free], d0[free]
    return pts[np.argsort(d0, kind="stable")]


def robot_box(name: str, xy: Sequence[float], half: float):
    """A square virtual obstacle of half-side ``half`` on a robot at ``xy``, for planning around it."""
    from path_planning.world import Box

    return Box(name=f"robot_{name}", cx=float(xy[0]), cy=float(xy[1]), size_x=2 * half, size_y=2 * half,
               kind="virtual")


def parked_obstacles(peers: Dict[str, "Peer"], clearance: float, params: Optional[CoordinationParams] = None):
    """Square virtual obstacles on the given peers, sized so that a path planned at ``clearance``
    around them passes at least ``safe_distance`` from their centres."""
    p = params or CoordinationParams()
    half = max(p.safe_distance - clearance, 0.0) + 0.05
    return [robot_box(q.name, q.pose, half) for q in peers.values()]


class DeadlockDetector:
    """Robots that wait on each other: this robot waits, and neither it nor the peer it waits for
    makes progress, for ``deadlock_after`` s of sim time. ``update`` then returns that peer (once per
    period), else None. Waiting for a peer that moves on is not a deadlock."""

    def __init__(self, params: Optional[CoordinationParams] = None):
        self.params = params or CoordinationParams()
        self.reset()

    def reset(self, pose: Optional[Sequence[float]] = None) -> None:
        self._anchor = None if pose is None else np.asarray(pose[:2], dtype=float)
        self._peer_anchor: Optional[np.ndarray] = None
        self._waited = 0.0

    def update(self, pose: Sequence[float], waiting_for: Optional[Peer], dt: float) -> Optional[str]:
        xy = np.asarray(pose[:2], dtype=float)
        q = None if waiting_for is None else np.asarray(waiting_for.pose[:2], dtype=float)
        moved = (self._anchor is None or np.linalg.norm(xy - self._anchor) > self.params.progress
                 or self._peer_anchor is None or q is None
                 or np.linalg.norm(q - self._peer_anchor) > self.params.progress)
        if waiting_for is None or moved:
            self.reset(xy)
            self._peer_anchor = q
            return None
        self._waited += dt
        if self._waited >= self.params.deadlock_after:
            self._waited = 0.0
            return waiting_for.name
        return None
