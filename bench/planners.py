#!/usr/bin/python3
"""Planner benchmark: the registry's planners against OMPL's on the thesis's queries (the default part),
and the thesis's RRT/PRM rows (``--thesis``).

Comparison (Planner Arena style): for every query — the thesis's six, and the stock TurtleBot3
worlds' when shared/testdata/turtlebot3 is present (skipped, and said, when not) — 50 seeds of our
rrt_connect, lazy_prm (time to first solution, CPU) and, on the maze and turtlebot3_world, of the
anytime rrt_star, informed_rrt_star, prm_star, bit_star, aps (best cost at 30 and 100 ms of CPU time,
from each run's recorded cost history), against OMPL's RRTConnect, RRTstar, InformedRRTstar, PRMstar and BITstar
behind the same validity checker and motion validator (one solve per CPU-time budget, a
PlannerTerminationCondition on process time; PRMstar on its own wall-time solve(t), its roadmap thread
cannot call Python). OMPL 2.0.1's Python wheel has no LazyPRM nor AnytimePathShortening, so lazy_prm
and aps run alone. Every path is re-checked by the independent
audit. Writes ``bench/results/planners.md``, ``planners_anytime.md`` and ``cost_vs_time.png`` (with
``--anytime-tb3``: ``planners_anytime_tb3.md``, ``cost_vs_time_tb3.png``).

Thesis rows (``--thesis``):

For each (query, planner): success rate, median and p90 planning time, median iterations and nodes,
median path length and length/optimal (raw and shortcut-smoothed), and the count of invalid paths
according to the independent dense audit (path_planning.audit, not the planners' checker). OMPL's
RRT, RRTConnect and PRM (``pip install ompl==2.0.1`` in the bench environment) run in the same
process with the same validity (our exact checker behind OMPL's state validity checker and motion
validator, the way-out rule included) and the ratio our/OMPL median time is printed. Also: time
against iterations on a query with no path (feasibility precheck off), and the peak RSS of a
``plan`` process.

Usage: bench/planners.py [--seeds 50] [--quick] [--no-ompl] [--thesis] [--part first|anytime|both]
                         [--anytime-maze | --anytime-tb3] [--jobs N]
"""
from __future__ import annotations

import argparse
import math
import os
import resource
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "src"))

from path_planning.audit import audit_path  # noqa: E402
from path_planning.collision import exact_checker  # noqa: E402
from path_planning.params import PlannerParams  # noqa: E402
from path_planning.planners import plan  # noqa: E402
from path_planning.planners.problem import Problem  # noqa: E402
from path_planning.world import build_world, load_world  # noqa: E402

WORLD = os.path.join(ROOT, "worlds", "mundo.world")
OBST = os.path.join(ROOT, "params", "obstacles.yaml")

# (name, obstacle set for RRT, obstacle set for PRM, start, goal) — shared/reference queries
QUERIES = [
    ("prueba1/r1", "prueba1", "prueba1", (3.0, -2.0), (-2.5, -0.5)),
    ("prueba1/r2", "prueba1", "prueba1", (2.0, 3.0), (-0.5, -4.0)),
    ("prueba2/r1", "prueba2:4,1,7", "prueba2:4,1,7", (0.0, -1.5), (5.0, -4.5)),
    ("prueba2/r2", "prueba2:4,1,7", "prueba2:4,1,7", (-5.0, -1.0), (-3.0, 4.5)),
    ("prueba3/r1", "prueba3", "prueba3_prm_r1", (1.0, -2.0), (-1.0, 4.5)),
    ("prueba3/r2", "prueba3", "prueba3_prm_r2", (5.5, -1.5), (-3.0, -3.5)),
]
MAZE = ("prueba3/r1", "prueba3/r2")


def tb3_dir():
    """The stock TurtleBot3 worlds (shared/testdata/turtlebot3), or None when absent."""
    for d in (os.environ.get("PATH_PLANNING_SHARED"), "/work/shared", os.path.join(ROOT, "..", "shared")):
        if d and os.path.isdir(os.path.join(d, "testdata", "turtlebot3", "worlds")):
            return os.path.join(d, "testdata", "turtlebot3")
    return None


