#!/usr/bin/python3
"""Real-time factor of the simulator node with rtf:=0 and full sensor rates, for 2, 4, 8 and 16
robots in worlds/mundo.world, plus the node's peak RSS and its RSS over a long run (flatness).
The machine may be shared: each row also gives the node's CPU time per sim second as a real-time
factor ("sim s / node CPU s", less sensitive to other load) and the 1-minute load average.

Starts its own rosmaster on a free port and the real sim node; a subscriber process takes every
topic (odom, ground truth, joint states, scan, tf with the robots' wheel links, clock) so the node
serializes everything, as with controllers and rviz attached. The robots drive in circles (they bump into
walls and each other). Prints a table.

    source env.sh && python3 bench/sim_rtf.py [--robots 2 4 8 16] [--seconds 10] [--long 600]
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "src"))

from launched import free_port  # noqa: E402  (tools/launched.py)
from path_planning.world import load_world  # noqa: E402


def spawn_poses(n: int, world_path: str):
    """n poses on a 0.6 m grid, at least 0.3 m from every wall."""
    world = load_world(world_path)
    poses = []
    y = 5.4
    while y > -5.5 and len(poses) < n:
        x = -5.4
        while x < 5.5 and len(poses) < n:
            if world.box_at(x, y, margin=0.3) is None:
                poses.append((x, y))
            x += 0.6
        y -= 0.6
    return poses


def rss_kb(pid: int):
    """(VmRSS, VmHWM) of a process, kB."""
    vals = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(("VmRSS", "VmHWM")):
                vals[line.split(":")[0]] = int(line.split()[1])
    return vals.get("VmRSS", 0), vals.get("VmHWM", 0)


def cpu_s(pid: int) -> float:
    """User + system CPU time of a process (all its threads), s."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_pid(proc: subprocess.Popen) -> int:
    """The python process of the node (sim_node may be exec'd directly, so it is the Popen's pid)."""
    return proc.pid


