"""``make reproduce``: every configuration of the thesis's Tables 3.1-3.4, planned ``trials`` times
with the core, written to ``results/REPRODUCTION.md`` beside the thesis's values and the optimal
length at the same clearance. Planning only (no simulator): the tables measure planning. ROS-free.
"""
from __future__ import annotations

import math
import os
import platform
import time
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

from path_planning.experiments import Summary, both_success_rate, load_pruebas, prueba_queries, run_trials, summarize
from path_planning.metrics import write_text
from path_planning.params import load_params
from path_planning.report import format_table, plot_summaries
from path_planning.world import package_root

RRT_BUDGET_P3 = 5000   # the thesis needed "more than 1000 iterations" for small sigma (σ 0.3: 1107)


def _configs(pruebas) -> List[dict]:
    """(label, prueba, algorithm, queries-kwargs, thesis rows) of every table row."""
    th = pruebas["thesis_results"]
    out = []
    p1, p2, p3 = (pruebas["pruebas"][k] for k in (1, 2, 3))
    out.append({"table": "3.1 Prueba 1", "prueba": 1, "alg": "rrt", "kw": {}, "label": f"RRT σ={p1['rrt']['sigma']}"})
    out.append({"table": "3.1 Prueba 1", "prueba": 1, "alg": "prm", "kw": {}, "label": "PRM"})
    draw = p2["thesis_draw"]
    out.append({"table": "3.2 Prueba 2", "prueba": 2, "alg": "prm", "kw": {"draw": draw}, "label": f"PRM, obstacles {draw}"})
    out.append({"table": "3.2 Prueba 2", "prueba": 2, "alg": "rrt", "kw": {"draw": draw},
                "label": f"RRT σ={p2['rrt']['sigma']}, obstacles {draw}"})
    for s in p3["sweep_rrt_sigma"]:
        out.append({"table": "3.3 Prueba 3 RRT", "prueba": 3, "alg": "rrt",
                    "kw": {"sigma": {"r1": s, "r2": s}, "iterations": {"r1": RRT_BUDGET_P3, "r2": RRT_BUDGET_P3}},
                    "label": f"RRT σ={s}", "sigma": s})
    n1, n2 = p3["sweep_prm_iterations"]["r1"], p3["sweep_prm_iterations"]["r2"]
    for a, b in zip(n1, n2):
        out.append({"table": "3.4 Prueba 3 PRM", "prueba": 3, "alg": "prm",
                    "kw": {"iterations": {"r1": a, "r2": b}}, "label": f"PRM n={a}/{b}", "n": {"r1": a, "r2": b}})
    for c in out:
        c["thesis"] = th[c["prueba"]]
    return out


def _thesis_for(c, robot):
    for t in c["thesis"]:
        if t["alg"].lower() != c["alg"] or t["robot"] != robot:
            continue
        if "sigma" in c and abs(t.get("sigma", -1) - c["sigma"]) > 1e-9:
            continue
        if "n" in c and t["iterations"] != c["n"][robot]:
            continue
        return t
    return None


@dataclass
class Comparison:
    """One line of the report: a configuration's trials for one robot, raw and smoothed, beside the
    thesis's row (iterations, nodes, length, minutes; None when the thesis has none)."""

    table: str
    config: str
    robot: str
    thesis: Optional[dict]
    raw: Summary
    smoothed: Summary
    both: float                # both robots found a path in the same trial (raw)

    @property
    def length(self) -> float:
        return self.smoothed.median("path_length")

    @property
    def raw_length(self) -> float:
        return self.raw.median("path_length")

    @property
    def time_ms(self) -> float:
        return 1e3 * self.raw.median("plan_time_s")

    @property
    def thesis_length(self) -> Optional[float]:
        return self.thesis["length"] if self.thesis else None


def measure(trials: int, seed: int = 0) -> Tuple[List[Comparison], Dict[str, List[Summary]]]:
    """Every configuration planned ``trials`` times, raw and smoothed; the comparisons and the
    smoothed summaries per table (for the plots)."""
    pruebas = load_pruebas()
    base = load_params()
    smooth = base.with_overrides(smooth=True)
    lines, plot_groups = [], {}
    for c in _configs(pruebas):
        qs = prueba_queries(c["prueba"], c["alg"], **c["kw"])
        raw = run_trials(qs, trials, seed=seed, base=base)
        smo = run_trials(qs, trials, seed=seed, base=smooth)
        both = both_success_rate(raw)
        for q in qs:
            (sraw,) = summarize([r for r in raw if r.robot == q.robot])
            (ssmo,) = summarize([r for r in smo if r.robot == q.robot])
            lines.append(Comparison(c["table"], c["label"], q.robot.upper(), _thesis_for(c, q.robot), sraw, ssmo, both))
            plot_groups.setdefault(c["table"], []).append(ssmo)
    return lines, plot_groups


def reproduce(trials: int = 10, out: Optional[str] = None, seed: int = 0, plots: bool = True) -> str:
    """Measure, then write the report (and its plots) to ``out``; returns its path."""
    out = out or os.path.join(package_root(), "results", "REPRODUCTION.md")
    t_start = time.time()
    lines, plot_groups = measure(trials, seed)
    md = _markdown(lines, trials, seed, time.time() - t_start)
    if plots:
        md += _plots(plot_groups, os.path.join(os.path.dirname(os.path.abspath(out)), "plots"))
    write_text(out, "\n".join(md))
    return out


def _f(v, d=2) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else (f"{v:.{d}f}" if isinstance(v, float) else str(v))


