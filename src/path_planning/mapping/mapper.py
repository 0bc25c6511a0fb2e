"""Multi-robot mapping: every robot's scans go into one shared log-odds grid, each scan inserted at
the pose the scan matcher gives for it.

Per robot the mapper keeps its last odometry pose and its last corrected map pose. A new scan's pose
is predicted by applying the odometry increment since the last scan to the last corrected pose, the
matcher corrects it against the shared map (which holds both robots' walls — the thesis's
multi-agent motivation, §1.4.3), and the scan is inserted there. ``map_to_odom`` is the correction
a localization node publishes as the ``map → rX/odom`` transform (REP 105). Beams that end on
another robot are left out, so that robots do not map each other.

A wall mapped where the robot merely believes it is ruins the map for every later match. A robot
whose matches have not been *trusted* (accepted with ``trusted_points`` end points, ``trusted_inliers``
of them on the map) for ``max_untrusted_distance`` m of odometry — mundo's open border, where the
LDS-01 sees nothing within its 3.5 m — or whose scan full of structure suddenly disagrees with the
map is *lost*: its scans still go into the map (exploration and planning need them) but only
provisionally, beside a copy of the map without them (the anchor). Every ``reloc_every`` scans its
recent scans' end points are relocalized against the anchor with a wide correlative search
(:meth:`CorrelativeMatcher.relocalize`, its window widening with the distance lost: back at walls it
knew after a long loop the drift is past a metre); an unambiguous result (its end points on surfaces
facing their way, not on the far faces of thin walls, and constraining every direction, not along
one wall) takes the provisional walls out of the map and puts the provisional scans' hits back in,
the correction spread over them where the drift grew. Both are logged as warnings. ROS-free.

A robot with a gyro (a TurtleBot3's IMU) gives each scan its ``heading`` too: the yaw the gyro
integrated, in any fixed frame. The prediction then turns by the gyro's change of heading since the
last scan and takes only the translation from the wheels, whose heading is what drifts (a wheel's
slip turns the odometry; a gyro's bias turns it by a few hundredths of a degree a minute), as
Cartographer's TurtleBot3 configuration (``use_imu_data``) and the robot's own firmware do; a match
may then move the heading only a little off the gyro's (``prior_yaw_gyro``), and a relocalization
search it only within ``reloc_yaw_gyro`` (refused beyond ``reloc_turn_gyro``; accepted, it shifts the
robot without turning it) and its position within a window that grows more slowly with the
distance lost (``reloc_growth_gyro``).

With a gyro, each scan is inserted at its matched pose, but the next prediction starts from a
*track* that keeps only a share of each match's correction (``gain_xy_gyro``, ``gain_yaw_gyro``): the
wheels and the gyro of a TurtleBot3 err by millimetres a scan, a match by a centimetre where a wall is
partly mapped, and always the same way there, so with the whole correction carried on the match
errors added up scan after scan. A low gain averages them, as a complementary filter does, while a
slip's offset still goes within seconds; a relocalization moves the track's position all the way.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, Callable, Dict, Mapping, Optional, Sequence

import numpy as np

from path_planning.geometry import Pose, compose, inverse, wrap_angle
from path_planning.mapping.grid import GridSpec, LogOddsGrid, SensorModel
from path_planning.errors import ParamError
from path_planning.mapping.matcher import CorrelativeMatcher, MatchResult, MatcherConfig
from path_planning.paramspec import check_number, reject_unknown


@dataclass(frozen=True)
class MapperConfig:
    """What the mapper does with each scan."""

    correct: bool = True             # scan-to-map pose correction on/off
    robot_radius: float = 0.20       # m: beams ending this close to another robot are dropped
    min_scans_before_matching: int = 3  # per robot: the first scans build the map they match against
    missing_ray_length: float = 0.0  # m: a beam that returned nothing clears this far (0: it changes nothing)
    trusted_points: int = 40         # an accepted match of at least this many end points ...
    trusted_inliers: float = 0.8     # ... of which this share on the map is trusted
    max_untrusted_distance: float = 0.5  # m of odometry without a trusted match: the robot is lost
    relocalize: bool = True          # a lost robot's scans are provisional until it relocalizes
                                     # (false: every scan is final at its matched pose)
    reloc_scans: int = 25            # it relocalizes the end points of its last this many scans ...
    reloc_every: int = 2             # ... every this many scans
    reloc_growth: float = 0.05       # m of search window per m lost, beyond the matcher's reloc_xy ...
    reloc_growth_gyro: float = 0.02  # ... with a gyro holding the heading (the wheels' drift is then
                                     # their slip along the path alone: 0.1 m after 18 m in mundo; 0.05
                                     # let a robot lost 46 m relocalize 2.5 m off, onto the wrong walls) ...
    reloc_max_xy: float = 2.0        # ... up to this half width (odometry drifts with the distance)
    reloc_move_gyro: float = 0.2     # m: with a gyro, a relocalization that moves the robot farther than
    reloc_move_per_m_gyro: float = 0.01  # this plus this per m lost is refused: the wheels' slip alone
                                     # drifts less (at most 0.19 m, after 19 m, before 149 relocalizations
                                     # in mundo replays), and moves beyond it were onto the wrong walls
                                     # (0.56 m after 5.3 m lost, 0.55 m after 26.5 m)
    max_provisional_scans: int = 5000  # a robot lost this long (17 min of 5 Hz scans) keeps its scans as they are
    lost_warning_every: float = 10.0  # m driven lost between warnings that it is still lost, naming why
                                      # its last relocalization was refused
    gain_xy_gyro: float = 0.05       # with a gyro, the share of a match's correction of the position that the
                                     # next prediction keeps (1: all of it, as without a gyro; a wall end mapped
                                     # short pulled matches 1.2 cm a scan for 8 scans in mundo, each scan's
                                     # prediction beginning where the last was pulled) ...
    gain_yaw_gyro: float = 0.1       # ... and of the heading (the simulator's gyro drifts 0.3° in 10 min, and
                                     # the matched heading walked 3.9° off in that time; 0.01 held it better
                                     # there but let a calibrated MPU-9250's drift, 1.7e-4 rad/s, turn it 3.6°)
    grid: GridSpec = GridSpec()
    model: SensorModel = SensorModel()
    matcher: MatcherConfig = MatcherConfig()

    def __post_init__(self):
        if not (math.isfinite(self.max_untrusted_distance) and self.max_untrusted_distance > 0):
            raise ParamError(f"mapper parameter 'max_untrusted_distance' must be > 0 m, "
                             f"got {self.max_untrusted_distance!r}")
        for name in ("reloc_scans", "reloc_every", "max_provisional_scans"):
            if not getattr(self, name) >= 1:
                raise ParamError(f"mapper parameter '{name}' must be >= 1, got {getattr(self, name)!r}")
        for name in ("reloc_growth", "reloc_growth_gyro", "reloc_max_xy", "reloc_move_gyro", "reloc_move_per_m_gyro"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ParamError(f"mapper parameter '{name}' must be a number >= 0, got {getattr(self, name)!r}")
        if not self.trusted_points >= 1:
            raise ParamError(f"mapper parameter 'trusted_points' must be >= 1, got {self.trusted_points!r}")
        for name in ("gain_xy_gyro", "gain_yaw_gyro"):
            if not 0 < getattr(self, name) <= 1:
                raise ParamError(f"mapper parameter '{name}' must be in (0, 1], got {getattr(self, name)!r}")
        if not (math.isfinite(self.lost_warning_every) and self.lost_warning_every > 0):
            raise ParamError(f"mapper parameter 'lost_warning_every' must be > 0 m, got {self.lost_warning_every!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], prefix: str = "") -> "MapperConfig":
        """From a (rosparam) dict: this class's fields, ``matcher``, ``grid`` and ``model`` as nested
        dicts of theirs; an unknown key is an error with a did-you-mean, a value of the wrong type an
        error naming it."""
        return _from_dict(cls, data, prefix)

    def reloc_reach(self, lost_distance: float, gyro: bool) -> float:
        """The relocalization window's half width (m) for a robot lost ``lost_distance`` m: it grows
        with the distance (the odometry drift does), more slowly with a ``gyro`` holding the heading,
        from the matcher's ``reloc_xy`` up to ``reloc_max_xy``."""
        growth = self.reloc_growth_gyro if gyro else self.reloc_growth
        return min(max(self.matcher.reloc_xy, growth * lost_distance), max(self.reloc_max_xy, self.matcher.reloc_xy))

    def reloc_max_move(self, lost_distance: float, gyro: bool) -> float:
        """How far (m) a relocalization may move a robot lost ``lost_distance`` m: with a ``gyro``, as far
        as its wheels can have slipped; without one, anywhere in the search window (the heading's
        drift swings the position with it)."""
        if not gyro:
            return math.inf
        return self.reloc_move_gyro + self.reloc_move_per_m_gyro * lost_distance


