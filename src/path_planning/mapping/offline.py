"""Map a world without ROS: the pybullet simulator, the waypoint explorer and the multi-robot mapper
in one loop (what ``launch/mapping.launch`` does with nodes, in one process and as fast as possible).

``pose_source`` chooses what the mapper is given as each scan's odometry: ``"truth"`` (the
simulator's ground-truth pose: the mapping-only upper bound) or ``"odom"`` (wheel odometry, noisy
when ``odom_noise`` > 0). The robots are steered on the mapper's pose estimate, as the nodes do.
:func:`replay` feeds scans recorded from the nodes (``bench/mapping_replay.py`` reads them from a bag)
through the mapper again.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Dict, Mapping, Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import ParamError
from path_planning.mapping.exploration import (DEFAULT_ROUTES, FollowerConfig, GrowthMonitor,
                                               WaypointFollower)
from path_planning.geometry import wrap_angle
from path_planning.mapping.mapper import MapperConfig, MultiRobotMapper


@dataclass
class MappingRun:
    """The outcome of :func:`map_world`."""

    mapper: MultiRobotMapper
    sim_time: float                        # s of simulated time
    wall_time: float                       # s
    scans: int
    contacts: int                          # robot-wall / robot-robot contact events
    finished: bool                         # every route completed
    stopped_growing: bool
    pose_errors: Dict[str, list] = field(default_factory=dict)  # per robot: |estimate − truth| (m) per scan
    heading_errors: Dict[str, list] = field(default_factory=dict)  # per robot: estimate − truth (rad) per scan
    insert_time: float = 0.0               # s spent in the mapper (matching + insertion)


def map_world(sim_params, mapper_config: MapperConfig = MapperConfig(),
              routes: Mapping[str, Sequence[Tuple[float, float]]] = DEFAULT_ROUTES,
              pose_source: str = "odom", max_time: float = 600.0,
              growth: Optional[GrowthMonitor] = None,
              follower: FollowerConfig = FollowerConfig(), gyro: bool = False) -> MappingRun:
    """Drive every robot of ``sim_params`` along its route while mapping; stop when all routes are
    done, the map stops growing (if ``growth``), or after ``max_time`` s of simulated time. With
    ``gyro`` the mapper gets each robot's IMU heading too."""
    from path_planning.sim import Simulator, resolve_paths

    if pose_source not in ("truth", "odom"):
        raise ParamError(f"pose_source '{pose_source}' must be 'truth' or 'odom'")
    params = resolve_paths(sim_params)
    start = time.perf_counter()
    with Simulator(params) as sim:
        angles = sim.lidar.angles()
        offset = tuple(sim.geometry.scan_offset[:2]) + (0.0,)
        mapper = MultiRobotMapper(mapper_config)
        followers = {}
        for name in sim.robot_names:
            mapper.add_robot(name, scan_offset=offset)  # odometry starts at the spawn pose: map = odom
            followers[name] = WaypointFollower(routes.get(name, ()), follower)
        errors = {n: [] for n in sim.robot_names}
        heading = {n: [] for n in sim.robot_names}
        commands = {n: (0.0, 0.0) for n in sim.robot_names}
        scans = 0
        insert_time = 0.0
        stopped = False

        def source_pose(n):
            p = sim.truth(n).pose if pose_source == "truth" else sim.odometry(n).pose
            return (p.x, p.y, p.yaw)

        headings = {n: None for n in sim.robot_names}
        state = sim.step(commands)
        while state.time < max_time:
            state = sim.step(commands)
            if gyro and state.odom_tick:
                headings.update({rs.name: rs.imu.heading for rs in state.robots})
            if state.scan_tick:
                for rs in state.robots:
                    t0 = time.perf_counter()
                    est = mapper.add_scan(rs.name, source_pose(rs.name), rs.scan, angles,
                                          params.lidar_range_min, params.lidar_range_max, headings[rs.name])
                    insert_time += time.perf_counter() - t0
                    scans += 1
                    truth = sim.truth(rs.name).pose
                    errors[rs.name].append(float(np.hypot(est[0] - truth.x, est[1] - truth.y)))
                    heading[rs.name].append(wrap_angle(est[2] - truth.yaw))
                if growth is not None and growth.update(state.time, mapper.grid.known_area()):
                    stopped = True
                    break
                if all(f.done for f in followers.values()):
                    break
            if state.odom_tick:
                # steer on the last corrected pose advanced by the odometry since (as tf map→base does)
                commands = {n: followers[n].command(mapper.predict(n, source_pose(n))) for n in sim.robot_names}
        contacts = sum(rs.contact_count for rs in state.robots)
        finished = all(f.done for f in followers.values())
        sim_time = state.time
    return MappingRun(mapper=mapper, sim_time=sim_time, wall_time=time.perf_counter() - start, scans=scans,
                      contacts=contacts, finished=finished, stopped_growing=stopped, pose_errors=errors, heading_errors=heading,
                      insert_time=insert_time)


