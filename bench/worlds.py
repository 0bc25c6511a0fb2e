#!/usr/bin/python3
"""Loading times of Gazebo worlds (parse, includes, meshes, footprints) and of their exact checker.

    bench/worlds.py [WORLD ...]     # default: worlds/*.world and the stock TurtleBot3 worlds if present

Prints one row per world: shapes, load time (median of 5, after one warm-up that imports trimesh)
and checker construction time. Target: turtlebot3_house under 1 s.
"""
import glob
import os
import statistics
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))

from path_planning.collision import exact_checker  # noqa: E402
from path_planning.world import load_world  # noqa: E402


def main(paths):
    shared = next((d for d in (os.environ.get("PATH_PLANNING_SHARED"), "/work/shared", os.path.join(ROOT, "..", "shared"))
                   if d and os.path.isdir(os.path.join(d, "testdata", "turtlebot3"))), None)
    if not paths:
        paths = sorted(glob.glob(os.path.join(ROOT, "worlds", "*.world")))
        if shared:
            tb3 = os.path.join(shared, "testdata", "turtlebot3")
            os.environ.setdefault("GAZEBO_MODEL_PATH", os.path.join(tb3, "models"))
            paths += sorted(glob.glob(os.path.join(tb3, "worlds", "turtlebot3_*.world")))
    print(f"{'world':<24} {'boxes':>5} {'circ':>5} {'poly':>5} {'above':>5} {'skip':>5} {'load[ms]':>9} {'checker[ms]':>11}")
    quiet = lambda m: None  # noqa: E731
    load_world(paths[0], warn=quiet)
    for p in paths:
        times = []
        for _ in range(5):
            t = time.perf_counter()
            w = load_world(p, warn=quiet)
            times.append(time.perf_counter() - t)
        t = time.perf_counter()
        exact_checker(w, 0.3)
        tc = time.perf_counter() - t
        print(f"{os.path.basename(p):<24} {len(w.boxes):>5} {len(w.circles):>5} {len(w.polygons):>5} "
              f"{len(w.above_band):>5} {len(w.skipped):>5} {1000 * statistics.median(times):>9.1f} {1000 * tc:>11.1f}")


if __name__ == "__main__":
    main(sys.argv[1:])