def _from_dict(cls, data: Mapping[str, Any], prefix: str):
    """``cls`` (a config dataclass) from ``data``, each value checked against its default's type."""
    if not isinstance(data, Mapping):
        raise ParamError(f"{prefix.rstrip('.') or 'the mapper parameters'}={data!r} must be a dict")
    defaults = cls()
    reject_unknown(data, [f.name for f in fields(cls)], prefix)
    values = {}
    for key, value in data.items():
        default, name = getattr(defaults, key), f"{prefix}{key}"
        if is_dataclass(default):
            values[key] = _from_dict(type(default), value, f"{prefix}{key}.")
        elif isinstance(default, bool):
            if not isinstance(value, bool):
                raise ParamError(f"{name}={value!r} must be true or false")
            values[key] = value
        elif isinstance(default, tuple):
            if not isinstance(value, (list, tuple)) or len(value) != len(default):
                raise ParamError(f"{name}={value!r} must be a list of {len(default)} numbers")
            values[key] = tuple(check_number(f"{name}[{i}]", v) for i, v in enumerate(value))
        else:
            values[key] = check_number(name, value, integer=isinstance(default, int))
    return cls(**values)


@dataclass
class RobotTrack:
    """One robot's state in the mapper."""

    name: str
    scan_offset: Pose                       # scanner pose on the base (base_footprint → base_scan)
    map_to_odom: Pose = (0.0, 0.0, 0.0)
    last_odom: Optional[Pose] = None
    last_heading: Optional[float] = None    # the gyro's yaw at the last scan (None: no gyro)
    pose: Optional[Pose] = None             # corrected base pose in the map
    track: Optional[Pose] = None            # the pose the next prediction starts from
    scans: int = 0
    accepted: int = 0
    last_match: Optional[MatchResult] = None
    untrusted: float = 0.0                  # m of odometry without a trusted match (while lost: the
                                            # distance where the drift could grow)
    lost: bool = False                      # its scans since are provisional
    lost_distance: float = 0.0              # m of odometry since it got lost
    relocalizations: int = 0
    losses: int = 0                         # times it got lost
    trusted_pose: Optional[Pose] = None     # its pose at its last trusted match (the anchor's walls in view;
                                            # before any match, at its first scan)
    refusals: int = 0                       # relocalizations refused since it got lost ...
    last_refusal: str = ""                  # ... and why the last one was
    lost_warned: float = 0.0                # m lost at the last warning that it still was
    far_refused: bool = False               # a relocalization too far off was refused (and named) in this loss
    anchor: Optional[LogOddsGrid] = None    # while lost: the map without its provisional scans
    lost_log: list = field(default_factory=list)  # while lost, per scan: (pose, untrusted, end points, ranges,
                                                  # angles, range_min, range_max)