def _markdown(lines: List[Comparison], trials: int, seed: int, elapsed: float) -> List[str]:
    header = ("Table", "Config", "Robot", "Thesis it / nodes", "Ours it / nodes (median)", "Thesis length [m]",
              "Ours raw [m]", "Ours smoothed [m]", "Optimal [m]", "Thesis time", "Ours time [ms]", "Success (ours)")
    table_rows = []
    for r in lines:
        t = r.thesis or {}
        table_rows.append([r.table, r.config, r.robot,
                           f"{_f(t.get('iterations'))} / {_f(t.get('nodes'))}",
                           f"{_f(r.raw.median('iterations'), 0)} / {_f(r.raw.median('nodes'), 0)}",
                           _f(r.thesis_length), _f(r.raw_length), _f(r.length), _f(r.raw.optimal),
                           f"{_f(t['minutes'])} min" if t else "-", _f(r.time_ms, 1),
                           f"{100 * r.raw.success_rate:.0f}% (both {100 * r.both:.0f}%)"])
    worse = [r for r in lines if r.thesis_length is not None and not (r.length <= r.thesis_length)]
    md = ["# Reproduction of the thesis's Tables 3.1-3.4", "",
          f"Generated by `make reproduce` ({trials} trials per row, seeds {seed}+1000·k, {platform.node()}, "
          f"{elapsed:.0f} s). Planning only, with the package's core; the thesis's times are minutes of wall "
          "clock while every node was drawn in Rviz, ours are milliseconds of planning (wall clock, raw path, "
          "no smoothing).", "",
          "Columns: *raw* is the path the planner extracts (A* over the tree/roadmap, the thesis's own "
          "recommendation); *smoothed* adds the shortcut smoother (never leaves free space); *optimal* is "
          "the visibility-graph shortest path at the same 0.3 m clearance. Success: the share of trials in "
          "which this robot found a path (both: both robots in the same trial, Annex IV's success).", "",
          "```", format_table(header, table_rows), "```", ""]
    md += ["## Reading", ""]
    md += _reading(lines, worse)
    return md


def _plots(plot_groups: Dict[str, List[Summary]], pdir: str) -> List[str]:
    md = []
    for name, sums in plot_groups.items():
        fname = name.split()[0].replace(".", "_")
        by = "sigma" if "RRT" in name and "3.3" in name else ("iterations" if "3.4" in name else "robot")
        p = plot_summaries(sums, os.path.join(pdir, f"table_{fname}.png"), f"Tabla {name}", by=by)
        md.append(f"![Table {name}](plots/{os.path.basename(p)})")
    return md + [""]


def _reading(rows: List[Comparison], worse: List[Comparison]) -> List[str]:
    lines = []
    lo = min((r.time_ms for r in rows if r.time_ms == r.time_ms), default=float("nan"))
    hi = max((r.time_ms for r in rows if r.time_ms == r.time_ms), default=float("nan"))
    lines.append(f"- Time: our median planning time per row is {lo:.1f}-{hi:.1f} ms; the thesis's 0.04-8.9 min "
                 "were dominated by drawing (a 10 ms sleep and a full marker re-publish per iteration) and by an "
                 "obstacle list that grew every iteration.")
    if worse:
        lines.append("- Length: rows where our smoothed median is longer than the thesis's: " +
                     ", ".join(f"{r.config} {r.robot} ({r.length:.2f} vs {r.thesis_length:.2f} m)" for r in worse) + ".")
    else:
        lines.append("- Length: on every row where the thesis found a path, our smoothed median is no longer "
                     "than the thesis's, and it lies within "
                     f"{max(r.length / r.raw.optimal for r in rows if r.length == r.length):.3f}x of the optimum.")
    raw_longer = [r for r in rows if r.thesis_length is not None and r.raw_length > r.thesis_length]
    if raw_longer:
        lines.append("- Raw (unsmoothed) medians longer than the thesis's single runs: " +
                     ", ".join(f"{r.config} {r.robot} ({r.raw_length:.2f} vs {r.thesis_length:.2f} m)" for r in raw_longer) +
                     ". A randomized planner's median against one run; also, the thesis's PRM checked its edges against "
                     "the bare walls (no 0.3 m clearance), which allows shorter paths than any valid one.")
    below = [r for r in rows if r.thesis_length is not None and r.raw.optimal == r.raw.optimal
             and r.thesis_length < r.raw.optimal - 1e-6]
    if below:
        lines.append("- Thesis lengths below the optimum at 0.3 m clearance (impossible for a valid path, so the "
                     "thesis's path entered the clearance or its start differed): " +
                     ", ".join(f"{r.config} {r.robot} ({r.thesis_length:.2f} < {r.raw.optimal:.2f} m)" for r in below) + ".")
    prm = [r for r in rows if r.config.startswith("PRM") and r.raw.success_rate < 1.0]
    if prm:
        lines.append("- PRM success below 100% in Pruebas 1-2 is the thesis's own stopping rule (stop sampling once a "
                     "sample lands within 1 m of the goal after 40 samples): the roadmap then often does not yet "
                     "connect start and goal. In Prueba 3 (Table 3.4) there is no early stop, as in the thesis's "
                     "code (its tests 41/42): all n samples are drawn, the goal is the n-th node (iterations = nodes "
                     "= n), and 50-150 nodes in the maze often leave start and goal in different components. The "
                     "planner node retries with the next seed (retries:=2); these rows count the first attempt "
                     "only, as the thesis did.")
    lines.append("- Iterations and nodes: RRT counts samples drawn and nodes kept, as the thesis; medians differ "
                 "from the thesis's single runs by the spread of a randomized planner (see the success column).")
    return lines
