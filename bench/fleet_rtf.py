#!/usr/bin/python3
"""The simulator's real-time factor under the full fleet bringup, as users run it: the generated
fleet launch (simulator, a robot_state_publisher and a planner per robot, map server) at rtf:=0,
N robots with random feasible goals in the thesis world (bench/fleet.py's queries). Prints, per N,
sim seconds per wall second over the driving window, and the 1-minute load average (the machine may
be shared).

    source env.sh && nice python3 bench/fleet_rtf.py [--robots 2 8] [--seconds 30]
"""
from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "src"))

from fleet import random_queries  # noqa: E402  (bench/fleet.py)
from path_planning.world import build_world  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fleet_file(n: int, seed: int, folder: str) -> str:
    world, _ = build_world(obstacles="prueba1")
    starts, goals, _ = random_queries(world, n, np.random.default_rng(seed))
    robots = [{"name": f"robot{i}", "spawn": [float(s[0]), float(s[1]), 0.0], "goal": [float(g[0]), float(g[1])],
               "planner": {"seed": i + 1, "smooth": True}} for i, (s, g) in enumerate(zip(starts, goals))]
    path = os.path.join(folder, f"fleet{n}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump({"obstacles": "prueba1", "defaults": {"algorithm": "rrt"}, "robots": robots}, f)
    return path


def measure(n: int, seconds: float, seed: int) -> tuple:
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}", ROS_HOME=tmp)
        launch = subprocess.Popen(["rosrun", "path_planning", "fleet", fleet_file(n, seed, tmp), "rtf:=0",
                                   f"results_dir:={tmp}"], env=env, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True)
        probe = ("import time, rospy\n"
                 "from rosgraph_msgs.msg import Clock\n"
                 "last = [0.0]\n"
                 "rospy.init_node('rtf_probe', disable_signals=True)\n"
                 "rospy.Subscriber('/clock', Clock, lambda m: last.__setitem__(0, m.clock.to_sec()))\n"
                 "while last[0] < 5.0: time.sleep(0.05)\n"   # the planners are up and driving
                 "s0, w0 = last[0], time.time()\n"
                 f"time.sleep({seconds})\n"
                 "print((last[0] - s0) / (time.time() - w0))\n")
        try:
            out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True,
                                 timeout=seconds + 300)
            rtf = float(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else float("nan")
        finally:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(60)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
        return rtf, os.getloadavg()[0]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 8])
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    print(f"{'N':>3} | sim s / wall s (full bringup, rtf:=0) | load average")
    for n in a.robots:
        rtf, load = measure(n, a.seconds, a.seed)
        print(f"{n:>3} | {rtf:>38.1f} | {load:.1f}", flush=True)


if __name__ == "__main__":
    main()
