#!/usr/bin/python3
"""Mapping benchmark: map worlds/mundo.world with both robots along the exploration routes, three ways —
ground-truth poses; odometry noise with scan-to-map correction; the same noise without correction —
and print precision / recall / F1 against the walls (one cell of tolerance), pose errors and timings.

    python3 bench/mapping.py [--noise 0.05] [--png /tmp/mapping] [--save maps/mapa]

``--png PREFIX`` writes PREFIX_<condition>.png renderings (red: the true walls); ``--save MAPNAME``
writes the noise+correction map in map_saver format.
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))

from path_planning.mapping.mapper import MapperConfig  # noqa: E402
from path_planning.mapping.metrics import map_quality, wall_raster  # noqa: E402
from path_planning.mapping.offline import map_world  # noqa: E402
from path_planning.sim import SimParams  # noqa: E402
from path_planning.world import load_world  # noqa: E402


def render(grid, world, path, title, limits=(-6.0, 6.0, -6.0, 6.0)):
    """PNG of ``grid`` (grey unknown, white free, black occupied) with the outline of ``world``'s
    walls in red (any solid kind, as the metrics rasterise them) over ``limits`` (x0, x1, y0, y1)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = grid.data
    img = np.where(d < 0, 0.75, np.where(d >= 65, 0.0, 1.0))
    x0, y0 = grid.origin[:2]
    ext = (x0, x0 + grid.width * grid.resolution, y0, y0 + grid.height * grid.resolution)
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.imshow(img, origin="lower", cmap="gray", vmin=0, vmax=1, extent=ext, interpolation="nearest")
    xs = x0 + grid.resolution * (np.arange(grid.width) + 0.5)
    ys = y0 + grid.resolution * (np.arange(grid.height) + 0.5)
    ax.contour(xs, ys, wall_raster(world, grid).astype(float), levels=[0.5], colors="r", linewidths=0.6)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_title(title, fontsize=9)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--noise", type=float, default=0.05, help="odom_noise of the noisy runs (default 0.05)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-time", type=float, default=400.0, help="s of sim time per run")
    p.add_argument("--png", default="", help="write PNG renderings PREFIX_<condition>.png")
    p.add_argument("--save", default="", help="save the noise+correction map as MAPNAME.pgm/.yaml")
    a = p.parse_args()
    world = load_world(os.path.join(ROOT, "worlds", "mundo.world"))
    conditions = [("ground_truth", 0.0, "truth", False),
                  ("noise_corrected", a.noise, "odom", True),
                  ("noise_uncorrected", a.noise, "odom", False)]
    print(f"mapping {world.source}: 2 robots, routes of path_planning.mapping.exploration, "
          f"odom_noise {a.noise}, seed {a.seed}, 0.05 m cells, tolerance 1 cell")
    print(f"{'condition':<19} {'precision':>9} {'recall':>7} {'F1':>6} {'err mean/max m':>15} "
          f"{'accepted':>9} {'sim s':>6} {'wall s':>7} {'mapper ms/scan':>15} {'contacts':>8}")
    for name, noise, source, correct in conditions:
        run = map_world(SimParams(rtf=0.0, odom_noise=noise, seed=a.seed), MapperConfig(correct=correct),
                        pose_source=source, max_time=a.max_time)
        grid = run.mapper.grid.to_grid()
        q = map_quality(grid, world)
        errs = np.concatenate([np.asarray(e) for e in run.pose_errors.values()])
        acc = sum(t.accepted for t in run.mapper.robots.values())
        print(f"{name:<19} {q.precision:9.3f} {q.recall:7.3f} {q.f1:6.3f} {errs.mean():7.3f}/{errs.max():<7.3f} "
              f"{acc:>4}/{run.scans:<4} {run.sim_time:6.1f} {run.wall_time:7.1f} "
              f"{1000 * run.insert_time / max(run.scans, 1):15.1f} {run.contacts:8d}"
              + ("" if run.finished else "  (routes not finished)"))
        if a.png:
            render(grid, world, f"{a.png}_{name}.png", f"{name}: P {q.precision:.3f} R {q.recall:.3f} F1 {q.f1:.3f}")
        if a.save and name == "noise_corrected":
            from path_planning.mapio import save_map
            folder, base = os.path.split(os.path.abspath(a.save))
            os.chdir(folder)
            save_map(grid, base)
            os.chdir(ROOT)
            print(f"  saved {a.save}.pgm / .yaml")


if __name__ == "__main__":
    main()
