"""``pruebas``: the thesis tests' command line. ``menuTesis.sh`` is its thin Spanish front end.

  pruebas run --prueba 2 --algoritmo prm [--obstaculos 4,1,7 | --sorteo K] [--seed 1] [--trials N] ...
                                         one test (both robots) as the menu runs it; prints the table
  pruebas menu-config [run flags]        the menu's ranges and defaults as shell assignments (checks the flags)
  pruebas table results/run.json         a run's table (thesis layout)
  pruebas summary results/*.json [--plot out.png]   trials: success, median, mean
  pruebas reproduce [--trials 10] [--out results/REPRODUCTION.md]   Tables 3.1-3.4, ours beside the thesis's

Exit codes of run, table and summary: 0 every robot found its path (and, in a run, arrived); 1 a
robot found no path or did not arrive; 2 bad input (a flag without its value, a value out of range:
nothing was started); 3 a goal was refused (start or goal inside a wall or out of bounds); 4 a run
ended without a robot's result (it did not start, or timed out); 130 interrupted (Ctrl-C).
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys
from typing import List, Optional, Sequence

from path_planning.errors import PathPlanningError, ResultsError, report
from path_planning.experiments import ROBOTS, draw_obstacles, load_pruebas, prueba_queries, summarize
from path_planning.metrics import RunRecord
from path_planning.planners import registry
from path_planning.planners.result import Status
from path_planning.planners.rrt import SIGMA_RANGE
from path_planning.report import plot_summaries, run_table, summary_table

EXIT_OK, EXIT_FAILED, EXIT_REFUSED, EXIT_NO_RESULT, EXIT_INTERRUPTED = 0, 1, 3, 4, 130
EXIT_CODES = __doc__[__doc__.index("Exit codes"):].strip()


def goal_range(pruebas: Optional[dict] = None) -> tuple:
    """The menu's coordinate range (params/pruebas.yaml ``goal_range``)."""
    lo, hi = (pruebas or load_pruebas())["goal_range"]
    return float(lo), float(hi)


def record_code(rec: RunRecord, driven: bool = True) -> int:
    """Exit code of one robot's row: refused goals and failures are not success."""
    if rec.success and (rec.arrived or not driven):
        return EXIT_OK
    try:
        if Status[rec.status].is_input_error:
            return EXIT_REFUSED
    except KeyError:
        pass
    return EXIT_FAILED


# -- flag types: each value is checked before anything starts ------------------------------------------
def _number(kind, lo=None, hi=None, what="a number"):
    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {what}") from None
        if v != v or (lo is not None and v < lo) or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
        return v
    return parse


def _digits(text: str) -> List[int]:
    try:
        ds = [int(x) for x in text.replace(" ", ",").split(",") if x]
    except ValueError:
        ds = []
    if len(ds) != 3 or any(d < 1 or d > 7 for d in ds):
        raise argparse.ArgumentTypeError(f"{text!r}: three digits 1-7 separated by commas, e.g. 4,1,7")
    return ds


