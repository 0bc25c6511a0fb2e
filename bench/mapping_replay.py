#!/usr/bin/python3
"""Replay a bag recorded by ``bench/exploration.py --record`` through the mapper, without ROS nodes:
the scans of the run, each at the odometry pose of its stamp (as the mapper node looks it up in tf),
into a fresh :class:`MultiRobotMapper`; prints F1 against the true walls, the explored share and the
pose and heading errors against the recorded ground truth. The same scans give the same map, so a
mapper change is measured on the failing trajectory in seconds, not by a new closed-loop run.

    python3 bench/mapping_replay.py BAG [--world mundo] [--png out.png] [--no-correct] [--trace 10]
                                        [--no-imu | --gyro-bias 1.7e-4]

Each scan's gyro heading is the bag's ``/rX/imu`` at its stamp (none in bags recorded before the
simulator had a gyro); ``--gyro-bias`` replaces it with a gyro made from the recorded truth with that
bias (rad/s), to see what a worse gyro than the TurtleBot3 model's does on the same trajectory.

Needs ``source env.sh`` (rosbag). The trajectory is the recorded one: a closed-loop run with the
changed mapper may drive elsewhere, so confirm with ``bench/exploration.py``.
"""
import argparse
import dataclasses
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from exploration import reachable_free, worlds  # noqa: E402
from mapping import render  # noqa: E402
from path_planning.geometry import quaternion_to_yaw, wrap_angle  # noqa: E402
from path_planning.mapping.mapper import MapperConfig  # noqa: E402
from path_planning.mapping.metrics import map_quality  # noqa: E402
from path_planning.mapping.offline import RecordedScan, replay  # noqa: E402
from path_planning.sim import SimParams, resolve_paths  # noqa: E402
from path_planning.sim.robot import Gyro, read_geometry  # noqa: E402
from path_planning.world import load_world  # noqa: E402


def _poses(msgs):
    """(stamps, (n, 3) poses) of Odometry messages, in stamp order."""
    msgs = sorted(msgs, key=lambda m: m.header.stamp.to_sec())
    t = np.array([m.header.stamp.to_sec() for m in msgs])
    p = np.array([(m.pose.pose.position.x, m.pose.pose.position.y,
                   quaternion_to_yaw(m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                                     m.pose.pose.orientation.z, m.pose.pose.orientation.w)) for m in msgs])
    return t, p


def _at(track, stamp, gap=0.2):
    """The pose of ``track`` interpolated at ``stamp`` (None outside the recorded span, or where the
    bag lost messages: no sample within ``gap`` s on either side)."""
    t, p = track
    if t.size == 0 or stamp < t[0] or stamp > t[-1]:
        return None
    k = int(np.clip(np.searchsorted(t, stamp), 1, t.size - 1))
    if t[k] - t[k - 1] > gap:
        return None
    f = 0.0 if t[k] == t[k - 1] else (stamp - t[k - 1]) / (t[k] - t[k - 1])
    a, b = p[k - 1], p[k]
    return (float(a[0] + f * (b[0] - a[0])), float(a[1] + f * (b[1] - a[1])),
            wrap_angle(float(a[2] + f * wrap_angle(b[2] - a[2]))))


def _headings(msgs):
    """(stamps, (n, 3)) of Imu messages: zeros and the heading, unwrapped, where _at reads a pose's yaw."""
    msgs = sorted(msgs, key=lambda m: m.header.stamp.to_sec())
    t = np.array([m.header.stamp.to_sec() for m in msgs])
    yaw = np.unwrap([quaternion_to_yaw(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w)
                     for m in msgs])
    return t, np.column_stack([np.zeros_like(yaw), np.zeros_like(yaw), yaw])


def with_gyro(scans, bias, seed=0):
    """The scans with headings from a gyro made from their recorded truth: the simulator's
    :class:`Gyro`, the TurtleBot3 model's noise and this constant ``bias`` (rad/s, its sign drawn)."""
    gyros, last, out = {}, {}, []
    for s in sorted(scans, key=lambda s: s.stamp):
        if s.truth is None:
            out.append(dataclasses.replace(s, heading=None))
            continue
        if s.robot not in gyros:
            p = SimParams()
            gyros[s.robot] = Gyro(s.truth[2], p.gyro_noise, bias, 0.0, np.random.default_rng([seed, len(gyros)]))
            last[s.robot] = s.stamp
        heading = gyros[s.robot].update(s.truth[2], s.stamp - last[s.robot])
        last[s.robot] = s.stamp
        out.append(dataclasses.replace(s, heading=heading))
    return out


