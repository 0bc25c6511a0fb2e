"""``pruebas run``: one thesis test as menuTesis.sh runs it, in Python.

Per trial: put the robots at their starts when a simulator is already running (as the thesis's user
did with Rviz's 2D Pose Estimate), start ``launch/prueba.launch`` with the test's queries and wait for
its monitor to end the run, then read the run's JSON and print its table. Then the trials' summary.
Ctrl-C stops what it started. The exit code is the worst robot's (see ``pruebas --help``).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from typing import Dict, List, Optional
from urllib.parse import urlparse

from path_planning.pruebas_cli import (EXIT_INTERRUPTED, EXIT_NO_RESULT, _read_run, print_run, print_summary,
                                       queries_of)
from path_planning.world import package_root


def results_dir(a) -> str:
    """--results, else $PATH_PLANNING_RESULTS, else the source tree's results/ (installed: ROS_HOME's)."""
    if a.results:
        return a.results
    if os.environ.get("PATH_PLANNING_RESULTS"):
        return os.environ["PATH_PLANNING_RESULTS"]
    root = package_root()
    if os.path.isfile(os.path.join(root, "env.sh")):
        return os.path.join(root, "results")
    return os.path.join(os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")), "path_planning", "results")


def launch_args(a, queries, seed: int) -> List[str]:
    """prueba.launch's arguments for one trial."""
    out = [f"prueba:={a.prueba}", f"algorithm:={a.algoritmo}", f"seed:={seed}"]
    for q in queries:
        out += [f"obstacles_{q.robot}:={q.obstacles}", f"iterations_{q.robot}:={q.iterations}",
                f"{q.robot}_x:={q.start[0]}", f"{q.robot}_y:={q.start[1]}", f"goal_{q.robot}:={q.goal[0]} {q.goal[1]}"]
        if q.sigma is not None:
            out.append(f"sigma_{q.robot}:={q.sigma}")
        if q.algorithm == "prm":
            out.append(f"early_stop_{q.robot}:={str(q.early_stop).lower()}")
    return out


def _master_port() -> int:
    return urlparse(os.environ.get("ROS_MASTER_URI", "http://localhost:11311")).port or 11311


def _running_nodes() -> set:
    """Node names known to the master at ROS_MASTER_URI (empty when none answers)."""
    import rosgraph
    try:
        state = rosgraph.Master("/pruebas").getSystemState()
    except (OSError, rosgraph.MasterException):
        return set()
    return {n for group in state for _, nodes in group for n in nodes}


class _Teleporter:
    """Publishes each robot's start on /rX/initialpose (the simulator moves it there)."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import PoseWithCovarianceStamped
        self.rospy, self.msg_class = rospy, PoseWithCovarianceStamped
        rospy.init_node("pruebas", anonymous=True, disable_signals=True)
        self.pubs: Dict[str, object] = {}

    def __call__(self, robot: str, x: float, y: float) -> None:
        if robot not in self.pubs:
            self.pubs[robot] = self.rospy.Publisher(f"/{robot}/initialpose", self.msg_class, queue_size=1, latch=True)
        pub = self.pubs[robot]
        deadline = time.time() + 5.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        m = self.msg_class()
        m.header.frame_id = "map"
        m.pose.pose.position.x, m.pose.pose.position.y = x, y
        m.pose.pose.orientation.w = 1.0
        pub.publish(m)


class _Launch:
    """roslaunch in its own session, so that Ctrl-C reaches it through :meth:`stop` only."""

    def __init__(self, cmd: List[str], log: str):
        self.log = open(log, "w")
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def wait(self) -> int:
        try:
            return self.proc.wait()
        finally:
            self.log.close()

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGTERM)
                self.proc.wait()
        self.log.close()


def run_prueba(a, out=print) -> int:
    """Run ``a.trials`` trials of the test the flags describe; print tables and summary."""
    if hasattr(sys.stdout, "reconfigure"):
        sys.stdout.reconfigure(line_buffering=True)
    queries, drawn = queries_of(a)
    results = results_dir(a)
    if not a.dry_run:
        os.makedirs(results, exist_ok=True)
    if drawn:
        out(f"Los obstaculos arbitrarios son: el {drawn[0]}, el {drawn[1]} y el {drawn[2]}")
    launch: Optional[_Launch] = None
    runs, codes, teleport, bag = [], [], None, None

    def on_term(_sig, _frame):
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, on_term)
    try:
        for k in range(a.trials):
            seed = a.seed + 10 * k
            if a.trials > 1:
                out(f"--- Ensayo {k + 1} de {a.trials}")
            run_id = f"prueba{a.prueba}-{a.algoritmo}-{time.strftime('%Y%m%d-%H%M%S')}-s{seed}"
            json_path = os.path.join(results, run_id + ".json")
            bag = os.path.join(results, run_id + ".bag")
            log = os.path.join(results, run_id + ".log")
            nodes = set() if a.dry_run else _running_nodes()
            sim, rviz = "/sim" not in nodes, a.rviz and "/rviz" not in nodes
            if not sim:
                teleport = teleport or _Teleporter()
                for q in queries:
                    out(f"Simulador en marcha: {q.robot} a la salida ({q.start[0]}, {q.start[1]})")
                    teleport(q.robot, q.start[0], q.start[1])
            cmd = ["roslaunch", "-p", str(_master_port()), "path_planning", "prueba.launch",
                   *launch_args(a, queries, seed), f"output:={json_path}", f"run_id:={run_id}",
                   f"results_dir:={results}", f"rviz:={str(rviz).lower()}", f"sim:={str(sim).lower()}",
                   f"rtf:={a.rtf:g}", f"record:={str(a.record).lower()}", f"bag:={bag}"]
            if a.dry_run:
                out(" ".join(cmd))
                continue
            out(f"Ejecutando Prueba {a.prueba} con {a.algoritmo.upper()} (semilla {seed})... registro: {log}")
            launch = _Launch(cmd, log)
            launch.wait()
            launch = None
            if not os.path.isfile(json_path):
                out(f"La prueba terminó sin resultados; últimas líneas de {log}:")
                with open(log, errors="replace") as f:
                    out("".join(f.readlines()[-15:]).rstrip())
                codes.append(EXIT_NO_RESULT)
                break
            run = _read_run(json_path)
            runs.append(run)
            codes.append(print_run(run, out))
    except KeyboardInterrupt:
        out("\nInterrumpido: deteniendo la prueba...")
        if launch is not None:
            launch.stop()
        return EXIT_INTERRUPTED
    if a.dry_run:
        return 0
    if runs and (a.trials > 1 or a.plot):
        if a.trials > 1:
            out("")
        plot = os.path.join(results, f"prueba{a.prueba}-{a.algoritmo}-{time.strftime('%Y%m%d-%H%M%S')}.png") \
            if a.plot else None
        print_summary(runs, f"Prueba {a.prueba} {a.algoritmo.upper()}", plot, table=a.trials > 1, out=out)
    out(f"CSV: {os.path.join(results, 'runs.csv')}")
    if a.record and bag:
        out(f"Bag: {bag}")
    return max(codes, default=EXIT_NO_RESULT)