def add_run_flags(p: argparse.ArgumentParser, required: bool) -> None:
    lo, hi = goal_range()
    coord = _number(float, lo, hi, f"a coordinate in [{lo:g}, {hi:g}]")
    p.add_argument("--prueba", type=_number(int, 1, 3, "1, 2 or 3"), required=required)
    p.add_argument("--algoritmo", choices=registry.THESIS, required=required)
    draw = p.add_mutually_exclusive_group()
    draw.add_argument("--obstaculos", type=_digits, help="Prueba 2: three digits 1-7, e.g. 4,1,7 (default: the thesis's 4,1,7)")
    draw.add_argument("--sorteo", type=_number(int, 0, None, "a non-negative integer"), metavar="K",
                      help="Prueba 2: the menu's K-th random draw of three obstacles (numpy, seeded by --seed)")
    p.add_argument("--seed", type=_number(int, 0, None, "a non-negative integer"), default=1,
                   help="base seed; trial k uses seed + 10k (r1: that seed, r2: that seed + 1)")
    p.add_argument("--iteraciones", type=_number(int, 1, None, "a positive integer"), help="both robots' sample budget")
    sig = _number(float, *SIGMA_RANGE, f"a sigma in [{SIGMA_RANGE[0]}, {SIGMA_RANGE[1]}]")
    for r in ROBOTS:
        p.add_argument(f"--iteraciones-{r}", type=_number(int, 1, None, "a positive integer"))
        p.add_argument(f"--sigma-{r}", type=sig)
        p.add_argument(f"--meta-{r}", type=coord, nargs=2, metavar=("X", "Y"))
    p.add_argument("--trials", type=_number(int, 1, None, "a positive integer"), default=1)
    p.add_argument("--plot", action="store_true", help="PNG of the run (or the trials' summary)")
    p.add_argument("--record", action="store_true", help="record a bag of the run")
    p.add_argument("--rviz", action="store_true")
    p.add_argument("--rtf", type=_number(float, 0.0, None, "a real-time factor >= 0"), default=0.0,
                   help="simulator real-time factor (0: as fast as possible)")
    p.add_argument("--results", help="results directory (default: $PATH_PLANNING_RESULTS, else results/)")
    p.add_argument("--dry-run", action="store_true", help="print each trial's roslaunch command; start nothing")


def queries_of(a, pruebas: Optional[dict] = None):
    """Both robots' queries for the parsed run flags ``a``, and the obstacle draw printed for Prueba 2."""
    sigma = {r: getattr(a, f"sigma_{r}") for r in ROBOTS if getattr(a, f"sigma_{r}") is not None}
    iters = {r: getattr(a, f"iteraciones_{r}") or a.iteraciones for r in ROBOTS
             if (getattr(a, f"iteraciones_{r}") or a.iteraciones) is not None}
    goals = {r: tuple(getattr(a, f"meta_{r}")) for r in ROBOTS if getattr(a, f"meta_{r}") is not None}
    drawn = draw_obstacles(a.seed, a.sorteo) if a.sorteo is not None else None
    digits = drawn or a.obstaculos or (pruebas or load_pruebas())["pruebas"][2]["thesis_draw"]
    return prueba_queries(a.prueba, a.algoritmo, digits, sigma, iters, goals, pruebas), drawn


def cmd_menu_config(a) -> int:
    """Shell assignments the menu evaluates once: ranges and defaults from their one place."""
    pruebas = load_pruebas()
    lo, hi = goal_range(pruebas)
    out = {"COORD_MIN": lo, "COORD_MAX": hi, "SIGMA_MIN": SIGMA_RANGE[0], "SIGMA_MAX": SIGMA_RANGE[1]}
    for r in ROBOTS:
        x, y = pruebas["pruebas"][1]["queries"][r]["goal"]
        out[f"GOAL_{r.upper()}"] = f"{x} {y}"
    p3 = pruebas["pruebas"][3]
    out.update(P3_RRT_ITERATIONS=p3["rrt"]["iterations"], P3_RRT_SIGMA=p3["rrt"]["sigma"],
               P3_PRM_ITERATIONS=p3["prm"]["iterations"])
    print("\n".join(f"{k}={shlex.quote(str(v))}" for k, v in out.items()))
    return 0


def _read_run(path: str) -> dict:
    try:
        with open(path) as f:
            run = json.load(f)
    except json.JSONDecodeError as exc:
        raise ResultsError(f"{path}: not a run's JSON ({exc})") from None
    if not isinstance(run, dict) or not isinstance(run.get("records"), list):
        raise ResultsError(f"{path}: not a run's JSON (no 'records' list)")
    run["records"] = [RunRecord.from_dict(r, f"{path} record {i}") for i, r in enumerate(run["records"])]
    return run