# The stock TurtleBot3 worlds (pillars and hexagon meshes; the house's rooms), when shared/ is present.
TB3_QUERIES = [
    ("tb3_world/a", "tb3:turtlebot3_world", None, (-2.0, 0.0), (2.0, 0.0)),       # across the pillars
    ("tb3_world/b", "tb3:turtlebot3_world", None, (-0.5, -1.9), (0.5, 1.9)),
    ("tb3_house/a", "tb3:turtlebot3_house", None, (-6.5, -3.0), (6.3, -4.5)),     # room to room
    ("tb3_house/b", "tb3:turtlebot3_house", None, (-3.0, -2.0), (1.2, 2.5)),
]
TB3_ANYTIME = ("tb3_world/a", "tb3_world/b")
ANYTIME_QUERIES = MAZE + TB3_ANYTIME   # --anytime-maze, --anytime-tb3: one of the two


class Env:
    """A world and its checker, built once (checker construction is reported, not timed per run).
    ``oset``: an obstacle set of the thesis's world, or ``tb3:<name>`` for a stock TurtleBot3 world."""

    def __init__(self, oset: str):
        t = time.perf_counter()
        if oset.startswith("tb3:"):
            tb3 = tb3_dir()
            os.environ.setdefault("GAZEBO_MODEL_PATH", os.path.join(tb3, "models"))
            self.world = load_world(os.path.join(tb3, "worlds", oset[4:] + ".world"), warn=lambda m: None)
            self.oset, self.region = None, None
        else:
            self.world, self.oset = build_world(WORLD, oset, OBST)
            self.region = self.oset.region
        self.checker = exact_checker(self.world, 0.3)
        self.build_s = time.perf_counter() - t


_ENVS = {}


def env(oset: str) -> Env:
    if oset not in _ENVS:
        _ENVS[oset] = Env(oset)
    return _ENVS[oset]


def pct(v, q):
    return float(np.percentile(v, q)) if len(v) else float("nan")


def med(v):
    return float(np.median(v)) if len(v) else float("nan")


def run_ours(label, e: Env, start, goal, params: PlannerParams, seeds, optimal):
    times, lengths, smooth_l, its, nodes, invalid, ok = [], [], [], [], [], 0, 0
    for s in seeds:
        p = params.with_overrides(seed=s)
        r = plan(e.world, start, goal, p, checker=e.checker)
        if not r:
            continue
        ok += 1
        times.append(r.stats["solve_cpu_s"])  # to the first path, smoothing excluded
        its.append(r.iterations)
        nodes.append(r.nodes)
        lengths.append(r.raw_length)
        smooth_l.append(r.length)
        for path in (r.raw_path, r.path):
            good, _ = audit_path(path, e.world.shapes, 0.3, e.world.bounds)
            invalid += 0 if good else 1
    return dict(label=label, n=len(seeds), ok=ok, t_med=med(times), t_p90=pct(times, 90), it=med(its),
                nodes=med(nodes), L=med(lengths), L_opt=med(lengths) / optimal if optimal else float("nan"),
                Ls=med(smooth_l) if params.smooth else float("nan"),
                Ls_opt=med(smooth_l) / optimal if optimal and params.smooth else float("nan"), invalid=invalid)


# --- OMPL ------------------------------------------------------------------------------------------

def ompl_modules():
    try:
        from ompl import base as ob, geometric as og, util as ou
        ou.setLogLevel(ou.LOG_NONE)
        ob.RNG = ou.RNG
        return ob, og
    except Exception as exc:  # ImportError, or a broken wheel
        return None, str(exc)


