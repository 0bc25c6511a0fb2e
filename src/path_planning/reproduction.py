"""``make reproduce``: every configuration of the thesis's Tables 3.1-3.4, planned ``trials`` times
with the core, written to ``results/REPRODUCTION.md`` beside the thesis's values and the optimal
length at the same clearance. Planning only (no simulator): the tables measure planning. ROS-free.
"""
from __future__ import annotations

import math
import os
import platform
import statistics
import time
from typing import List, Optional

from path_planning.experiments import both_success_rate, load_pruebas, prueba_queries, run_trials, summarize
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


def reproduce(trials: int = 10, out: Optional[str] = None, seed: int = 0, plots: bool = True) -> str:
    pruebas = load_pruebas()
    out = out or os.path.join(package_root(), "results", "REPRODUCTION.md")
    base = load_params()
    smooth = base.with_overrides(smooth=True)
    rows, notes, plot_groups = [], [], {}
    t_start = time.time()
    for c in _configs(pruebas):
        qs = prueba_queries(c["prueba"], c["alg"], **c["kw"])
        raw = run_trials(qs, trials, seed=seed, base=base)
        smo = run_trials(qs, trials, seed=seed, base=smooth)
        both = both_success_rate(raw)
        for q in qs:
            rr = [r for r in raw if r.robot == q.robot]
            sr = [r for r in smo if r.robot == q.robot]
            ok = [r for r in rr if r.success]
            oks = [r for r in sr if r.success]
            med = lambda xs: statistics.median(xs) if xs else float("nan")
            t = _thesis_for(c, q.robot)
            row = {
                "table": c["table"], "config": c["label"], "robot": q.robot.upper(),
                "th_it": t["iterations"] if t else None, "th_nodes": t["nodes"] if t else None,
                "th_len": t["length"] if t else None, "th_time": t["minutes"] if t else None,
                "it": med([r.iterations for r in ok]), "nodes": med([r.nodes for r in ok]),
                "len_raw": med([r.length for r in ok]), "len": med([r.length for r in oks]),
                "time_ms": med([1e3 * r.time_s for r in ok]), "success": len(ok) / len(rr),
                "both": both, "optimal": rr[0].optimal,
            }
            rows.append(row)
            plot_groups.setdefault(c["table"], []).extend(summarize(sr))
    elapsed = time.time() - t_start

    def f(v, d=2):
        return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else (f"{v:.{d}f}" if isinstance(v, float) else str(v))

    header = ("Table", "Config", "Robot", "Thesis it / nodes", "Ours it / nodes (median)", "Thesis length [m]",
              "Ours raw [m]", "Ours smoothed [m]", "Optimal [m]", "Thesis time", "Ours time [ms]", "Success (ours)")
    table_rows = []
    worse = []
    for r in rows:
        table_rows.append([r["table"], r["config"], r["robot"],
                           f"{f(r['th_it'])} / {f(r['th_nodes'])}", f"{f(r['it'], 0)} / {f(r['nodes'], 0)}",
                           f(r["th_len"]), f(r["len_raw"]), f(r["len"]), f(r["optimal"]),
                           f"{f(r['th_time'])} min" if r["th_time"] is not None else "-", f(r["time_ms"], 1),
                           f"{100 * r['success']:.0f}% (both {100 * r['both']:.0f}%)"])
        if r["th_len"] is not None and not (r["len"] <= r["th_len"]):
            worse.append(r)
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
    md += _reading(rows, worse)
    if plots:
        pdir = os.path.join(os.path.dirname(os.path.abspath(out)), "plots")
        for name, sums in plot_groups.items():
            fname = name.split()[0].replace(".", "_")
            by = "sigma" if "RRT" in name and "3.3" in name else ("iterations" if "3.4" in name else "robot")
            p = plot_summaries(sums, os.path.join(pdir, f"table_{fname}.png"), f"Tabla {name}", by=by)
            md.append(f"![Table {name}](plots/{os.path.basename(p)})")
        md.append("")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".part"
    with open(tmp, "w") as fh:
        fh.write("\n".join(md))
    os.replace(tmp, out)
    return out


def _reading(rows, worse) -> List[str]:
    lines = []
    lo = min((r["time_ms"] for r in rows if r["time_ms"] == r["time_ms"]), default=float("nan"))
    hi = max((r["time_ms"] for r in rows if r["time_ms"] == r["time_ms"]), default=float("nan"))
    lines.append(f"- Time: our median planning time per row is {lo:.1f}-{hi:.1f} ms; the thesis's 0.04-8.9 min "
                 "were dominated by drawing (a 10 ms sleep and a full marker re-publish per iteration) and by an "
                 "obstacle list that grew every iteration.")
    if worse:
        lines.append("- Length: rows where our smoothed median is longer than the thesis's: " +
                     ", ".join(f"{r['config']} {r['robot']} ({r['len']:.2f} vs {r['th_len']:.2f} m)" for r in worse) + ".")
    else:
        lines.append("- Length: on every row where the thesis found a path, our smoothed median is no longer "
                     "than the thesis's, and it lies within "
                     f"{max(r['len'] / r['optimal'] for r in rows if r['len'] == r['len']):.3f}x of the optimum.")
    raw_longer = [r for r in rows if r["th_len"] is not None and r["len_raw"] > r["th_len"]]
    if raw_longer:
        lines.append("- Raw (unsmoothed) medians longer than the thesis's single runs: " +
                     ", ".join(f"{r['config']} {r['robot']} ({r['len_raw']:.2f} vs {r['th_len']:.2f} m)" for r in raw_longer) +
                     ". A randomized planner's median against one run; also, the thesis's PRM checked its edges against "
                     "the bare walls (no 0.3 m clearance), which allows shorter paths than any valid one.")
    below = [r for r in rows if r["th_len"] is not None and r["optimal"] == r["optimal"] and r["th_len"] < r["optimal"] - 1e-6]
    if below:
        lines.append("- Thesis lengths below the optimum at 0.3 m clearance (impossible for a valid path, so the "
                     "thesis's path entered the clearance or its start differed): " +
                     ", ".join(f"{r['config']} {r['robot']} ({r['th_len']:.2f} < {r['optimal']:.2f} m)" for r in below) + ".")
    prm = [r for r in rows if r["config"].startswith("PRM") and r["success"] < 1.0]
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