def run_code(run: dict) -> int:
    """Exit code of one run's JSON: the worst of its robots (4 when a robot's result is missing)."""
    codes = [record_code(r) for r in run["records"]]
    if run.get("missing"):
        codes.append(EXIT_NO_RESULT)
    return max(codes, default=EXIT_NO_RESULT)


def print_run(run: dict, out=print) -> int:
    """The run's table beside the thesis's rows, then why a robot failed; returns the run's code."""
    prueba = int(run.get("meta", {}).get("prueba", 0) or 0)
    out(run_table(run["records"], load_pruebas()["thesis_results"].get(prueba)))
    for r in run["records"]:
        if record_code(r) == EXIT_REFUSED:
            out(f"  {r.robot} {r.algorithm}: meta ({r.goal_x:.2f}, {r.goal_y:.2f}) rechazada: {r.status}: {r.reason}")
        elif record_code(r) != EXIT_OK:
            out(f"  {r.robot} {r.algorithm}: {r.status}{' (no llego)' if r.success else ''}: {r.reason}")
    if run.get("missing"):
        out(f"sin resultado: {', '.join(run['missing'])}" + (" (tiempo agotado)" if run.get("timed_out") else ""))
    return run_code(run)


def print_summary(runs: Sequence[dict], title: str, plot: Optional[str], table: bool = True, out=print) -> None:
    """Trials: success rate and median (mean) per robot, how often both found a path, the plot."""
    rows = [r for run in runs for r in run["records"]]
    sums = summarize(rows)
    if table:
        out(summary_table(sums))
        both = sum(len(run["records"]) == len(ROBOTS) and all(r.success for r in run["records"]) for run in runs)
        out(f"Ensayos: {len(runs)}; ambos robots con ruta: {both} ({100 * both / max(len(runs), 1):.0f}%)")
    if plot:
        out(f"grafico: {plot_summaries(sums, plot, title)}")


def cmd_table(a) -> int:
    return print_run(_read_run(a.file))


def cmd_summary(a) -> int:
    runs = [_read_run(p) for p in a.files]
    print_summary(runs, a.title or "Resultados", a.plot)
    return max((run_code(r) for r in runs), default=EXIT_OK)


def cmd_run(a) -> int:
    from path_planning.ros.prueba_runner import run_prueba   # ROS (roslaunch, teleports) only here
    return run_prueba(a)


def cmd_reproduce(a) -> int:
    from path_planning.reproduction import reproduce
    print(f"written: {reproduce(trials=a.trials, out=a.out, seed=a.seed, plots=not a.no_plots)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pruebas", description=__doc__.split("\n")[0], epilog=EXIT_CODES,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    run = sub.add_parser("run", help="one test, both robots, as the menu runs it", epilog=EXIT_CODES,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_flags(run, required=True)
    add_run_flags(sub.add_parser("menu-config", help="the menu's ranges and defaults (shell assignments)"),
                  required=False)
    t = sub.add_parser("table", help="the table of one run", epilog=EXIT_CODES,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("file")
    s = sub.add_parser("summary", help="summary of several runs", epilog=EXIT_CODES,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("files", nargs="+")
    s.add_argument("--plot")
    s.add_argument("--title")
    r = sub.add_parser("reproduce", help="every configuration of Tables 3.1-3.4")
    r.add_argument("--trials", type=_number(int, 1, None, "a positive integer"), default=10)
    r.add_argument("--seed", type=_number(int, 0, None, "a non-negative integer"), default=0)
    r.add_argument("--out", default=None)
    r.add_argument("--no-plots", action="store_true")
    return p


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)     # usage errors: argparse prints them and exits 2
    try:
        return {"run": cmd_run, "menu-config": cmd_menu_config, "table": cmd_table, "summary": cmd_summary,
                "reproduce": cmd_reproduce}[a.cmd](a)
    except (PathPlanningError, OSError) as exc:
        return report(f"pruebas {a.cmd}", exc)


if __name__ == "__main__":
    sys.exit(main())
