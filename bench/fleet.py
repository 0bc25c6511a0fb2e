#!/usr/bin/python3
"""Fleet coordination at scale: N robots with random feasible starts and goals in the thesis world.

Runs the real missions (planner, path follower, coordination: reservation, giving way, deadlock
resolution) on the unicycle model in lockstep (ROS-free, deterministic per seed), and prints per N:
success (every robot arrived), contacts (robot-robot centres closer than two Burger half-diagonals,
or a robot within its half-diagonal of a wall), deadlocks detected and resolved, makespan (sim s
until the last arrival), total driven length against the sum of single-robot optimal lengths
(visibility graph at the clearance), and planner CPU per robot (planning and coordination, per
robot, over the run).

    source env.sh && nice python3 bench/fleet.py [--robots 2 4 8 16] [--seeds 10] [--algorithm rrt]
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "src"))

from path_planning.control import unicycle_step  # noqa: E402
from path_planning.mission import Mission, State  # noqa: E402
from path_planning.params import PlannerParams  # noqa: E402
from path_planning.planners import make_checker, plan  # noqa: E402
from path_planning.world import build_world  # noqa: E402

RADIUS = 0.11      # the Burger's half-diagonal
DT = 0.05          # s, the control period (20 Hz, as params/controller.yaml)


def random_queries(world, n: int, rng, spacing: float = 1.0):
    """n (start, goal) pairs in free space, starts and goals ``spacing`` apart, each feasible alone."""
    ref = PlannerParams.from_dict({"algorithm": "visibility"})
    checker = make_checker(world, ref)
    x0, x1, y0, y1 = world.bounds
    starts, goals, optimal = [], [], []
    while len(starts) < n:
        s, g = rng.uniform([x0, y0], [x1, y1], size=(2, 2))
        if not (checker.point_free(*s) and checker.point_free(*g)) or np.linalg.norm(s - g) < 2.0:
            continue
        if any(np.linalg.norm(s - p) < spacing for p in starts) or any(np.linalg.norm(g - p) < spacing for p in goals):
            continue
        r = plan(world, s, g, ref, checker=checker)
        if r:
            starts.append(s)
            goals.append(g)
            optimal.append(r.length)
    return starts, goals, optimal


def run(world, n: int, seed: int, algorithm: str, t_max: float):
    rng = np.random.default_rng(seed)
    starts, goals, optimal = random_queries(world, n, rng)
    names = [f"robot{i}" for i in range(n)]
    cpu = {r: 0.0 for r in names}
    missions, poses = {}, {}
    for i, r in enumerate(names):
        params = PlannerParams.from_dict({"algorithm": algorithm, "seed": seed * 100 + i, "smooth": True})
        missions[r] = Mission(r, world, params, priority=i, retries=2)
        poses[r] = np.array([*starts[i], rng.uniform(-np.pi, np.pi)])
        c0 = time.process_time()
        ok = missions[r].plan_to(goals[i], poses[r])
        cpu[r] += time.process_time() - c0
        if not ok:
            return dict(success=False, reason=f"{r}: {ok.reason}")
    contacts, deadlocks, gave_way, t = 0, 0, 0, 0.0
    touching = set()
    while t < t_max and any(m.state == State.DRIVING for m in missions.values()):
        peers = {r: m.peer(poses[r]) for r, m in missions.items()}
        for r in names:
            c0 = time.process_time()
            tick = missions[r].tick(poses[r], peers, DT)
            cpu[r] += time.process_time() - c0
            deadlocks += sum(e.kind == "deadlock" for e in tick.events)
            gave_way += sum(e.kind == "gave_way" for e in tick.events)
            poses[r] = unicycle_step(poses[r], tick.u, tick.w, DT)
        now = set()
        for i, a in enumerate(names):
            if world.box_at(poses[a][0], poses[a][1], margin=RADIUS) is not None:
                now.add((a, "wall"))
            for b in names[i + 1:]:
                if np.linalg.norm(poses[a][:2] - poses[b][:2]) < 2 * RADIUS:
                    now.add((a, b))
        contacts += len(now - touching)     # a contact counts once, when it starts
        touching = now
        t += DT
    arrived = [m.record.arrived and np.linalg.norm(poses[r][:2] - missions[r].goal) < 0.1 if missions[r].goal is not None
               else False for r, m in missions.items()]
    driven = sum(m.record.driven_distance for m in missions.values())
    return dict(success=all(arrived), arrived=sum(arrived), contacts=contacts, deadlocks=deadlocks, gave_way=gave_way,
                makespan=t, driven=driven, optimal=sum(optimal), cpu=sum(cpu.values()) / n)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 4, 8, 16])
    ap.add_argument("--seeds", type=int, default=10, help="seeds per N (N = 16: at most 3)")
    ap.add_argument("--first-seed", type=int, default=1, help="seeds are first-seed, first-seed + 1, ...")
    ap.add_argument("--algorithm", default="rrt")
    ap.add_argument("--t-max", type=float, default=900.0, help="s of sim time before a run counts as failed")
    a = ap.parse_args(argv)
    world, _ = build_world(obstacles="prueba1")
    print(f"{'N':>3} | seeds | success | arrived | contacts | deadlocks | gave way | makespan s (median) | "
          f"driven / optimal | planner CPU s/robot")
    for n in a.robots:
        seeds = range(a.first_seed, a.first_seed + (min(a.seeds, 3) if n >= 16 else a.seeds))
        rows = [run(world, n, s, a.algorithm, a.t_max) for s in seeds]
        ok = [r for r in rows if "arrived" in r]
        for s, r in zip(seeds, rows):
            if not r["success"]:
                print(f"    N={n} seed {s}: not every robot arrived: {r}", file=sys.stderr)
        print(f"{n:>3} | {len(rows):>5} | {sum(r['success'] for r in rows):>3}/{len(rows):<3} | "
              f"{sum(r['arrived'] for r in ok):>3}/{n * len(rows):<3} | {sum(r['contacts'] for r in ok):>8} | "
              f"{sum(r['deadlocks'] for r in ok):>9} | {sum(r['gave_way'] for r in ok):>8} | "
              f"{np.median([r['makespan'] for r in ok]):>19.1f} | "
              f"{sum(r['driven'] for r in ok) / sum(r['optimal'] for r in ok):>16.2f} | "
              f"{np.mean([r['cpu'] for r in ok]):>8.2f}", flush=True)


if __name__ == "__main__":
    main()
