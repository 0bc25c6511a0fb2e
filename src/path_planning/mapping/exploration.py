"""Exploration by waypoint routes: each robot drives its route while the map grows; mapping ends
when every route is done or the mapped area has stopped growing.

The default routes cover ``worlds/mundo.world`` (the thesis's maze) with two robots: ``r1`` the
western half (walls 54–61 and the west face of 47), ``r2`` the north-east and the south-east
(walls 47 east, 49, 50, 52, 63–65). Every leg keeps ``ROUTE_CLEARANCE`` from the walls (a unit test
checks it with the exact collision checker). The follower turns on the spot towards the next
waypoint, then drives with a proportional heading correction. ROS-free.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from path_planning.errors import ParamError
from path_planning.geometry import wrap_angle

Point = Tuple[float, float]

ROUTE_CLEARANCE = 0.30  # m, the thesis's espacioRutaParedes; the Burger's radius is ~0.11 m

DEFAULT_ROUTES: Dict[str, Tuple[Point, ...]] = {
    "r1": ((-0.2, 1.0), (0.9, 1.0), (-0.2, 1.0), (-0.8, -0.6), (-2.8, -0.7), (-0.9, -0.8),
           (-0.9, -3.4), (-1.8, -3.4), (-2.8, -2.5), (-4.7, -2.3), (-4.7, 0.6), (-3.0, 0.9),
           (-2.5, 0.1), (-1.0, 0.1), (-1.0, 1.1),
           (-1.0, 2.8), (-2.2, 2.8), (-2.2, 4.2), (-3.6, 4.2), (-4.7, 2.8), (-4.7, 1.0)),
    "r2": ((2.6, 2.7), (3.8, 2.6), (4.6, 2.3), (4.65, 1.5), (3.9, 1.2), (2.7, 1.1), (2.7, -1.5), (1.0, -1.5), (3.9, -1.8),
           (3.9, -4.3), (1.8, -5.0), (1.8, -3.3), (1.8, -5.0), (-0.2, -5.0)),
}


def parse_routes(value, source: str = "routes") -> Dict[str, Tuple[Point, ...]]:
    """``{robot: [[x, y], ...]}`` → routes; errors name ``source``, the robot and the waypoint."""
    if not isinstance(value, Mapping) or not value:
        raise ParamError(f"{source}: expected a mapping robot -> [[x, y], ...], got {value!r}")
    out = {}
    for name, pts in value.items():
        if not isinstance(pts, Sequence) or isinstance(pts, str) or not pts:
            raise ParamError(f"{source}: route of '{name}' must be a non-empty list of [x, y], got {pts!r}")
        route = []
        for k, p in enumerate(pts):
            try:
                x, y = (float(v) for v in p)
            except (TypeError, ValueError):
                raise ParamError(f"{source}: route of '{name}', waypoint {k}: {p!r} is not [x, y]") from None
            if not (math.isfinite(x) and math.isfinite(y)):
                raise ParamError(f"{source}: route of '{name}', waypoint {k}: {p!r} is not finite")
            route.append((x, y))
        out[str(name)] = tuple(route)
    return out


def route_problems(checker, start: Point, route: Sequence[Point]) -> List[str]:
    """Legs of ``start → route`` that a collision checker (A's ``CollisionChecker``) finds blocked."""
    problems = []
    prev = tuple(start)
    for k, p in enumerate(route):
        if not checker.segment_free(prev, p):
            problems.append(f"leg {k} {prev} -> {tuple(p)} comes closer than {checker.clearance} m to a wall")
        prev = tuple(p)
    return problems


@dataclass(frozen=True)
class FollowerConfig:
    v_max: float = 0.22          # m/s (the Burger's limit)
    w_max: float = 1.5           # rad/s
    k_heading: float = 2.0       # rad/s per rad of heading error
    turn_in_place: float = 0.35  # rad: above this heading error the robot only turns
    tolerance: float = 0.12      # m: a waypoint closer than this is reached


class WaypointFollower:
    """Drives one robot through its waypoints: ``command(pose) -> (v, w)``."""

    def __init__(self, route: Sequence[Point], config: FollowerConfig = FollowerConfig()):
        self.route = tuple(tuple(p) for p in route)
        self.config = config
        self.index = 0

    @property
    def done(self) -> bool:
        return self.index >= len(self.route)

    @property
    def target(self) -> Optional[Point]:
        return None if self.done else self.route[self.index]

    def command(self, pose: Sequence[float]) -> Tuple[float, float]:
        cfg = self.config
        x, y, yaw = pose
        while not self.done:
            tx, ty = self.route[self.index]
            dist = math.hypot(tx - x, ty - y)
            if dist > cfg.tolerance:
                break
            self.index += 1
        if self.done:
            return 0.0, 0.0
        err = wrap_angle(math.atan2(ty - y, tx - x) - yaw)
        w = max(-cfg.w_max, min(cfg.w_max, cfg.k_heading * err))
        if abs(err) > cfg.turn_in_place:
            return 0.0, w
        v = min(cfg.v_max, 0.8 * dist + 0.05) * math.cos(err)
        return v, w


class GrowthMonitor:
    """Has the mapped area stopped growing? True once it grew less than ``min_growth`` m² over the
    last ``window`` s (and at least ``window`` s have passed)."""

    def __init__(self, window: float = 30.0, min_growth: float = 0.5):
        if window <= 0 or min_growth < 0:
            raise ParamError(f"window {window} s must be > 0 and min_growth {min_growth} m² >= 0")
        self.window = window
        self.min_growth = min_growth
        self.samples: deque = deque()

    def update(self, t: float, area: float) -> bool:
        """Record the area (m²) at time t (s); returns ``stopped``."""
        self.samples.append((t, area))
        while len(self.samples) > 2 and self.samples[1][0] <= t - self.window:
            self.samples.popleft()
        return self.stopped

    @property
    def stopped(self) -> bool:
        if len(self.samples) < 2:
            return False
        (t0, a0), (t1, a1) = self.samples[0], self.samples[-1]
        return t1 - t0 >= self.window and a1 - a0 < self.min_growth
