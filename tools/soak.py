#!/usr/bin/python3
"""`make soak`: N goals (default 100) over the fleet in one long bringup, as a person would send them
from rviz, to find what only a long run shows (issue 13). Starts its own master and the fleet's
bringup (rtf 0, no goals), sends each robot random free goals one after the other (seeded), and
reports arrivals, aborts and refusals, contacts, runs with no result (stuck), and each node's RSS;
exits non-zero unless every goal arrived with 0 contacts and no node's RSS grew 5 MB or more over
the second half.

    tools/soak.py [--goals 100] [--seed 1] [--timeout 300] [--fleet params/fleet.yaml]
"""
import argparse
import json
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from launched import free_port, launched  # noqa: E402  (tools/launched.py)
from path_planning.fleet import load_fleet  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--goals", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=300.0, help="sim seconds a goal may take")
    ap.add_argument("--fleet", default=os.path.join(ROOT, "params", "fleet.yaml"), help="the fleet file")
    args = ap.parse_args(argv)
    fleet = load_fleet(args.fleet)
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{free_port()}"
    os.environ.setdefault("ROS_HOME", "/tmp/path_planning_soak")
    cmd = ["roslaunch", "-p", os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1], "path_planning", "bringup.launch",
           f"fleet:={os.path.abspath(args.fleet)}", "rtf:=0", *(f"goal_{r}:=none" for r in fleet.names),
           "run_id:=soak", f"results_dir:={os.environ['ROS_HOME']}/results"]
    with launched(cmd, grace=30.0):
        return soak(args, fleet)


def soak(args, fleet):
    import xmlrpc.client

    import rosgraph
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String

    from path_planning.collision import BoxChecker
    from path_planning.world import build_world

    deadline = time.time() + 60
    while not rosgraph.is_master_online() and time.time() < deadline:
        time.sleep(0.2)
    rospy.init_node("soak", anonymous=True)
    robots = tuple(fleet.names)
    results = {r: [] for r in robots}
    truth, contacts = {}, {}
    for r in robots:
        rospy.Subscriber(f"/{r}/planner/result", String, lambda m, r=r: results[r].append(json.loads(m.data)))
        rospy.Subscriber(f"/{r}/ground_truth", Odometry, lambda m, r=r: truth.__setitem__(
            r, (m.pose.pose.position.x, m.pose.pose.position.y)))
    rospy.Subscriber("/sim/contacts", DiagnosticArray, lambda m: contacts.update(
        {s.name: int(dict((kv.key, kv.value) for kv in s.values).get("count", 0)) for s in m.status}))
    pubs = {r: rospy.Publisher(f"/{r}/move_base_simple/goal", PoseStamped, queue_size=1, latch=True) for r in robots}
    world, _ = build_world(fleet.world or None, fleet.obstacles)
    checker = BoxChecker(world, 0.45)           # goals well clear of walls and virtual obstacles
    rng = np.random.default_rng(args.seed)
    start = time.time()
    while len(truth) < len(robots) or any(p.get_num_connections() == 0 for p in pubs.values()):
        if time.time() - start > 120:
            print("soak: the bringup did not come up in 120 s", file=sys.stderr)
            return 2
        time.sleep(0.2)

    x0, x1, y0, y1 = world.bounds

    def draw(r):
        others = [truth[q] for q in robots if q != r] + [active[q][0] for q in active if q != r]
        while True:
            g = rng.uniform((x0 + 1.0, y0 + 1.0), (x1 - 1.0, y1 - 1.0))
            if checker.point_free(*g) and all(np.hypot(g[0] - o[0], g[1] - o[1]) > 1.0 for o in others):
                return g

    def send(r, g):
        msg = PoseStamped()
        msg.header.frame_id = "map"
        msg.pose.position.x, msg.pose.position.y = float(g[0]), float(g[1])
        msg.pose.orientation.w = 1.0
        results[r].clear()
        pubs[r].publish(msg)

    pids = {}
    for name in ("/sim", *(f"/{r}/planner" for r in robots)):
        api = rosgraph.Master("/soak").lookupNode(name)
        pids[name] = xmlrpc.client.ServerProxy(api).getPid("/soak")[2]

    def rss():
        out = {}
        for name, pid in pids.items():
            with open(f"/proc/{pid}/status") as f:
                out[name] = next(int(l.split()[1]) for l in f if l.startswith("VmRSS")) / 1024.0
        return out

    tally = {"sent": 0, "arrived": 0, "aborted": 0, "refused": 0, "stuck": 0}
    contacts_before = dict(contacts)
    memory = []
    active = {}
    while tally["sent"] < args.goals or active:
        for r in robots:
            if r not in active and tally["sent"] < args.goals:
                g = draw(r)
                send(r, g)
                active[r] = (g, rospy.Time.now().to_sec())
                tally["sent"] += 1
                if tally["sent"] % 10 == 0:
                    memory.append((tally["sent"], rss()))
            if r in active:
                done = [x for x in results[r] if x.get("final")]
                g, t0 = active[r]
                if done:
                    res = done[-1]
                    key = "arrived" if res.get("arrived") else ("aborted" if res.get("status") == "ABORTED" else "refused")
                    tally[key] += 1
                    if key != "arrived":
                        print(f"soak: {r} goal ({g[0]:.2f}, {g[1]:.2f}): {res.get('status')} {res.get('reason')}")
                    del active[r]
                elif rospy.Time.now().to_sec() - t0 > args.timeout:
                    tally["stuck"] += 1
                    print(f"soak: {r} goal ({g[0]:.2f}, {g[1]:.2f}): no result after {args.timeout:.0f} s (sim)")
                    del active[r]
        time.sleep(0.05)
    memory.append((tally["sent"], rss()))
    n_contacts = sum(contacts.get(r, 0) - contacts_before.get(r, 0) for r in robots)
    half = [m for n, m in memory if n >= args.goals // 2]
    growth = {k: half[-1][k] - half[0][k] for k in pids} if len(half) >= 2 else {}
    print(f"soak: {tally['sent']} goals, {tally['arrived']} arrived, {tally['aborted']} aborted, "
          f"{tally['refused']} refused, {tally['stuck']} stuck, {n_contacts} contacts, "
          f"{time.time() - start:.0f} s wall, {rospy.Time.now().to_sec():.0f} s sim")
    for k in pids:
        print(f"soak: RSS {k}: " + " ".join(f"{m[k]:.1f}" for _, m in memory) +
              f" MB; growth over the second half {growth.get(k, float('nan')):+.2f} MB")
    ok = (tally["arrived"] == args.goals and n_contacts == 0 and growth and max(growth.values()) < 5.0)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
