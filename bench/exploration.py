#!/usr/bin/python3
"""Exploration benchmark: ``mapping.launch`` (simulator, mapper, planner nodes serving move_base,
frontier explorer; no routes) from the default spawns, with one robot and with two, with the
simulator's true poses and with odometry noise plus the mapper's pose correction; prints per run
the sim time to finish, F1 of the saved map against the true walls and the explored share of the
free area reachable from the spawns.

    python3 bench/exploration.py [--worlds mundo] [--noise 0.05] [--png /tmp/explore] [--parallel 2]

Explored share: among the map's cells inside the exploration region whose centre is outside every
wall and 8-connected through such cells to a spawn (the reachable free area), the fraction the
saved map knows (free or occupied). Needs ``source env.sh`` (roslaunch); each run gets its own
master port.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from functools import partial

import numpy as np
from scipy.ndimage import label

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))

from path_planning.mapio import load_map  # noqa: E402
from path_planning.mapping.metrics import map_quality, wall_raster  # noqa: E402
from path_planning.world import load_world  # noqa: E402
from mapping import render  # noqa: E402  (bench/mapping.py's rendering: grey unknown, red true walls)


def shared_dir():
    for cand in (os.environ.get("PATH_PLANNING_SHARED"), "/work/shared", os.path.join(ROOT, "..", "shared")):
        if cand and os.path.isdir(cand):
            return cand
    return None


def worlds():
    """name -> (world file, spawns {robot: (x, y)}, region)."""
    out = {"mundo": (os.path.join(ROOT, "worlds", "mundo.world"), {"r1": (0.0, 0.0), "r2": (2.11, 2.44)},
                     (-6.0, 6.0, -6.0, 6.0))}
    sh = shared_dir()
    if sh:
        models = os.path.join(sh, "testdata", "turtlebot3", "models")   # model:// of its world (and the runs')
        os.environ["GAZEBO_MODEL_PATH"] = ":".join(v for v in (models, os.environ.get("GAZEBO_MODEL_PATH")) if v)
        # the spawns of test/tb3_world.test, between the pillars and the hexagon walls
        out["turtlebot3_world"] = (os.path.join(sh, "testdata", "turtlebot3", "worlds", "turtlebot3_world.world"),
                                   {"r1": (-2.0, 0.55), "r2": (2.0, -0.55)}, (-3.0, 3.0, -3.0, 3.0))
    return out


def reachable_free(world, grid, spawns, region):
    """bool mask of the grid cells a robot's laser could ever make known: outside every wall,
    inside the region, 8-connected to a spawn."""
    walls = wall_raster(world, grid)
    res, (ox, oy) = grid.resolution, grid.origin[:2]
    xs = ox + res * (np.arange(grid.width) + 0.5)
    ys = oy + res * (np.arange(grid.height) + 0.5)
    inside = ((ys >= region[2]) & (ys <= region[3]))[:, None] & ((xs >= region[0]) & (xs <= region[1]))[None, :]
    lab, _ = label(~walls & inside, structure=np.ones((3, 3), dtype=int))
    keep = {lab[int((y - oy) / res), int((x - ox) / res)] for x, y in spawns.values()} - {0}
    return np.isin(lab, list(keep))


def run(name, wfile, spawns, region, robots, noise, port, out_prefix, max_time, seed, record=False, extra=()):
    mapname = f"{out_prefix}_{name}_{len(robots)}r_{'noise' if noise else 'truth'}"
    args = ["roslaunch", "-p", str(port), "path_planning", "mapping.launch", f"world:={wfile}", "rtf:=0",
            f"robots:=[{', '.join(robots)}]", f"map_file:={mapname}", f"max_time:={max_time}",
            f"region:=[{', '.join(str(v) for v in region)}]"]
    for r, (x, y) in spawns.items():
        args += [f"x_{r}:={x}", f"y_{r}:={y}"]
    if len(robots) == 1:   # the second robot stays parked out of the way, outside the map
        args += ["x_r2:=30.0", "y_r2:=30.0"]
    args += [f"odom_noise:={noise}", f"seed:={seed}"] if noise else ["ground_truth:=true"]
    args += list(extra)
    ros_home = tempfile.mkdtemp(prefix="explore_ros_")   # the nodes' logs: the launch's output goes to NAME.log
    env = dict(os.environ, ROS_HOME=ros_home)
    t0 = time.time()
    launch = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    bag = None
    if record:   # what the mapper sees (scans, odometry, gyro) and the truth, for bench/mapping_replay.py
        topics = [f"/{r}/{t}" for r in robots for t in ("scan", "odom", "imu", "ground_truth")]
        bag = subprocess.Popen(["rosbag", "record", "-O", mapname + ".bag", "--tcpnodelay"] + topics,
                               env=dict(env, ROS_MASTER_URI=f"http://localhost:{port}"),
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out, _ = launch.communicate(timeout=3600)
    finally:
        if bag is not None:
            bag.send_signal(signal.SIGINT)
            bag.wait(timeout=60)
        shutil.rmtree(ros_home, ignore_errors=True)
    wall = time.time() - t0
    with open(mapname + ".log", "w") as f:
        f.write(out + f"\nbench: {wall:.0f} s of wall time\n")
    return outcome(mapname, out, wall)


def read_log(name, wfile, spawns, region, robots, noise, port, out_prefix, max_time, seed):
    """The outcome of an earlier :func:`run` (same arguments), from its log."""
    mapname = f"{out_prefix}_{name}_{len(robots)}r_{'noise' if noise else 'truth'}"
    with open(mapname + ".log") as f:
        text = f.read()
    m = re.search(r"bench: (\d+) s of wall time", text)
    return outcome(mapname, text, float(m.group(1)) if m else float("nan"))


def outcome(mapname, log, wall):
    """(map name, sim s to finish, wall s, max_time reached, blacklisted goals, the robots the mapper
    had lost at the end) of a run's log."""
    m = re.search(r"exploration finished after (\d+) s of sim time", log)
    sim = float(m.group(1)) if m else float("nan")
    m = re.search(r"the map is saved while the mapper has lost (.*?): the walls", log)
    return mapname, sim, wall, "~max_time" in log, log.count("blacklisted"), m.group(1) if m else ""


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", default="mundo,turtlebot3_world", help="comma-separated: mundo, turtlebot3_world")
    p.add_argument("--noise", type=float, default=0.05, help="odom_noise of the noisy runs")
    p.add_argument("--seed", type=int, default=1, help="the simulator's noise seed of the noisy runs")
    p.add_argument("--poses", default="truth,noise", help="comma-separated: truth (ground truth), noise (odometry noise + correction)")
    p.add_argument("--robots", default="1,2", help="comma-separated robot counts: 1, 2")
    p.add_argument("--max-time", type=float, default=1500.0, help="s of sim time per run")
    p.add_argument("--parallel", type=int, default=1, help="runs at once (sim time is what is measured)")
    p.add_argument("--png", default="", help="write PREFIX_<world>_<robots>r_<poses>.png renderings")
    p.add_argument("--port", type=int, default=11600, help="ROS master port of the first run (the next ones count up)")
    p.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                   help="one more mapping.launch argument for every run, e.g. relocalize:=false")
    p.add_argument("--record", action="store_true",
                   help="also record each run's scans, odometry and true poses to <out>_<world>_<robots>r_<poses>.bag")
    p.add_argument("--no-run", action="store_true", help="only evaluate the maps and logs of an earlier run at --out")
    p.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "exploration_bench"),
                   help="prefix of the saved maps and logs")
    a = p.parse_args()
    known = worlds()
    jobs = []
    for name in a.worlds.split(","):
        if name not in known:
            print(f"skipping {name}: not available (shared testdata missing?)")
            continue
        wfile, spawns, region = known[name]
        for noise in [{"truth": 0.0, "noise": a.noise}[k] for k in a.poses.split(",")]:
            for robots in [["r1", "r2"][:int(k)] for k in a.robots.split(",")]:
                jobs.append((name, wfile, {r: spawns[r] for r in robots}, region, robots, noise))
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with ThreadPoolExecutor(max_workers=max(1, a.parallel)) as pool:
        job = read_log if a.no_run else partial(run, record=a.record, extra=a.launch_arg)
        futures = [pool.submit(job, n, w, s, rg, rb, nz, a.port + k, a.out, a.max_time, a.seed)
                   for k, (n, w, s, rg, rb, nz) in enumerate(jobs)]
        results = [f.result() for f in futures]
    print(f"exploration: frontiers (explore_lite rules), no routes; F1 against the true walls (1 cell), "
          f"explored = known share of the free area reachable from the spawns; noise runs: odom_noise {a.noise} "
          f"(seed {a.seed}) with scan-to-map correction")
    print(f"{'world':<17} {'robots':>6} {'poses':<16} {'sim s':>7} {'wall s':>7} {'F1':>6} {'prec':>6} "
          f"{'recall':>6} {'explored':>8} {'blacklist':>9}  lost at the end")
    for (name, wfile, spawns, region, robots, noise), (mapname, sim, wall, maxed, black, lost) in zip(jobs, results):
        world = load_world(wfile)
        try:
            grid = load_map(mapname + ".yaml")
        except Exception as exc:  # noqa: BLE001  (a run that saved nothing is reported, not fatal)
            print(f"{name:<17} {len(robots):>6} {'noise+correct' if noise else 'ground truth':<16} no map: {exc}")
            continue
        ref = reachable_free(world, grid, spawns, region)
        q = map_quality(grid, world, reachable=ref)
        explored = float((ref & (grid.data >= 0)).sum()) / max(int(ref.sum()), 1)
        poses = "noise+correct" if noise else "ground truth"
        print(f"{name:<17} {len(robots):>6} {poses:<16} {sim:7.0f} {wall:7.0f} {q.f1:6.3f} {q.precision:6.3f} "
              f"{q.recall:6.3f} {100 * explored:7.1f}% {black:>9}  {lost or '-'}" + ("  (max_time reached)" if maxed else ""))
        if a.png:
            render(grid, world, f"{a.png}_{name}_{len(robots)}r_{'noise' if noise else 'truth'}.png",
                   f"{name}, {len(robots)} robot(s), {poses}: {sim:.0f} s sim, F1 {q.f1:.3f}, "
                   f"explored {100 * explored:.1f}%", limits=region)


if __name__ == "__main__":
    main()
