#!/usr/bin/python3
"""The simulator's real-time factor under the full fleet bringup, as users run it: the generated
fleet launch (simulator, planners, map server; the robots' tf comes from the simulator) at rtf:=0,
N robots with random feasible goals in the thesis world (bench/fleet.py's queries), measured over a
window of sim time that opens when every planner has published its plan.

The machine may be shared, so besides the wall-clock RTF (sim seconds per wall second, with the
1-minute load average) it prints each process kind's CPU seconds per simulated second (utime + stime
from /proc, all threads, over the same window), which hardly depends on what else the host runs, and
the RTF an idle machine would give: min(cores / all processes' CPU per sim s, 1 / the simulator's).
The first term assumes the work spreads over the cores, the second is the simulator's serial bound
(its process, receive threads included). Both assume the same CPU per sim s on an idle host (a
loaded one inflates it somewhat: caches, context switches), so on a loaded host they are
conservative.

At rtf 0 the simulator runs in lockstep with the planners (a driven robot holds it until its next
command): the wall RTF is then bound by how fast the planners answer, which the CPU figures do not
show; ``lockstep:=false`` measures the simulator running free.

    source env.sh && nice python3 bench/fleet_rtf.py [--robots 2 8] [--sim-seconds 60] [ARG:=VALUE ...]
    source env.sh && nice python3 bench/fleet_rtf.py --fleet my_fleet.yaml [--sim-seconds 60]   # your fleet
"""
from __future__ import annotations

import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tools"))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "src"))

from fleet import random_queries  # noqa: E402  (bench/fleet.py)
from launched import free_port, launched  # noqa: E402  (tools/launched.py)
from path_planning.fleet import load_fleet  # noqa: E402
from path_planning.world import build_world  # noqa: E402

KINDS = ("sim_node", "planner_node", "robot_state_publisher", "map_server", "rosmaster", "rosout", "roslaunch")
TICK = os.sysconf("SC_CLK_TCK")


