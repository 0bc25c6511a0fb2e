"""``pruebas``: the thesis tests' command line, used by menuTesis.sh and ``make reproduce``.

  pruebas launch-args --prueba 2 --algoritmo prm --obstaculos 4,1,7 ...   roslaunch args of one run
  pruebas table results/run.json                                          the run's table (thesis layout)
  pruebas summary results/run-*.json [--plot out.png]                     trials: success, median, mean
  pruebas reproduce [--trials 10] [--out results/REPRODUCTION.md]         Tables 3.1-3.4, ours beside the thesis's

Exit 0 on success, 2 on bad input (the message names the value). ROS-free.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from typing import List, Optional

from path_planning.experiments import (ROBOTS, both_success_rate, load_pruebas, prueba_queries, run_trials,
                                       summarize)
from path_planning.planners import registry
from path_planning.planners.rrt import SIGMA_RANGE
from path_planning.report import plot_summaries, run_table, summary_table

COORD_RANGE = (-6.0, 6.0)


class UsageError(ValueError):
    pass


def _digits(text: Optional[str]) -> List[int]:
    if not text:
        return [4, 1, 7]
    try:
        ds = [int(x) for x in text.replace(" ", ",").split(",") if x]
    except ValueError:
        raise UsageError(f"--obstaculos {text!r}: three digits 1-7 separated by commas, e.g. 4,1,7") from None
    if len(ds) != 3 or any(d < 1 or d > 7 for d in ds):
        raise UsageError(f"--obstaculos {text!r}: three digits 1-7 separated by commas, e.g. 4,1,7")
    return ds


def launch_args(a) -> List[str]:
    """The roslaunch arguments of one run of prueba.launch."""
    if a.prueba not in (1, 2, 3):
        raise UsageError(f"--prueba {a.prueba}: must be 1, 2 or 3")
    sigma, iters, goals = {}, {}, {}
    for r in ROBOTS:
        s = getattr(a, f"sigma_{r}")
        if s is not None:
            if not SIGMA_RANGE[0] <= s <= SIGMA_RANGE[1]:
                raise UsageError(f"--sigma-{r} {s}: sigma must be in [{SIGMA_RANGE[0]}, {SIGMA_RANGE[1]}]")
            sigma[r] = s
        n = getattr(a, f"iteraciones_{r}") or a.iteraciones
        if n is not None:
            if n < 1:
                raise UsageError(f"--iteraciones-{r} {n}: must be a positive integer")
            iters[r] = n
        g = getattr(a, f"meta_{r}")
        if g is not None:
            if not all(COORD_RANGE[0] <= v <= COORD_RANGE[1] for v in g):
                raise UsageError(f"--meta-{r} {g[0]} {g[1]}: coordinates must be in [{COORD_RANGE[0]}, {COORD_RANGE[1]}]")
            goals[r] = g
    qs = prueba_queries(a.prueba, a.algoritmo, _digits(a.obstaculos), sigma, iters, goals)
    out = [f"prueba:={a.prueba}", f"algorithm:={a.algoritmo}", f"seed:={a.seed}"]
    for q in qs:
        out += [f"obstacles_{q.robot}:={q.obstacles}", f"iterations_{q.robot}:={q.iterations}",
                f"{q.robot}_x:={q.start[0]}", f"{q.robot}_y:={q.start[1]}", f"goal_{q.robot}:={q.goal[0]} {q.goal[1]}"]
        if q.sigma is not None:
            out.append(f"sigma_{q.robot}:={q.sigma}")
        if q.algorithm == "prm":
            out.append(f"early_stop_{q.robot}:={str(q.early_stop).lower()}")
    return out


def cmd_table(a) -> int:
    with open(a.file) as f:
        run = json.load(f)
    prueba = int(run.get("meta", {}).get("prueba", 0) or 0)
    thesis = load_pruebas()["thesis_results"].get(prueba)
    print(run_table(run["records"], thesis))
    if run.get("missing"):
        print(f"sin resultado: {', '.join(run['missing'])}" + (" (tiempo agotado)" if run.get("timed_out") else ""))
    return 0 if not run.get("missing") else 1


def cmd_summary(a) -> int:
    rows = []
    both = []
    for path in a.files:
        with open(path) as f:
            run = json.load(f)
        recs = run["records"]
        both.append(len(recs) == len(ROBOTS) and all(r["success"] for r in recs))
        for r in recs:
            rows.append({"robot": r["robot"], "algorithm": r["algorithm"], "sigma": r.get("sigma"),
                         "iterations_budget": r.get("iterations_budget", 0), "success": r["success"],
                         "iterations": r["iterations"], "nodes": r["nodes"], "length": r["path_length"],
                         "time_s": r["plan_time_s"]})
    sums = summarize(rows)
    print(summary_table(sums))
    print(f"Ensayos: {len(both)}; ambos robots con ruta: {sum(both)} ({100 * sum(both) / max(len(both), 1):.0f}%)")
    if a.plot:
        print("grafico:", plot_summaries(sums, a.plot, a.title or "Resultados"))
    return 0


def cmd_reproduce(a) -> int:
    from path_planning.reproduction import reproduce
    path = reproduce(trials=a.trials, out=a.out, seed=a.seed, plots=not a.no_plots)
    print(f"written: {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pruebas", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    la = sub.add_parser("launch-args", help="roslaunch args of one run")
    la.add_argument("--prueba", type=int, required=True)
    la.add_argument("--algoritmo", choices=registry.THESIS, required=True)
    la.add_argument("--obstaculos", help="Prueba 2: three digits 1-7, e.g. 4,1,7")
    la.add_argument("--seed", type=int, default=1)
    la.add_argument("--iteraciones", type=int)
    for r in ROBOTS:
        la.add_argument(f"--iteraciones-{r}", type=int)
        la.add_argument(f"--sigma-{r}", type=float)
        la.add_argument(f"--meta-{r}", type=float, nargs=2, metavar=("X", "Y"))
    t = sub.add_parser("table", help="the table of one run")
    t.add_argument("file")
    s = sub.add_parser("summary", help="summary of several runs")
    s.add_argument("files", nargs="+")
    s.add_argument("--plot")
    s.add_argument("--title")
    r = sub.add_parser("reproduce", help="every configuration of Tables 3.1-3.4")
    r.add_argument("--trials", type=int, default=10)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--out", default=None)
    r.add_argument("--no-plots", action="store_true")
    return p


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)
    try:
        if a.cmd == "launch-args":
            print("\n".join(launch_args(a)))
            return 0
        return {"table": cmd_table, "summary": cmd_summary, "reproduce": cmd_reproduce}[a.cmd](a)
    except (UsageError, ValueError, OSError) as exc:
        print(f"pruebas: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