def read_bag(path):
    """The bag's scans as :class:`RecordedScan` (those without odometry around their stamp left out, as
    the mapper node skips a scan without a transform)."""
    import rosbag

    odom, truth, imu, scans = {}, {}, {}, []
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            robot, kind = topic.strip("/").split("/", 1)
            {"odom": odom, "ground_truth": truth, "imu": imu}.get(kind, {}).setdefault(robot, []).append(msg)
            if kind == "scan":
                scans.append((robot, msg))
    odom = {r: _poses(m) for r, m in odom.items()}
    truth = {r: _poses(m) for r, m in truth.items()}
    imu = {r: _headings(m) for r, m in imu.items()}
    out, skipped = [], 0
    for robot, m in scans:
        stamp = m.header.stamp.to_sec()
        pose = _at(odom.get(robot, (np.zeros(0), None)), stamp)
        if pose is None:
            skipped += 1
            continue
        r = np.asarray(m.ranges, dtype=float)
        heading = _at(imu[robot], stamp) if robot in imu else None
        out.append(RecordedScan(robot, stamp, pose, r, m.angle_min + m.angle_increment * np.arange(r.size),
                                m.range_min, m.range_max, _at(truth.get(robot, (np.zeros(0), None)), stamp),
                                None if heading is None else heading[2]))
    if skipped:
        print(f"{path}: {skipped} scans without odometry around their stamp left out")
    return out


def configure(base, settings):
    """A MapperConfig from ``base`` (a dict) and the ``KEY=VALUE`` settings (YAML values; ``matcher.KEY``
    for the matcher's), checked as the mapper node checks its rosparams."""
    import yaml

    data = dict(base)
    for item in settings:
        key, _, value = item.partition("=")
        *nest, key = key.split(".")
        d = data
        for part in nest:
            d = d.setdefault(part, {})
        v = yaml.safe_load(value)
        try:
            d[key] = float(v) if isinstance(v, str) else v   # YAML reads 1e-3 as a string
        except ValueError:
            d[key] = v
    return MapperConfig.from_dict(data)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bags", nargs="+", help="bags of bench/exploration.py --record")
    p.add_argument("--world", default="mundo", help="mundo | turtlebot3_world (the run's world)")
    p.add_argument("--no-correct", action="store_true", help="insert every scan at its odometry pose")
    p.add_argument("--missing-ray-length", type=float, default=3.5, help="m, as mapping.launch's frontier exploration")
    p.add_argument("--png", default="", help="write PREFIX_<bag name>.png")
    p.add_argument("--trace", type=float, default=0.0, metavar="S",
                   help="print what happened where: the mapper's warnings, each relocalization's true error "
                        "before and after, and every S s per robot its error, state and last match")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a MapperConfig field (matcher.KEY: a MatcherConfig one), e.g. --set relocalize=false")
    p.add_argument("--no-imu", action="store_true", help="leave the bag's gyro out: headings from the wheels alone")
    p.add_argument("--gyro-bias", type=float, default=None, metavar="RAD_S",
                   help="headings from a gyro made from the recorded truth with this bias, in place of the bag's")
    a = p.parse_args()
    wfile, spawns, region = worlds()[a.world]
    world = load_world(wfile)
    offset = tuple(read_geometry(resolve_paths(SimParams()).urdf).scan_offset[:2]) + (0.0,)
    cfg = configure({"correct": not a.no_correct, "missing_ray_length": a.missing_ray_length}, a.set)
    print(f"{'bag':<32} {'scans':>6} {'F1':>6} {'prec':>6} {'recall':>6} {'explored':>8} {'err mean/max m':>15} "
          f"{'|yaw| max':>9} {'ms/scan':>8}")
    for path in a.bags:
        scans = read_bag(path)
        if a.no_imu:
            scans = [dataclasses.replace(s, heading=None) for s in scans]
        elif a.gyro_bias is not None:
            scans = with_gyro(scans, a.gyro_bias)
        run = replay(scans, cfg, offset, trace=print if a.trace > 0 else None, trace_every=a.trace or 10.0)
        grid = run.mapper.grid.to_grid()
        robots = sorted(run.mapper.robots)
        ref = reachable_free(world, grid, {r: spawns[r] for r in robots}, region)
        q = map_quality(grid, world, reachable=ref)
        explored = float((ref & (grid.data >= 0)).sum()) / max(int(ref.sum()), 1)
        err = np.concatenate([np.asarray(e) for e in run.pose_errors.values()] + [np.zeros(1)])
        yaw = np.concatenate([np.abs(e) for e in run.heading_errors.values()] + [np.zeros(1)])
        name = os.path.splitext(os.path.basename(path))[0]
        print(f"{name:<32} {run.scans:>6} {q.f1:6.3f} {q.precision:6.3f} {q.recall:6.3f} {100 * explored:7.1f}% "
              f"{err.mean():7.3f}/{err.max():<7.3f} {np.degrees(yaw.max()):8.1f}° "
              f"{1000 * run.insert_time / max(run.scans, 1):8.1f}")
        if a.png:
            render(grid, world, f"{a.png}_{name}.png",
                   f"replay of {name}: F1 {q.f1:.3f}, explored {100 * explored:.1f}%", limits=region)


if __name__ == "__main__":
    main()