def fleet_file(n: int, seed: int, folder: str) -> str:
    world, _ = build_world(obstacles="prueba1")
    starts, goals, _ = random_queries(world, n, np.random.default_rng(seed))
    robots = [{"name": f"robot{i}", "spawn": [float(s[0]), float(s[1]), 0.0], "goal": [float(g[0]), float(g[1])],
               "planner": {"seed": i + 1, "smooth": True}} for i, (s, g) in enumerate(zip(starts, goals))]
    path = os.path.join(folder, f"fleet{n}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump({"obstacles": "prueba1", "defaults": {"algorithm": "rrt"}, "robots": robots}, f)
    return path


def kind_of(cmdline: list) -> str:
    """The process kind of a command line (a ROS node's script or executable name)."""
    for arg in cmdline[:3]:
        base = os.path.basename(arg)
        if base in KINDS:
            return base
    return os.path.basename(cmdline[0]) if cmdline else "?"


def tree_cpu(root: int) -> dict:
    """{pid: (kind, CPU s)} of ``root`` and all its descendants (roslaunch puts each node in a
    session of its own, so they are found by parent pid)."""
    procs = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
        except (OSError, IndexError):
            continue
        procs[int(pid)] = (int(fields[1]), kind_of(cmd), (int(fields[11]) + int(fields[12])) / TICK)
    children = collections.defaultdict(list)
    for pid, (ppid, _, _) in procs.items():
        children[ppid].append(pid)
    out, todo = {}, [root]
    while todo:
        pid = todo.pop()
        if pid in procs:
            out[pid] = procs[pid][1:]
        todo.extend(children[pid])
    return out


def probe(root: int, robots: list, span: float) -> None:
    """Run as a node under the fleet's master: once every robot's planner has published its plan (it
    drives), sample the CPU of ``root``'s process tree at the next /clock and ``span`` sim s later;
    print one JSON line (sim and wall seconds, load average, CPU s per process)."""
    import threading
    import time

    import rospy
    from nav_msgs.msg import Path
    from rosgraph_msgs.msg import Clock

    planned = set()
    marks = []
    samples = []
    done = threading.Event()

    def on_plan(_msg, name):
        planned.add(name)

    def on_clock(msg):
        t = msg.clock.to_sec()
        if not marks and len(planned) == len(robots) and not samples:
            marks.extend([t, t + span])
        if marks and t >= marks[0]:
            marks.pop(0)
            samples.append((t, time.time(), os.getloadavg()[0], tree_cpu(root)))
            if not marks:
                done.set()

    rospy.init_node("rtf_probe", disable_signals=True)
    for name in robots:
        rospy.Subscriber(f"/{name}/plan", Path, on_plan, callback_args=name)
    rospy.Subscriber("/clock", Clock, on_clock, queue_size=1)
    done.wait()
    (s0, w0, _, c0), (s1, w1, load, c1) = samples
    cpu = {pid: (kind, c1[pid][1] - c) for pid, (kind, c) in c0.items() if pid in c1}
    print(json.dumps({"sim": s1 - s0, "wall": w1 - w0, "load": load, "cpu": cpu}))


def measure(n: int, span: float, seed: int, args=(), fleet: str = "") -> dict:
    """One run of ``fleet`` (a fleet file whose robots have goals), or of ``n`` robots with random
    goals in the thesis world (``seed``)."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}", ROS_HOME=tmp)
        path = fleet or fleet_file(n, seed, tmp)
        names = load_fleet(path).names
        cmd = ["rosrun", "path_planning", "fleet", path, "rtf:=0", f"results_dir:={tmp}", *args]
        with launched(cmd, env) as launch:
            code = (f"import sys; sys.path.insert(0, {HERE!r}); import fleet_rtf; "
                    f"fleet_rtf.probe({launch.pid}, {list(names)!r}, {span})")
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
        if out.returncode != 0 or not out.stdout.strip():
            raise RuntimeError(f"N={len(names)}: the probe failed: {out.stderr[-2000:]}")
        return json.loads(out.stdout.strip().splitlines()[-1])


def report(n: int, r: dict, cores: int) -> None:
    per_kind = collections.defaultdict(lambda: [0, 0.0])
    for kind, cpu in r["cpu"].values():
        per_kind[kind][0] += 1
        per_kind[kind][1] += cpu / r["sim"]
    total = sum(v for _, v in per_kind.values())
    sim = per_kind.get("sim_node", [0, float("nan")])[1]
    idle = min(cores / total, 1.0 / sim)
    print(f"N={n}: wall RTF {r['sim'] / r['wall']:.1f}x over {r['sim']:.0f} sim s, load average {r['load']:.1f}; "
          f"idle {cores}-core RTF {idle:.1f}x (all processes {cores / total:.1f}x, simulator alone {1.0 / sim:.1f}x)")
    print(f"    {'process kind':<24} {'count':>5} {'CPU s / sim s':>14}")
    for kind, (count, cpu) in sorted(per_kind.items(), key=lambda kv: -kv[1][1]):
        print(f"    {kind:<24} {count:>5} {cpu:>14.4f}")
    print(f"    {'total':<24} {sum(c for c, _ in per_kind.values()):>5} {total:>14.4f}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 8])
    ap.add_argument("--sim-seconds", type=float, default=60.0, help="sim s measured per N")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--fleet", default="", help="measure this fleet file (its robots need goals) instead of --robots")
    ap.add_argument("args", nargs="*", metavar="ARG:=VALUE", help="launch args of the fleet (lockstep:=false)")
    a = ap.parse_args(argv)
    cores = len(os.sched_getaffinity(0))
    if a.fleet:
        report(len(load_fleet(a.fleet).names), measure(0, a.sim_seconds, a.seed, a.args, a.fleet), cores)
        return
    for n in a.robots:
        report(n, measure(n, a.sim_seconds, a.seed, a.args), cores)


if __name__ == "__main__":
    main()