class MultiRobotMapper:
    """One grid, many robots. ``add_scan`` per scan; ``grid`` is the map."""

    def __init__(self, config: MapperConfig = MapperConfig(), warn: Optional[Callable[[str], None]] = None):
        self.config = config
        self.warn = warn or logging.getLogger("path_planning.mapping").warning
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

    def predict(self, name: str, odom_pose: Sequence[float], heading: Optional[float] = None) -> Pose:
        """The base pose in the map predicted from odometry (the track + increment); with the
        gyro's ``heading``, turned by the gyro's change of heading since the last scan instead of the
        wheels'."""
        t = self._track(name)
        odom_pose = tuple(float(v) for v in odom_pose)
        if t.track is None or t.last_odom is None:
            return compose(t.map_to_odom, odom_pose)
        return compose(t.track, self._step(t, odom_pose, heading))

    @staticmethod
    def _step(t: RobotTrack, odom_pose: Pose, heading: Optional[float]) -> Pose:
        """The motion since the last scan in the last scan's base frame: the wheels' translation,
        and the gyro's turn when there is one."""
        dx, dy, dyaw = compose(inverse(t.last_odom), odom_pose)
        if heading is not None and t.last_heading is not None:
            dyaw = wrap_angle(heading - t.last_heading)
        return dx, dy, dyaw

    def add_scan(self, name: str, odom_pose: Sequence[float], ranges: np.ndarray, angles: np.ndarray,
                 range_min: float, range_max: float, heading: Optional[float] = None) -> Pose:
        """Correct, then insert a scan taken at base pose ``odom_pose`` (in ``name``'s odom frame),
        ``heading`` the gyro's yaw then (None: no gyro).

        Returns the corrected base pose in the map.
        """
        t = self._track(name)
        cfg = self.config
        odom_pose = tuple(float(v) for v in odom_pose)
        heading = None if heading is None else float(heading)
        ranges = np.asarray(ranges, dtype=float).copy()
        angles = np.asarray(angles, dtype=float)
        guess = self.predict(name, odom_pose, heading)
        gyro = heading is not None and t.last_heading is not None   # the gyro measured the turn since the last scan
        ranges = self._drop_other_robots(name, guess, ranges, angles)
        pose = guess
        scan = (ranges, angles, range_min, range_max)
        if cfg.correct and t.scans >= cfg.min_scans_before_matching:
            step = self._step(t, odom_pose, heading)
            dist = float(np.hypot(step[0], step[1]))
            result = self.matcher.match(self.grid, guess, *scan, t.scan_offset, motion=(dist, abs(step[2])),
                                        gyro=gyro)
            t.last_match = result
            if result:
                pose = result.pose
                t.accepted += 1
            if cfg.relocalize:
                self._track_trust(t, result, dist)
        elif t.trusted_pose is None:
            t.trusted_pose = pose   # its first scans make the map: they match it by construction
        self.grid.insert_scan(compose(pose, t.scan_offset), *scan, cfg.missing_ray_length)
        for other in self.robots.values():   # a lost robot's anchor gets every scan but its own
            if other.lost and other is not t:
                other.anchor.insert_scan(compose(pose, t.scan_offset), *scan, cfg.missing_ray_length)
        relocalized = False
        if t.lost:
            t.lost_log.append((pose, t.untrusted, self.matcher.end_points(*scan, t.scan_offset)) + scan)
            if (len(t.lost_log) - 1) % cfg.reloc_every == 0:
                pose = self._relocalize(t, pose, gyro=heading is not None)
                relocalized = not t.lost
            if t.lost and t.lost_distance >= t.lost_warned + cfg.lost_warning_every:
                t.lost_warned = t.lost_distance
                self.warn(f"mapper: {t.name} still lost after {t.lost_distance:.1f} m: {t.refusals} relocalization"
                          f"{'' if t.refusals == 1 else 's'} refused" + (f", the last because {t.last_refusal}" if t.refusals else ""))
            if t.lost and len(t.lost_log) >= cfg.max_provisional_scans:
                self.warn(f"mapper: {t.name} lost for {t.lost_distance:.1f} m without relocalizing: its "
                          f"{len(t.lost_log)} provisional scans stay in the map as they were matched")
                self._found(t)
        if t.track is None:
            t.track = pose
        else:   # a relocalization moves the track's position all the way, its heading as a match does
            kxy, kyaw = (1.0 if relocalized else cfg.gain_xy_gyro, cfg.gain_yaw_gyro) if gyro else (1.0, 1.0)
            t.track = (guess[0] + kxy * (pose[0] - guess[0]), guess[1] + kxy * (pose[1] - guess[1]),
                       wrap_angle(guess[2] + kyaw * wrap_angle(pose[2] - guess[2])))
        t.pose, t.last_odom, t.last_heading = pose, odom_pose, heading
        t.map_to_odom = compose(pose, inverse(odom_pose))
        t.scans += 1
        return pose

    def _track_trust(self, t: RobotTrack, result: MatchResult, dist: float) -> None:
        """Count the odometry since the last trusted match (accepted, ``trusted_points`` end points of
        which ``trusted_inliers`` on the map). The robot is lost past ``max_untrusted_distance``, or at
        once when a scan of that many end points disagrees with the map (an odometry jump: a slip, a
        gap in the scans); its scans are then provisional (an anchor keeps the map without them), and
        the untrusted distance grows only while its matches are not trusted (where the drift grows)."""
        cfg = self.config
        enough = result.points >= cfg.trusted_points
        trusted = bool(result) and enough and result.inliers >= cfg.trusted_inliers
        if t.lost:
            t.lost_distance += dist
            t.untrusted += 0.0 if trusted else dist
            return
        if trusted:
            t.untrusted, t.trusted_pose = 0.0, result.pose
            return
        t.untrusted += dist
        if enough:   # a scan full of structure off the map
            why = (f"a scan of {result.points} end points has {100 * result.inliers:.0f} % on the map "
                   f"(< {100 * cfg.trusted_inliers:.0f} %)")
            t.untrusted = max(t.untrusted, cfg.max_untrusted_distance)
        elif t.untrusted > cfg.max_untrusted_distance:
            why = (f"no trusted match for {t.untrusted:.1f} m (last: {result.points} end points, "
                   f"{100 * result.inliers:.0f} % on the map)")
        else:
            return
        t.lost, t.anchor, t.lost_log, t.lost_distance = True, self.grid.copy(), [], t.untrusted
        t.losses += 1
        self.warn(f"mapper: {t.name}: {why}: its scans are provisional until it relocalizes against the map")

    def _relocalize(self, t: RobotTrack, pose: Pose, gyro: bool = False) -> Pose:
        """The end points of the lost robot's last ``reloc_scans`` scans (at their provisional poses)
        relocalized against its anchor; on success the provisional scans' walls are moved, the
        correction spread over them in proportion to the untrusted distance up to each (the drift
        grew there, not where the matches held the pose). With a ``gyro`` the correction is a shift
        alone: the gyro's heading, tracked, is within a few tenths of a degree, and relocalizations
        turned lost stretches by up to 0.9°, and a pose found within a local match's reach is re-matched
        from the robot's own, whose prior weighs the move (the wide search has none). A pose farther
        than :meth:`MapperConfig.reloc_max_move` is refused: the robot stays lost, and the first such
        refusal in a loss is named in a warning."""
        back = inverse(pose)
        xs, ys, bs, fs = [], [], [], []
        for pose_i, _, (px, py, beam, facing), *_ in t.lost_log[-self.config.reloc_scans:]:
            rx, ry, ryaw = compose(back, pose_i)
            c, s = math.cos(ryaw), math.sin(ryaw)
            xs.append(rx + c * px - s * py)
            ys.append(ry + s * px + c * py)
            bs.append(ryaw + beam)
            fs.append(ryaw + facing)
        reloc = self.matcher.relocalize(t.anchor, pose, np.concatenate(xs), np.concatenate(ys), np.concatenate(bs),
                                        np.concatenate(fs), self.config.reloc_reach(t.lost_distance, gyro), gyro)
        if not reloc:
            t.refusals, t.last_refusal = t.refusals + 1, reloc.reason
            return pose
        found, last = reloc.pose, t.lost_log[-1][3:]
        refined = self.matcher.match(t.anchor, found, *last, t.scan_offset, gyro=gyro)   # the last scan, finer
        if refined:
            found = refined.pose
        if gyro and math.hypot(found[0] - pose[0], found[1] - pose[1]) <= self.matcher.config.search_xy:
            near = self.matcher.match(t.anchor, pose, *last, t.scan_offset, gyro=gyro)   # within a local match's
            if near:                          # reach: its prior, holding the pose the robot had, weighs the move
                found = near.pose             # (without a gyro it would hold a heading the wheels turned)
        if gyro:   # the gyro's heading is the better one: the relocalization moves the robot, it does not turn it
            found = (found[0], found[1], pose[2])
        d = (found[0] - pose[0], found[1] - pose[1], wrap_angle(found[2] - pose[2]))
        move, most = math.hypot(d[0], d[1]), self.config.reloc_max_move(t.lost_distance, gyro)
        if move > most:   # a better match of the recent scans far off than near: wrong walls, or a jump
            t.refusals += 1
            t.last_refusal = (f"it would move the robot {move:.2f} m, farther than its odometry can have "
                              f"drifted in {t.lost_distance:.1f} m lost ({most:.2f} m)")
            if not t.far_refused:   # once per loss: it may be refused scan after scan where it stands
                t.far_refused = True
                self.warn(f"mapper: {t.name}: a relocalization refused: {t.last_refusal}; "
                          f"{100 * reloc.inliers:.0f} % of its recent end points on the map there")
            return pose
        self.warn(f"mapper: {t.name} relocalized after {t.lost_distance:.1f} m lost: "
                  f"corrected by ({d[0]:+.2f} m, {d[1]:+.2f} m, {math.degrees(d[2]):+.1f}°), "
                  f"{100 * reloc.inliers:.0f} % of its recent end points on the map, "
                  f"{reloc.score - reloc.runner_up:.2f} nats per matched point ahead of any other pose "
                  f"({reloc.score - reloc.stay:.2f} of the pose it had), "
                  f"{100 * reloc.facing:.0f} % of those on surfaces facing their way ({100 * reloc.facing_move:.0f} % "
                  f"weighted by what they say about the move), their normals "
                  f"constraining its weakest direction by {reloc.constraint:.2f}; "
                  f"its {len(t.lost_log)} provisional scans re-inserted")
        # The provisional walls go (every cell they raised gets the anchor's value back); the open
        # space they cleared stays (a little off at most); the scans' beams that hit something go
        # in again where they belong.
        raised = self.grid.logodds > t.anchor.logodds
        self.grid.logodds[raised] = t.anchor.logodds[raised]
        self.grid.hit_directions[:], self.grid.facing[:] = t.anchor.hit_directions, t.anchor.facing
        self.grid.hit_sum[:], self.grid.hit_count[:] = t.anchor.hit_sum, t.anchor.hit_count
        total = max(t.untrusted, 1e-9)
        for pose_i, drift, _, ranges, angles, range_min, range_max in t.lost_log:
            f = min(max(drift / total, 0.0), 1.0)
            rot = f * d[2]   # that share of the correction: a turn about the current pose, then a shift
            c, s = math.cos(rot), math.sin(rot)
            ox, oy = pose_i[0] - pose[0], pose_i[1] - pose[1]
            corrected = (pose[0] + c * ox - s * oy + f * d[0], pose[1] + s * ox + c * oy + f * d[1],
                         wrap_angle(pose_i[2] + rot))
            hits = np.where(np.isposinf(ranges), np.nan, ranges)
            self.grid.insert_scan(compose(corrected, t.scan_offset), hits, angles, range_min, range_max)
        t.relocalizations += 1
        self._found(t)
        return found

    @staticmethod
    def _found(t: RobotTrack) -> None:
        t.lost, t.untrusted, t.lost_distance, t.anchor, t.lost_log = False, 0.0, 0.0, None, []
        t.refusals, t.last_refusal, t.lost_warned, t.far_refused = 0, "", 0.0, False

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