def ompl_setup(e: Env, start, goal, region=None):
    """OMPL's SpaceInformation over our checker: validity = our point test (start/goal exempt, as the
    way-out rule), motion validator = our exact segment test with the way-out rule."""
    ob, og = ompl_modules()
    problem = Problem(e.checker, start, goal)
    problem.validate()  # sets the way-out flags for endpoints inside the margin
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    x0, x1, y0, y1 = region or e.checker.bounds
    bounds.setLow(0, x0)
    bounds.setHigh(0, x1)
    bounds.setLow(1, y0)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    sx, sy = float(start[0]), float(start[1])
    gx, gy = float(goal[0]), float(goal[1])
    checker = e.checker

    def valid(s):
        x, y = s[0], s[1]
        return checker.point_free(x, y) or (x == sx and y == sy) or (x == gx and y == gy)

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest):
            return problem.edge_free((s1[0], s1[1]), (s2[0], s2[1]))

    si.setStateValidityChecker(valid)
    mv = Motion(si)
    si.setMotionValidator(mv)
    si.setup()
    si._keep = (mv, valid)   # the Python callbacks live as long as si
    return ob, og, space, si


def ompl_solve(ob, og, space, si, name, start, goal, seed, budget):
    """One OMPL solve: (exact solution found, CPU seconds, path points or None)."""
    ob.RNG.setSeed(int(seed) + 1)
    pdef = ob.ProblemDefinition(si)
    a = space.allocState()
    a[0], a[1] = float(start[0]), float(start[1])
    b = space.allocState()
    b[0], b[1] = float(goal[0]), float(goal[1])
    pdef.setStartAndGoalStates(a, b)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = getattr(og, name)(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    c0 = time.process_time()
    if name.startswith("PRM"):   # OMPL's PRMs grow the roadmap in a thread: a Python condition deadlocks (GIL)
        planner.solve(budget)     # wall time
    else:
        planner.solve(ob.PlannerTerminationCondition(lambda: time.process_time() - c0 >= budget))   # CPU, as ours
    dt = time.process_time() - c0
    if not pdef.hasExactSolution():
        return False, dt, None
    path = pdef.getSolutionPath()
    pts = np.array([[path.getState(i)[0], path.getState(i)[1]] for i in range(path.getStateCount())])
    return True, dt, pts


def run_ompl(name, e: Env, start, goal, seeds, optimal, region=None):
    ob, og, space, si = ompl_setup(e, start, goal, region)
    times, lengths, invalid, ok = [], [], 0, 0
    for s in seeds:
        found, dt, pts = ompl_solve(ob, og, space, si, name, start, goal, s, 5.0)
        if not found:
            continue
        ok += 1
        times.append(dt)
        lengths.append(float(np.hypot(*np.diff(pts, axis=0).T).sum()))
        invalid += 0 if audit_path(pts, e.world.shapes, 0.3, e.world.bounds)[0] else 1
    return dict(label=f"ompl {name}", n=len(seeds), ok=ok, t_med=med(times), t_p90=pct(times, 90), it=float("nan"),
                nodes=float("nan"), L=med(lengths), L_opt=med(lengths) / optimal, Ls=float("nan"),
                Ls_opt=float("nan"), invalid=invalid)


# --- report ----------------------------------------------------------------------------------------

def fmt_row(q, r):
    def f(v, spec):
        return format(v, spec) if isinstance(v, (int, float)) and not (isinstance(v, float) and math.isnan(v)) else "-"
    return (f"{q:<11} {r['label']:<18} {r['ok']:>3}/{r['n']:<3} {f(r['t_med'] * 1e3, '8.2f')} {f(r['t_p90'] * 1e3, '8.2f')} "
            f"{f(r['it'], '6.0f')} {f(r['nodes'], '6.0f')} {f(r['L'], '7.2f')} {f(r['L_opt'], '6.3f')} "
            f"{f(r['Ls'], '7.2f')} {f(r['Ls_opt'], '6.3f')} {r['invalid']:>4}")


HEADER = (f"{'query':<11} {'planner':<18} {'ok':>7} {'t50[ms]':>8} {'t90[ms]':>8} {'iter':>6} {'nodes':>6} "
          f"{'L[m]':>7} {'L/opt':>6} {'Ls[m]':>7} {'Ls/opt':>6} {'bad':>4}")


def growth(seeds):
    """Time vs iterations where no path exists: from the big free region to the room that all seven
    Prueba 2 obstacles close (the tree keeps growing in ~106 m² of free space)."""
    e = env("prueba2_all")
    start, goal = (5.0, -4.5), (0.0, -1.5)
    rows = []
    for n in (250, 1000, 4000):
        ts, nodes = [], []
        for s in seeds:
            p = PlannerParams(algorithm="rrt", iterations=n, seed=s, precheck=False).with_overrides(sigma=0.7)
            c0 = time.process_time()
            r = plan(e.world, start, goal, p, checker=e.checker)
            ts.append(time.process_time() - c0)
            assert not r, "the room closed by prueba2_all has no way in"
            nodes.append(r.nodes)
        rows.append((n, med(ts), med(nodes)))
    print("\nRRT time vs iterations, no path exists (prueba2_all, (5, -4.5) -> (0, -1.5), precheck off, sigma 0.7):")
    print(f"{'n':>6} {'t50[ms]':>9} {'nodes':>7} {'t/n[us]':>8} {'(t/t250)/(n log n / 250 log 250)':>34}")
    n0, t0, _ = rows[0]
    for n, t, nd in rows:
        print(f"{n:>6} {t * 1e3:9.2f} {nd:7.0f} {t / n * 1e6:8.2f} {(t / t0) / ((n * math.log(n)) / (n0 * math.log(n0))):34.2f}")
    r = plan(e.world, start, goal, PlannerParams(algorithm="rrt", seed=0).with_overrides(sigma=0.7), checker=e.checker)
    print(f"with the precheck (default): {r.status.name} in {r.time_s * 1e3:.2f} ms — {r.reason}")


def plan_rss():
    """Peak RSS of a `plan` process on the maze (its children's ru_maxrss, KiB on Linux)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "plan"), "--obstacles", "prueba3", "--start", "1", "-2",
           "--goal", "-1", "4.5", "--sigma", "0.7", "--seed", "1", "--smooth"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    print(f"\n`plan` process (maze r1, RRT, smoothed): exit {out.returncode}, peak RSS {max(peak, before) / 1024:.1f} MB")


# --- the registry against OMPL ---------------------------------------------------------------------

FIRST = (("rrt_connect", "RRTConnect"), ("lazy_prm", None))           # time to first solution
ANYTIME = (("rrt_star", "RRTstar"), ("informed_rrt_star", "InformedRRTstar"), ("prm_star", "PRMstar"),
           ("bit_star", "BITstar"), ("aps", None))   # OMPL 2.0.1's wheel has no AnytimePathShortening
BUDGETS = (0.03, 0.1)                                                    # s of CPU time (the acceptance's)


def ours_first(alg, e, start, goal, seeds):
    times, ok, bad = [], 0, 0
    for s in seeds:
        r = plan(e.world, start, goal, PlannerParams(algorithm=alg, seed=s), checker=e.checker)
        if r:
            ok += 1
            times.append(r.stats["solve_cpu_s"])
            bad += 0 if audit_path(r.path, e.world.shapes, 0.3, e.world.bounds)[0] else 1
    return ok, times, bad


def ompl_first(name, e, start, goal, seeds):
    ob, og, space, si = ompl_setup(e, start, goal)
    times, ok, bad = [], 0, 0
    for s in seeds:
        found, dt, pts = ompl_solve(ob, og, space, si, name, start, goal, s, 5.0)
        if found:
            ok += 1
            times.append(dt)
            bad += 0 if audit_path(pts, e.world.shapes, 0.3, e.world.bounds)[0] else 1
    return ok, times, bad


def ours_anytime(alg, e, start, goal, seeds, optimal):
    """Per budget: the cost ratios (inf without a solution yet) from each run's cost history."""
    ratios = {t: [] for t in BUDGETS}
    bad = 0
    for s in seeds:
        r = plan(e.world, start, goal, PlannerParams(algorithm=alg, seed=s, time_limit=max(BUDGETS), clock="cpu",
                                                     iterations=10 ** 6), checker=e.checker)
        hist = r.stats.get("cost_history", [])
        for t in BUDGETS:
            c = min([c for tt, c in hist if tt <= t], default=math.inf)
            ratios[t].append(c / optimal)
        if r:
            bad += 0 if audit_path(r.path, e.world.shapes, 0.3, e.world.bounds)[0] else 1
    return ratios, bad


def ompl_anytime(name, e, start, goal, seeds, optimal):
    ob, og, space, si = ompl_setup(e, start, goal)
    ratios = {t: [] for t in BUDGETS}
    bad = 0
    for s in seeds:
        for t in BUDGETS:
            found, _, pts = ompl_solve(ob, og, space, si, name, start, goal, s, t)
            ratios[t].append(float(np.hypot(*np.diff(pts, axis=0).T).sum()) / optimal if found else math.inf)
            if found:
                bad += 0 if audit_path(pts, e.world.shapes, 0.3, e.world.bounds)[0] else 1
    return ratios, bad


def anytime_rows(query, seeds, have_ompl):
    """The anytime rows of one query (table lines, printed as they come) and its median-cost curves."""
    name, o_rrt, _, start, goal = query
    e = env(o_rrt)
    optimal = plan(e.world, start, goal, PlannerParams(algorithm="visibility"), checker=e.checker).length
    rows, curves = [], {}
    for ours, theirs in ANYTIME:
        for label, fn in ((ours, ours_anytime), (theirs and "ompl " + theirs, ompl_anytime)):
            if label is None or (label.startswith("ompl") and not have_ompl):
                continue
            ratios, bad = fn(label.replace("ompl ", ""), e, start, goal, seeds, optimal)
            meds = [float(np.median(ratios[t])) for t in BUDGETS]
            solved = sum(math.isfinite(v) for v in ratios[max(BUDGETS)])
            curves[(name, label)] = meds
            rows.append(f"| {name} | {label} | " + " | ".join(f"{m:.3f}" for m in meds) +
                        f" | {solved}/{len(seeds)} | {bad} |")
            print(rows[-1], flush=True)
    return rows, curves


def compare(seeds, queries, have_ompl, part="both", anytime_seeds=None, jobs=1, anytime_queries=ANYTIME_QUERIES,
            suffix=""):
    """Print and write the comparison table(s); plot median cost/optimal against time on the maze.
    ``part`` first | anytime | both: time to first solution -> results/planners.md, anytime ->
    results/planners_anytime<suffix>.md (``anytime_seeds`` seeds, default the same; ``jobs`` processes)."""
    head = ["clearance 0.3 m, same checker and motion validator for both; bad = invalid paths by the "
            "independent audit.", ""]
    lines = head + [f"Time to first solution (CPU, ms), {len(seeds)} seeds per row:", "",
                    "| query | planner | success | t50 | t90 | bad |", "|---|---|---|---|---|---|"]
    curves = {}
    for name, o_rrt, _, start, goal in (queries if part in ("first", "both") else ()):
        e = env(o_rrt)
        for ours, theirs in FIRST:
            for label, fn in ((ours, ours_first), (theirs and "ompl " + theirs, ompl_first)):
                if label is None or (label.startswith("ompl") and not have_ompl):
                    continue
                ok, times, bad = fn(label.replace("ompl ", ""), e, start, goal, seeds)
                lines.append(f"| {name} | {label} | {ok}/{len(seeds)} | {med(times) * 1e3:.2f} | "
                             f"{pct(times, 90) * 1e3:.2f} | {bad} |")
                print(lines[-1], flush=True)
                write_table(lines, "planners.md")
    if part == "first":
        return
    seeds = anytime_seeds or seeds
    lines = head + [f"Anytime, {len(seeds)} seeds per row: median cost / visibility optimum at each CPU-time budget (inf: under half the "
              "runs have a solution yet):", "",
              "| query | planner | " + " | ".join(f"{t * 1e3:.0f} ms" for t in BUDGETS) + " | solved@100ms | bad |",
              "|---|---|" + "---|" * len(BUDGETS) + "---|---|"]
    todo = [(q, seeds, have_ompl) for q in queries if q[0] in anytime_queries]
    if jobs > 1:   # one process per query (forked: each measures its own CPU time); rows kept in order
        import multiprocessing
        with multiprocessing.get_context("fork").Pool(min(jobs, len(todo))) as pool:
            done = pool.starmap(anytime_rows, todo)
    else:
        done = [anytime_rows(*t) for t in todo]
    for rows, q_curves in done:
        lines += rows
        curves.update(q_curves)
    write_table(lines, f"planners_anytime{suffix}.md")
    if curves:
        plot_curves(curves, os.path.join(HERE, "results", f"cost_vs_time{suffix}.png"))


def write_table(lines, name):
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", name), "w") as f:
        f.write("# Planner benchmark (bench/planners.py)\n\n" + "\n".join(lines) + "\n")


def plot_curves(curves, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = sorted({q for q, _ in curves}, key=lambda q: (not q.startswith("prueba"), q))
    cols = min(2, len(names))
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6 * cols, 4.5 * rows), squeeze=False)
    for ax in axes.flat[len(names):]:
        ax.axis("off")
    for ax, q in zip(axes.flat, names):
        for (qq, label), meds in sorted(curves.items()):
            if qq == q:
                ys = [m if math.isfinite(m) else np.nan for m in meds]
                ax.plot([t * 1e3 for t in BUDGETS], ys, "o-" if label.startswith("ompl") else "s--", label=label)
        ax.axhline(1.01, color="0.6", lw=0.8, ls=":")
        ax.axhline(1.05, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("CPU time [ms]")
        ax.set_ylabel("median cost / optimum")
        ax.set_xlim(0, max(BUDGETS) * 1e3 * 1.05)
        ax.set_title(f"{q}: cost against time (missing = under half solved)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--quick", action="store_true", help="10 seeds, maze queries only")
    ap.add_argument("--no-ompl", action="store_true")
    ap.add_argument("--thesis", action="store_true", help="the thesis's RRT/PRM rows, growth and RSS instead")
    ap.add_argument("--part", choices=("first", "anytime", "both"), default="both")
    ap.add_argument("--anytime-seeds", type=int, help="seeds of the anytime part (default: --seeds)")
    ap.add_argument("--anytime-maze", action="store_true", help="the anytime part on the maze's queries only")
    ap.add_argument("--anytime-tb3", action="store_true",
                    help="the anytime part on turtlebot3_world only (-> planners_anytime_tb3.md, cost_vs_time_tb3.png)")
    ap.add_argument("--jobs", type=int, default=1, help="processes for the anytime part (one query each)")
    args = ap.parse_args(argv)
    n_seeds = 10 if args.quick else args.seeds
    seeds = list(range(n_seeds))
    queries = [q for q in QUERIES if not args.quick or q[0] in MAZE]
    tb3_queries = [] if args.quick or args.thesis or tb3_dir() is None else TB3_QUERIES
    if tb3_dir() is None:
        print("shared/testdata/turtlebot3 is absent: the TurtleBot3 worlds' queries are skipped")
    ob, og_or_err = ompl_modules()
    have_ompl = ob is not None and not args.no_ompl
    if ob is None and not args.no_ompl:
        print(f"OMPL not importable ({og_or_err}); install it in the bench environment only:\n"
              f"  python3 -m venv --system-site-packages /tmp/benchvenv && /tmp/benchvenv/bin/pip install ompl==2.0.1\n"
              f"  /tmp/benchvenv/bin/python bench/planners.py\n"
              f"Running without the OMPL comparison.\n")
    if not args.thesis:
        compare(seeds, queries + tb3_queries, have_ompl, args.part,
                list(range(args.anytime_seeds)) if args.anytime_seeds else None, args.jobs,
                MAZE if args.anytime_maze else TB3_ANYTIME if args.anytime_tb3 else ANYTIME_QUERIES,
                "_tb3" if args.anytime_tb3 else "")
        sys.stdout.flush()
        if have_ompl:
            os._exit(0)  # skip nanobind's leak report of the OMPL module at interpreter exit
        return
    print(f"{n_seeds} seeds per row; clearance 0.3 m; t = CPU time to the first path, smoothing excluded (process_time: robust "
          f"on a shared machine; OMPL's threads included), checker built once per world; "
          f"bad = invalid paths by the independent dense audit (raw and smoothed)")
    print(HEADER)
    ratios = []
    for name, o_rrt, o_prm, start, goal in queries:
        e_r, e_p = env(o_rrt), env(o_prm)
        opt_r = plan(e_r.world, start, goal, PlannerParams(algorithm="visibility"), checker=e_r.checker)
        opt_p = plan(e_p.world, start, goal, PlannerParams(algorithm="visibility"), checker=e_p.checker)
        print(fmt_row(name, dict(label="visibility (opt)", n=1, ok=int(bool(opt_r)), t_med=opt_r.time_s,
                                 t_p90=opt_r.time_s, it=0, nodes=opt_r.nodes, L=opt_r.length, L_opt=1.0,
                                 Ls=float("nan"), Ls_opt=float("nan"),
                                 invalid=0 if audit_path(opt_r.path, e_r.world.shapes, 0.3, e_r.world.bounds)[0] else 1)))
        base = PlannerParams(smooth=True)
        rows = [
            ("rrt s0.7", e_r, base.with_overrides(algorithm="rrt", sigma=0.7), opt_r.length),
            ("rrt s0.9", e_r, base.with_overrides(algorithm="rrt", sigma=0.9), opt_r.length),
            ("prm (thesis)", e_p, base.with_overrides(algorithm="prm", region=list(e_p.region) if e_p.region else None),
             opt_p.length),
            ("prm expand", e_p, base.with_overrides(algorithm="prm", expand=True,
                                                    region=list(e_p.region) if e_p.region else None), opt_p.length),
            ("rrt thesis-extr", e_r, PlannerParams(algorithm="rrt", extraction="thesis").with_overrides(sigma=0.7),
             opt_r.length),
        ]
        res = {}
        for label, e, p, opt in rows:
            r = run_ours(label, e, start, goal, p, seeds, opt)
            res[label] = r
            print(fmt_row(name, r))
        if have_ompl:
            for pl, e, opt in (("RRT", e_r, opt_r.length), ("RRTConnect", e_r, opt_r.length), ("PRM", e_p, opt_p.length)):
                r = run_ompl(pl, e, start, goal, seeds, opt, region=e.region if pl == "PRM" else None)
                res["ompl " + pl] = r
                print(fmt_row(name, r))
            if name in MAZE:
                ratios.append((name, res["rrt s0.7"]["t_med"] / res["ompl RRT"]["t_med"],
                               res["prm expand"]["t_med"] / res["ompl PRM"]["t_med"],
                               res["prm (thesis)"]["t_med"] / res["ompl PRM"]["t_med"]))
    if ratios:
        print("\nour/OMPL median time to first solution on the maze (<= 1.0: ours is as fast or faster):")
        for name, rr, pe, pt in ratios:
            print(f"  {name}: RRT sigma 0.7 / OMPL RRT = {rr:.2f}; PRM expand / OMPL PRM = {pe:.2f}; "
                  f"PRM thesis-stop (successes only) / OMPL PRM = {pt:.2f}")
    print("\nchecker construction (one-off per world): " +
          ", ".join(f"{k} {v.build_s * 1e3:.0f} ms" for k, v in _ENVS.items()))
    growth(seeds[:10])
    plan_rss()
    sys.stdout.flush()
    if have_ompl:
        os._exit(0)  # skip nanobind's leak report of the OMPL module at interpreter exit


if __name__ == "__main__":
    main()