def run_case(n: int, seconds: float, world: str, long_run: float = 0.0):
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState, LaserScan
    from tf2_msgs.msg import TFMessage

    poses = spawn_poses(n, world)
    robots = "[" + ", ".join(f"{{name: b{i}, x: {x:.2f}, y: {y:.2f}, yaw: 0.0}}" for i, (x, y) in enumerate(poses)) + "]"
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "sim_node"), "__name:=sim", "_rtf:=0.0",
           "_lockstep_lag:=0.0",   # one latched command per robot: no controller to wait for
           f"_world:={world}", f"_robots:={robots}", "_cmd_timeout:=1000000.0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    latest = {"sim": 0.0}
    counts = {"msgs": 0}

    def on_clock(msg):
        latest["sim"] = msg.clock.to_sec()

    def on_any(_msg):
        counts["msgs"] += 1

    subs = [rospy.Subscriber("/clock", Clock, on_clock, queue_size=100),
            rospy.Subscriber("/tf", TFMessage, on_any, queue_size=100)]
    pubs = []
    for i in range(n):
        for topic, typ in (("odom", Odometry), ("ground_truth", Odometry), ("joint_states", JointState),
                           ("scan", LaserScan)):
            subs.append(rospy.Subscriber(f"/b{i}/{topic}", typ, on_any, queue_size=100))
        pubs.append(rospy.Publisher(f"/b{i}/cmd_vel", Twist, queue_size=1, latch=True))
    deadline = time.time() + 30
    while latest["sim"] <= 0.0 and time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"sim node exited: {proc.stderr.read()[-2000:]}")
        time.sleep(0.05)
    for i, p in enumerate(pubs):
        t = Twist()
        t.linear.x, t.angular.z = 0.15, 0.4 if i % 2 else -0.4
        p.publish(t)
    time.sleep(2.0)  # connections settle
    w0, s0, m0, c0 = time.time(), latest["sim"], counts["msgs"], cpu_s(node_pid(proc))
    rss_trace = []
    target_wall = seconds
    while True:
        time.sleep(0.5)
        el = time.time() - w0
        rss_trace.append((latest["sim"], rss_kb(node_pid(proc))[0]))
        if long_run > 0:
            if latest["sim"] >= long_run:
                break
            if el > 900:
                break
        elif el >= target_wall:
            break
    w1, s1, m1, c1 = time.time(), latest["sim"], counts["msgs"], cpu_s(node_pid(proc))
    load = os.getloadavg()[0]
    rss, hwm = rss_kb(node_pid(proc))
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
    for s in subs:
        s.unregister()
    for p in pubs:
        p.unregister()
    return {"n": n, "rtf": (s1 - s0) / (w1 - w0), "msgs_per_s": (m1 - m0) / (w1 - w0), "rss": rss,
            "hwm": hwm, "trace": rss_trace, "sim": s1, "cpu_rtf": (s1 - s0) / max(c1 - c0, 1e-9), "load": load}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 4, 8, 16])
    ap.add_argument("--seconds", type=float, default=10.0, help="wall seconds measured per case")
    ap.add_argument("--long", type=float, default=600.0, help="sim seconds of the 2-robot RSS run (0: skip)")
    ap.add_argument("--world", default=os.path.join(ROOT, "worlds", "mundo.world"))
    args = ap.parse_args(argv)

    port = free_port()
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        import rosgraph
        import rospy
        for _ in range(100):
            if rosgraph.is_master_online():
                break
            time.sleep(0.1)
        rospy.init_node("sim_rtf_bench", anonymous=True, disable_signals=True)
        from path_planning.sim.params import SimParams
        d = SimParams()
        print(f"sim node, rtf:=0, physics {d.physics_rate:g} Hz, odom/joint_states/ground_truth/tf {d.odom_rate:g} Hz "
              f"(wheels {d.wheel_tf_rate:g} Hz), scan {d.lidar_rate:g} Hz x {d.lidar_beams} beams, /clock {d.clock_rate:g} Hz "
              f"(sim time), every topic subscribed; {os.cpu_count()} CPUs")
        print(f"load average (1, 5, 15 min) at start: {', '.join(f'{v:.2f}' for v in os.getloadavg())}")
        print(f"{'robots':>6} {'rtf (x real time)':>18} {'sim s/node CPU s':>17} {'msgs/s received':>16} "
              f"{'RSS MB':>8} {'peak RSS MB':>12} {'load 1 min':>11}")
        for n in args.robots:
            r = run_case(n, args.seconds, args.world)
            print(f"{r['n']:>6} {r['rtf']:>18.1f} {r['cpu_rtf']:>17.1f} {r['msgs_per_s']:>16.0f} {r['rss'] / 1024:>8.1f} "
                  f"{r['hwm'] / 1024:>12.1f} {r['load']:>11.2f}", flush=True)
        if args.long > 0:
            r = run_case(2, 0, args.world, long_run=args.long)
            trace = r["trace"]
            print(f"\nRSS of the 2-robot node over {r['sim']:.0f} s of sim time (rtf:=0, {r['rtf']:.1f}x):")
            marks = [0.1, 0.25, 0.5, 0.75, 1.0]
            for frac in marks:
                sim_t, kb = min(trace, key=lambda p: abs(p[0] - frac * r["sim"]))
                print(f"  t_sim = {sim_t:7.1f} s   RSS = {kb / 1024:7.1f} MB")
            first = min(trace, key=lambda p: abs(p[0] - 0.1 * r["sim"]))[1]
            print(f"  growth from 10 % to 100 % of the run: {(trace[-1][1] - first) / 1024:+.1f} MB; "
                  f"peak RSS {r['hwm'] / 1024:.1f} MB")
    finally:
        master.send_signal(signal.SIGINT)
        master.wait(10)


if __name__ == "__main__":
    main()
