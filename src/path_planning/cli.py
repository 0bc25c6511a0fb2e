"""``plan``: one planning query from the command line, no roscore needed.

Prints the thesis's table row (Algoritmo, # Iteraciones, # Nodos, Distancia [m], Tiempo) or, with
``--json``, the result as JSON. Without ``--algorithm`` it uses the params file's planner (the
registry's default, which answers every solvable query); the thesis's are ``--algorithm rrt|prm``.
``--list-planners`` prints every planner with its declared parameters. Exit status: 0 path found,
1 no path (INFEASIBLE, BUDGET_EXHAUSTED or EXTRACTION_FAILED: the status says which), 2 bad input
(the message names the value). ``--plot out.png`` draws the world, the tree/roadmap and the path (matplotlib, Agg).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from typing import List, Optional

from .collision import BoxChecker, CompositeChecker, GridChecker, exact_checker
from .errors import ParamError, PathPlanningError, WorldError, report
from .mapio import load_map
import yaml

from .params import CLOCKS, EXTRACTIONS, PlannerParams, load_params, parse_region
from .planners import plan, registry
from .planners.result import PlanResult
from .world import build_world, package_root

EXIT_FOUND, EXIT_NO_PATH, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's own exit status is 2 as well; keep the message short
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"plan: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="plan", description="Plan a path with one of the registered planners (the thesis's RRT and "
                                         "PRM among them), or the optimal reference.")
    p.add_argument("--list-planners", action="store_true", help="list the planners and their parameters, then exit")
    p.add_argument("--world", help="Gazebo SDF world (default: worlds/mundo.world; model:// through GAZEBO_MODEL_PATH)")
    p.add_argument("--bounds", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                   help="planning bounds [m] (default: the world's WORLD.yaml, else its extent + 0.5 m)")
    p.add_argument("--strict", action="store_true", help="a world element that cannot be used is an error")
    p.add_argument("--obstacles", default="prueba1",
                   help="virtual obstacle set of params/obstacles.yaml: prueba1, prueba2:4,1,7, prueba2_all, "
                        "prueba3, prueba3_prm_r1, prueba3_prm_r2, none (default prueba1)")
    p.add_argument("--obstacles-file", help="obstacle catalogue (default: params/obstacles.yaml)")
    p.add_argument("--map", help="map_server YAML: plan on this occupancy grid (plus the virtual obstacles) "
                                 "instead of the SDF walls")
    p.add_argument("--start", nargs=2, type=float, metavar=("X", "Y"), help="start [m] (required)")
    p.add_argument("--goal", nargs=2, type=float, metavar=("X", "Y"), help="goal [m] (required)")
    p.add_argument("--algorithm", choices=registry.names(),
                   help=f"default from the params file ({registry.DEFAULT}); the thesis's: {', '.join(registry.THESIS)}")
    p.add_argument("--params", help="planner parameter YAML (default: params/planner.yaml)")
    p.add_argument("--sigma", type=float, help="RRT step length [m], 0.1-0.9 (thesis default 0.8)")
    p.add_argument("--iterations", type=int, help="sample budget (default: the planner's own, 1000 for rrt and prm)")
    p.add_argument("--seed", type=int, help="random seed (default: drawn, and reported)")
    p.add_argument("--clearance", type=float, help="clearance from obstacles [m] (default 0.3)")
    p.add_argument("--extraction", choices=EXTRACTIONS, help="path extraction: astar (default) or thesis")
    p.add_argument("--smooth", action="store_true", default=None, help="shortcut-smooth the path")
    p.add_argument("--time-limit", type=float, metavar="S", help="time budget [s] (with the iteration budget: "
                                                                   "whichever ends first)")
    p.add_argument("--clock", choices=CLOCKS, help="what --time-limit measures (default cpu)")
    p.add_argument("--stop-at-first", action="store_true", default=None,
                   help="anytime planners stop at their first solution")
    p.add_argument("--cost-target", type=float, metavar="M", help="anytime planners stop once the path is this short")
    p.add_argument("--param", action="append", default=[], metavar="PLANNER.KEY=VALUE",
                   help="any declared parameter, e.g. prm.neighbours=6 or rrt_star.rewire_factor=1.5 (repeatable)")
    p.add_argument("--region", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                   help="sampling region (default: the obstacle set's region, else the bounds)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--tree", action="store_true", help="with --json: include the tree/roadmap")
    p.add_argument("--plot", metavar="OUT.png", help="draw world, tree/roadmap and path to this image")
    return p


def table_row(res: PlanResult) -> str:
    """The thesis's columns (Tables 3.1-3.4), plus the status."""
    head = f"{'Algoritmo':<10} {'# Iteraciones':>13} {'# Nodos':>8} {'Distancia [m]':>14} {'Tiempo [s]':>11}  Estado"
    dist = f"{res.length:.2f}" if res else "-"
    row = (f"{res.algorithm.upper():<10} {res.iterations:>13d} {res.nodes:>8d} {dist:>14} "
           f"{res.time_s:>11.4f}  {res.status.name}")
    return head + "\n" + row