@dataclass(frozen=True)
class RecordedScan:
    """One scan as the mapper node receives it: the robot, its stamp (s), the base pose in the robot's
    odom frame at that stamp, the readings, (for scoring only) the true base pose in the map, and the
    gyro's yaw at that stamp (None: no gyro)."""

    robot: str
    stamp: float
    odom_pose: Tuple[float, float, float]
    ranges: np.ndarray
    angles: np.ndarray
    range_min: float
    range_max: float
    truth: Optional[Tuple[float, float, float]] = None
    heading: Optional[float] = None


def replay(scans: Sequence[RecordedScan], mapper_config: MapperConfig = MapperConfig(),
           scan_offset: Sequence[float] = (0.0, 0.0, 0.0), trace: Optional[Callable[[str], None]] = None,
           trace_every: float = 10.0) -> MappingRun:
    """Feed recorded scans (in stamp order) through a fresh mapper, as the mapper node does: the same
    scans give the same map, so a matcher change is measured on one trajectory, without ROS.

    With ``trace``, what went wrong where, in lines stamped with the run's time: the mapper's warnings
    (lost, relocalized), each relocalization's true error before and after it (and where one was
    refused as too far, the true error the robot kept), and every
    ``trace_every`` s per robot its error against the truth, whether it is lost, the untrusted
    distance and its last match."""
    start = time.perf_counter()
    t0_run = min((s.stamp for s in scans), default=0.0)
    now = [0.0]
    warn = None if trace is None else (lambda msg: trace(f"{now[0]:7.1f} {msg}"))
    mapper = MultiRobotMapper(mapper_config, warn=warn)
    errors: Dict[str, list] = {}
    heading: Dict[str, list] = {}
    next_line: Dict[str, float] = {}
    insert_time = 0.0
    for s in sorted(scans, key=lambda s: s.stamp):
        now[0] = s.stamp - t0_run
        if s.robot not in mapper.robots:
            mapper.add_robot(s.robot, scan_offset=scan_offset)
            errors[s.robot], heading[s.robot], next_line[s.robot] = [], [], 0.0
        track = mapper.robots[s.robot]
        relocalizations, far_refused = track.relocalizations, track.far_refused
        guess = mapper.predict(s.robot, s.odom_pose, s.heading) if trace is not None else None   # the trace's "before"
        t0 = time.perf_counter()
        est = mapper.add_scan(s.robot, s.odom_pose, s.ranges, s.angles, s.range_min, s.range_max, s.heading)
        insert_time += time.perf_counter() - t0
        if s.truth is None:
            continue
        err, yaw = float(np.hypot(est[0] - s.truth[0], est[1] - s.truth[1])), wrap_angle(est[2] - s.truth[2])
        errors[s.robot].append(err)
        heading[s.robot].append(yaw)
        if trace is None:
            continue
        if track.relocalizations > relocalizations:
            before = float(np.hypot(guess[0] - s.truth[0], guess[1] - s.truth[1]))
            trace(f"{now[0]:7.1f} {s.robot} relocalized: true error {before:.3f} -> {err:.3f} m, heading "
                  f"{np.degrees(wrap_angle(guess[2] - s.truth[2])):+.1f} -> {np.degrees(yaw):+.1f} deg")
        if track.far_refused and not far_refused:
            trace(f"{now[0]:7.1f} {s.robot} relocalization refused as too far: true error {err:.3f} m")
        if now[0] >= next_line[s.robot]:
            next_line[s.robot] += trace_every
            m = track.last_match
            points, inliers = (m.points, m.inliers) if m is not None else (0, 0.0)
            trace(f"{now[0]:7.1f} {s.robot} error {err:.3f} m {np.degrees(yaw):+5.1f} deg, "
                  f"{'lost' if track.lost else 'ok  '}, untrusted {track.untrusted:4.1f} m, last match "
                  f"{points:3d} end points {100 * inliers:3.0f} % on the map, at ({s.truth[0]:+.1f}, {s.truth[1]:+.1f})")
    sim_time = (scans[-1].stamp - scans[0].stamp) if scans else 0.0
    return MappingRun(mapper=mapper, sim_time=sim_time, wall_time=time.perf_counter() - start, scans=len(scans),
                      contacts=0, finished=True, stopped_growing=False, pose_errors=errors, heading_errors=heading,
                      insert_time=insert_time)
