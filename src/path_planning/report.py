"""Results tables in the thesis's layout, trial summaries, plots like Figures 3.2-3.8, and the
reproduction report (``results/REPRODUCTION.md``). ROS-free.
"""
from __future__ import annotations

import math
import os
from typing import Dict, Iterable, List, Optional, Sequence

from path_planning.experiments import Summary
from path_planning.metrics import RunRecord

HEADER = ("Algoritmo", "Robot", "# Iteraciones", "# Nodos", "Distancia Recorrida [m]", "Tiempo [s]")


def _fmt(v, digits=2) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, bool):
        return "si" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def format_table(header: Sequence[str], rows: Iterable[Sequence]) -> str:
    """A plain-text table with ``|`` separators, columns padded to their widest cell."""
    rows = [[_fmt(c) if not isinstance(c, str) else c for c in r] for r in rows]
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    line = " | ".join(h.ljust(w) for h, w in zip(header, widths))
    sep = "-+-".join("-" * w for w in widths)
    body = [" | ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join([line, sep] + body)


def run_table(records: Sequence[RunRecord], thesis: Optional[Sequence[dict]] = None) -> str:
    """The menu's table after one run: the thesis's columns plus success, arrival and contacts,
    with the thesis's own row below ours when it has one (its time is minutes of wall clock)."""
    header = HEADER + ("Exito", "Llego", "Error meta [m]", "Contactos")
    rows = []
    for r in sorted(records, key=lambda r: (r.algorithm, r.robot)):
        rows.append([r.algorithm.upper(), r.robot.upper(), r.iterations, r.nodes,
                     r.path_length if r.success else None, f"{r.plan_time_s:.3f}",
                     r.success, r.arrived, r.goal_error, r.contacts])
        t = _thesis_row(thesis, r.algorithm, r.robot, r.sigma, r.iterations_budget)
        if t:
            rows.append([f"  tesis", t["robot"].upper(), t["iterations"], t["nodes"], t["length"],
                         f"{t['minutes'] * 60:.1f}", "", "", "", ""])
    return format_table(header, rows)


def _thesis_row(thesis, alg, robot, sigma=None, budget=0):
    for t in thesis or ():
        if t["alg"].lower() != alg.lower() or t["robot"] != robot:
            continue
        if "sigma" in t and sigma is not None and abs(t["sigma"] - float(sigma)) > 1e-9:
            continue
        if alg.lower() == "prm" and "sigma" not in t and budget and t["iterations"] != budget and any(
                x["alg"] == "PRM" and x["robot"] == robot and x["iterations"] == budget for x in thesis):
            continue
        return t
    return None


def summary_table(summaries: Sequence[Summary]) -> str:
    """Trials: success rate and median (mean) of every column."""
    header = ("Algoritmo", "Robot", "sigma", "n", "Exito", "# Iteraciones", "# Nodos",
              "Distancia [m]", "Tiempo [ms]", "Optima [m]")
    rows = []
    for s in summaries:
        c = s.columns

        def mm(k, scale=1.0, d=1):
            return f"{c[k]['median'] * scale:.{d}f} ({c[k]['mean'] * scale:.{d}f})" if c[k]["median"] == c[k]["median"] else "-"
        rows.append([s.algorithm.upper(), s.robot.upper(), _fmt(s.sigma, 1) if s.sigma else "-", s.iterations_budget,
                     f"{100 * s.success_rate:.0f}% of {s.trials}", mm("iterations", d=0), mm("nodes", d=0),
                     mm("path_length", d=2), mm("plan_time_s", 1e3, 1), _fmt(s.optimal)])
    return format_table(header, rows) + "\n(median (mean) over the successful trials)"


def plot_summaries(summaries: Sequence[Summary], path: str, title: str, by: str = "robot") -> str:
    """Bar charts of iterations, nodes, length and time per robot and algorithm (Figures 3.2/3.4),
    or per sigma / per iteration budget (``by='sigma'`` / ``'iterations'``, Figures 3.6/3.8)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = []
    for s in summaries:
        if by == "sigma":
            labels.append(f"{s.robot.upper()} σ={s.sigma}")
        elif by == "iterations":
            labels.append(f"{s.robot.upper()} n={s.iterations_budget}")
        else:
            labels.append(f"{s.algorithm.upper()} {s.robot.upper()}")
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.6))
    for ax, (key, name, scale) in zip(axes, (("iterations", "# Iteraciones", 1), ("nodes", "# Nodos", 1),
                                            ("path_length", "Distancia [m]", 1), ("plan_time_s", "Tiempo [ms]", 1e3))):
        vals = [s.median(key) * scale for s in summaries]
        colors = ["#d62728" if s.robot == "r1" else "#333333" for s in summaries]
        ax.bar(range(len(vals)), [0 if v != v else v for v in vals], color=colors)
        ax.set_xticks(range(len(vals)))
        ax.set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
        ax.set_title(name, fontsize=10)
    fig.suptitle(title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".part"
    fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
    os.replace(tmp, path)    # written whole or not at all
    return path
