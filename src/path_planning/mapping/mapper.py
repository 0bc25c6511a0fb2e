"""Multi-robot mapping: every robot's scans go into one shared log-odds grid, each scan inserted at
the pose the scan matcher gives for it.

Per robot the mapper keeps its last odometry pose and its last corrected map pose. A new scan's pose
is predicted by applying the odometry increment since the last scan to the last corrected pose, the
matcher corrects it against the shared map (which holds both robots' walls — the thesis's
multi-agent motivation, §1.4.3), and the scan is inserted there. ``map_to_odom`` is the correction
a localization node publishes as the ``map → rX/odom`` transform (REP 105). Beams that end on
another robot are left out, so that robots do not map each other. ROS-free.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Optional, Sequence

import numpy as np

from path_planning.geometry import Pose, compose, inverse
from path_planning.mapping.grid import GridSpec, LogOddsGrid, SensorModel
from path_planning.mapping.matcher import CorrelativeMatcher, MatchResult, MatcherConfig


@dataclass(frozen=True)
class MapperConfig:
    """What the mapper does with each scan."""

    correct: bool = True             # scan-to-map pose correction on/off
    robot_radius: float = 0.20       # m: beams ending this close to another robot are dropped
    min_scans_before_matching: int = 3  # per robot: the first scans build the map they match against
    missing_ray_length: float = 0.0  # m: a beam that returned nothing clears this far (0: it changes nothing)
    grid: GridSpec = GridSpec()
    model: SensorModel = SensorModel()
    matcher: MatcherConfig = MatcherConfig()


@dataclass
class RobotTrack:
    """One robot's state in the mapper."""

    name: str
    scan_offset: Pose                       # scanner pose on the base (base_footprint → base_scan)
    map_to_odom: Pose = (0.0, 0.0, 0.0)
    last_odom: Optional[Pose] = None
    pose: Optional[Pose] = None             # corrected base pose in the map
    scans: int = 0
    accepted: int = 0
    last_match: Optional[MatchResult] = None


class MultiRobotMapper:
    """One grid, many robots. ``add_scan`` per scan; ``grid`` is the map."""

    def __init__(self, config: MapperConfig = MapperConfig()):
        self.config = config
        self.grid = LogOddsGrid(config.grid, config.model)
        self.matcher = CorrelativeMatcher(config.matcher)
        self.robots: Dict[str, RobotTrack] = {}

    def add_robot(self, name: str, scan_offset: Sequence[float] = (0.0, 0.0, 0.0),
                  map_to_odom: Sequence[float] = (0.0, 0.0, 0.0)) -> RobotTrack:
        """Register a robot; ``map_to_odom`` is its odometry frame's initial pose in the map."""
        if name in self.robots:
            raise ValueError(f"robot '{name}' is already registered")
        track = RobotTrack(name, tuple(float(v) for v in scan_offset), tuple(float(v) for v in map_to_odom))
        self.robots[name] = track
        return track

    def predict(self, name: str, odom_pose: Sequence[float]) -> Pose:
        """The base pose in the map predicted from odometry alone (last correction + increment)."""
        t = self._track(name)
        odom_pose = tuple(float(v) for v in odom_pose)
        if t.pose is None or t.last_odom is None:
            return compose(t.map_to_odom, odom_pose)
        return compose(t.pose, compose(inverse(t.last_odom), odom_pose))

    def add_scan(self, name: str, odom_pose: Sequence[float], ranges: np.ndarray, angles: np.ndarray,
                 range_min: float, range_max: float) -> Pose:
        """Correct, then insert a scan taken at base pose ``odom_pose`` (in ``name``'s odom frame).

        Returns the corrected base pose in the map.
        """
        t = self._track(name)
        odom_pose = tuple(float(v) for v in odom_pose)
        ranges = np.asarray(ranges, dtype=float).copy()
        angles = np.asarray(angles, dtype=float)
        guess = self.predict(name, odom_pose)
        ranges = self._drop_other_robots(name, guess, ranges, angles)
        pose = guess
        if self.config.correct and t.scans >= self.config.min_scans_before_matching:
            step = compose(inverse(t.last_odom), odom_pose)
            result = self.matcher.match(self.grid, guess, ranges, angles, range_min, range_max, t.scan_offset,
                                        motion=(float(np.hypot(step[0], step[1])), abs(step[2])))
            t.last_match = result
            if result:
                pose = result.pose
                t.accepted += 1
        self.grid.insert_scan(compose(pose, t.scan_offset), ranges, angles, range_min, range_max,
                              self.config.missing_ray_length)
        t.pose, t.last_odom = pose, odom_pose
        t.map_to_odom = compose(pose, inverse(odom_pose))
        t.scans += 1
        return pose

    def _drop_other_robots(self, name: str, pose: Pose, ranges: np.ndarray, angles: np.ndarray) -> np.ndarray:
        others = [t.pose for n, t in self.robots.items() if n != name and t.pose is not None]
        if not others:
            return ranges
        sx, sy, syaw = compose(pose, self._track(name).scan_offset)
        with np.errstate(invalid="ignore"):
            ex = sx + ranges * np.cos(syaw + angles)
            ey = sy + ranges * np.sin(syaw + angles)
            for ox, oy, _ in others:
                near = np.hypot(ex - ox, ey - oy) < self.config.robot_radius
                ranges[near] = np.nan  # dropped: no hit, no clearing (not even as a missing ray)
        return ranges

    def _track(self, name: str) -> RobotTrack:
        try:
            return self.robots[name]
        except KeyError:
            raise KeyError(f"unknown robot '{name}' (registered: {', '.join(self.robots) or 'none'})") from None