def plot(path: str, res: PlanResult, world, checker, title: str = "") -> None:
    """World, inflated outline, tree/roadmap, path, start (green) and goal (red)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon

    fig, ax = plt.subplots(figsize=(7, 7))
    x0, x1, y0, y1 = checker.bounds
    grid = getattr(checker, "grid", None)
    if grid is None and isinstance(checker, CompositeChecker):
        grid = next((m.grid for m in checker.members if isinstance(m, GridChecker)), None)
    if grid is not None:
        gx0, gx1, gy0, gy1 = grid.extent()
        img = np.where(grid.data < 0, 0.5, np.where(grid.data >= 65, 0.0, 1.0))
        ax.imshow(img, origin="lower", extent=(gx0, gx1, gy0, gy1), cmap="gray", vmin=0, vmax=1)
    for b in (world.boxes if world is not None else ()):
        ax.add_patch(Polygon(b.corners(), closed=True, fc="0.35" if b.kind == "wall" else "gold", ec="k", lw=0.5))
    for c in (world.circles if world is not None else ()):
        ax.add_patch(plt.Circle((c.cx, c.cy), c.radius, fc="0.35", ec="k", lw=0.5))
    for ring in (r for p in (world.polygons if world is not None else ()) for r in p.rings()):
        ax.add_patch(Polygon(ring, closed=True, fc="none", ec="0.2", lw=1.0, hatch="//"))
    if len(res.tree_edges):
        segs = res.tree_nodes[np.asarray(res.tree_edges, dtype=int)]
        ax.add_collection(LineCollection(segs, colors="tab:blue", linewidths=0.4, alpha=0.6))
    if len(res.tree_nodes):
        ax.plot(res.tree_nodes[:, 0], res.tree_nodes[:, 1], ".", ms=2, color="tab:blue")
    if len(res.raw_path) and len(res.path) and not np.array_equal(res.raw_path, res.path):
        ax.plot(res.raw_path[:, 0], res.raw_path[:, 1], "--", color="tab:red", lw=1, alpha=0.6)
    if len(res.path):
        ax.plot(res.path[:, 0], res.path[:, 1], "-", color="tab:red", lw=2)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(title or res.summary(), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def list_planners() -> str:
    """Every registered planner: name, capabilities, summary, declared parameters."""
    lines = []
    for m in registry.modules():
        caps = ", ".join(sorted(m.CAPABILITIES))
        lines.append(f"{m.NAME}{' (default)' if m.NAME == registry.DEFAULT else ''} [{caps}]: {m.SUMMARY}")
        for d in m.Params.describe():
            unit = f" {d['unit']}" if d["unit"] else ""
            lines.append(f"    {m.NAME}.{d['name']} = {d['default']}{unit}  {d['range']}  {d['doc']}")
    return "\n".join(lines)


def _param_overrides(items: List[str]) -> dict:
    """``--param a.b=v`` pairs as a nested mapping for PlannerParams.from_dict (values read as YAML)."""
    out: dict = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ParamError(f"--param {item!r} must be KEY=VALUE, e.g. prm.neighbours=6")
        head, dot, tail = key.partition(".")
        parsed = yaml.safe_load(value)
        if dot:
            out.setdefault(head, {})[tail] = parsed
        else:
            out[head] = parsed
    return out


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.list_planners:
        print(list_planners())
        return EXIT_FOUND
    if args.start is None or args.goal is None:
        parser.error("--start X Y and --goal X Y are required")
    try:
        params = load_params(args.params) if args.params or _default_params_exists() else PlannerParams()
        params = PlannerParams.from_dict(_param_overrides(args.param), base=params)
        overrides = dict(algorithm=args.algorithm, sigma=args.sigma, iterations=args.iterations,
                         clearance=args.clearance, extraction=args.extraction, smooth=args.smooth,
                         time_limit=args.time_limit, clock=args.clock, stop_at_first=args.stop_at_first,
                         cost_target=args.cost_target)
        if args.seed is not None:
            overrides["seed"] = args.seed
        if args.region:
            overrides["region"] = list(parse_region(args.region))
        params = params.with_overrides(**overrides)
        world, oset = build_world(args.world, args.obstacles, args.obstacles_file, bounds=args.bounds,
                                  strict=args.strict, warn=lambda m: print(f"plan: warning: {m}", file=sys.stderr))
        if oset.region is not None and params.region is None:
            params = params.with_overrides(region=list(oset.region))
        if args.map:
            grid = load_map(args.map)
            members = [GridChecker(grid, params.clearance, bounds=world.bounds)]
            virtual = world.__class__(boxes=world.virtual, bounds=world.bounds)
            if virtual.boxes:
                members.append(BoxChecker(virtual, params.clearance, bounds=members[0].bounds))
            checker = members[0] if len(members) == 1 else CompositeChecker(members)
            shown = virtual
        else:
            checker = exact_checker(world, params.clearance)
            shown = world
    except PathPlanningError as exc:
        return report("plan", exc)

    res = plan(shown, tuple(args.start), tuple(args.goal), params, checker=checker)
    if args.json:
        print(json.dumps(res.to_dict(tree=args.tree)))
    else:
        print(table_row(res))
        for w in res.warnings:
            print(f"warning: {w}", file=sys.stderr)
        if not res:
            print(f"plan: {res.status.name}: {res.reason}", file=sys.stderr)
    if args.plot:
        try:
            plot(args.plot, res, shown, checker)
        except OSError as exc:
            print(f"plan: error: cannot write plot {args.plot}: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
    if res:
        return EXIT_FOUND
    return EXIT_BAD_INPUT if res.status.is_input_error else EXIT_NO_PATH


def _default_params_exists() -> bool:
    try:
        return os.path.isfile(os.path.join(package_root(), "params", "planner.yaml"))
    except WorldError:
        return False


if __name__ == "__main__":
    sys.exit(main())
