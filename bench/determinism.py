#!/usr/bin/python3
"""Determinism in sim time: the same seeded fleet run (params/fleet.yaml, the thesis's two robots,
rtf:=0) once as the host is, once with two CPU-burning processes beside it. Prints each robot's
arrival, contacts, driven distance and the sim time it set off at (when its planner's status first
says it drives) for both runs, and whether they
agree (same arrivals and contact counts, driven distances within 5 %, set off within 1 s).

    source env.sh && python3 bench/determinism.py [--fleet params/fleet.yaml] [--burners 2] [ARG:=VALUE ...]

ARG:=VALUE pairs go to the fleet's launch (e.g. lockstep:=false, to see rtf 0 without lockstep).
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from fleet_rtf import free_port  # noqa: E402  (bench/fleet_rtf.py)

COLLECT = """
import json, sys, time, rosgraph, rospy
from std_msgs.msg import String
master = rosgraph.Master('/determinism_probe')
def has(key):
    try:
        return master.hasParam(key)
    except OSError:   # the master is not up yet
        return False
while not (has('/fleet/robots') and has('/use_sim_time')): time.sleep(0.1)
rospy.init_node('determinism_probe', disable_signals=True)   # after /use_sim_time: rospy.get_time() is sim time
robots, res, set_off = rospy.get_param('/fleet/robots'), {}, {}
def on(msg, r):
    d = json.loads(msg.data)
    if d.get('final'):
        res[r] = dict(d, set_off=set_off.get(r))
def on_status(msg, r):   # the sim time its planner first said it drives (the simulator holds for it then)
    if not json.loads(msg.data)['parked']:
        set_off.setdefault(r, rospy.get_time())
for r in robots:
    rospy.Subscriber('/%s/planner/result' % r, String, on, callback_args=r)
    rospy.Subscriber('/%s/planner/status' % r, String, on_status, callback_args=r)
deadline = time.time() + float(sys.argv[1])
while time.time() < deadline and not all(res.get(r, {}).get('arrived') for r in robots): time.sleep(0.2)
time.sleep(1.0)
print(json.dumps({r: {k: res.get(r, {}).get(k) for k in ('arrived', 'contacts', 'driven_distance', 'drive_time_s', 'goal_error', 'set_off')}
                  for r in robots}))
"""


def run(fleet: str, burners: int, timeout: float, args=()) -> dict:
    burn = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(burners)]
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}", ROS_HOME=tmp)
        launch = subprocess.Popen(["rosrun", "path_planning", "fleet", fleet, "rtf:=0", f"results_dir:={tmp}", *args],
                                  env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        try:
            out = subprocess.run([sys.executable, "-c", COLLECT, str(timeout)], env=env, capture_output=True,
                                 text=True, timeout=timeout + 120)
            return json.loads(out.stdout.strip().splitlines()[-1])
        finally:
            os.killpg(launch.pid, signal.SIGINT)
            for b in burn:
                b.kill()
            try:
                launch.wait(60)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fleet", default=os.path.join(os.path.dirname(HERE), "params", "fleet.yaml"))
    ap.add_argument("--burners", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=600.0, help="wall s per run")
    ap.add_argument("args", nargs="*", metavar="ARG:=VALUE", help="launch args of the fleet")
    a = ap.parse_args(argv)
    runs = {"as is": run(a.fleet, 0, a.timeout, a.args),
            f"{a.burners} burners": run(a.fleet, a.burners, a.timeout, a.args)}
    print("run        | robot | arrived | contacts | driven m | set off at s (sim) | driving s (sim) | goal error m")
    for name, res in runs.items():
        for r, d in res.items():
            print(f"{name:<10} | {r:<5} | {d['arrived']!s:<7} | {d['contacts']!s:>8} | {d['driven_distance'] or 0:8.2f} | "
                  f"{d['set_off'] or 0:17.1f} | {d['drive_time_s'] or 0:15.1f} | {d['goal_error'] or 0:.3f}")
    a_, b_ = runs.values()
    same = all(a_[r]["arrived"] == b_[r]["arrived"] and a_[r]["contacts"] == b_[r]["contacts"] == 0 and
               abs((a_[r]["driven_distance"] or 0) - (b_[r]["driven_distance"] or 0)) <= 0.05 * (a_[r]["driven_distance"] or 1)
               and abs((a_[r]["set_off"] or 0) - (b_[r]["set_off"] or 0)) <= 1.0
               for r in a_)
    print(f"same arrivals, 0 contacts, driven distances within 5 %, set off within 1 s: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
