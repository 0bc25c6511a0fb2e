"""The thesis's three tests as data: who starts where, goes where, among which obstacles, with which
parameters; and planning trials over seeds with the core (no ROS, no driving). ROS-free.

``params/pruebas.yaml`` holds the tests and the thesis's results (Tables 3.1-3.4).
"""
from __future__ import annotations

import math
import os
import statistics
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from path_planning.errors import ParamError
from path_planning.params import PlannerParams, load_params
from path_planning.planners import make_checker, plan, registry
from path_planning.world import build_world, package_root
from path_planning.yamlfile import read_mapping

ROBOTS = ("r1", "r2")


def load_pruebas(path: Optional[str] = None) -> dict:
    return read_mapping(path or os.path.join(package_root(), "params", "pruebas.yaml"), ParamError, "tests file")


@dataclass
class RobotQuery:
    """One robot's part of a test."""

    robot: str
    start: tuple
    goal: tuple
    obstacles: str
    algorithm: str
    sigma: Optional[float] = None
    iterations: int = 1000
    early_stop: bool = True      # PRM's 1 m stopping rule; the thesis's Prueba 3 ran without it

    def params(self, base: PlannerParams, seed: int) -> PlannerParams:
        kw = {"algorithm": self.algorithm, "iterations": self.iterations, "seed": seed}
        if self.sigma is not None:
            kw["sigma"] = self.sigma
        if self.algorithm == "prm":
            kw["early_stop"] = self.early_stop
        return base.with_overrides(**kw)


def prueba_queries(prueba: int, algorithm: str, draw: Sequence[int] = (4, 1, 7),
                   sigma: Optional[Dict[str, float]] = None, iterations: Optional[Dict[str, int]] = None,
                   goals: Optional[Dict[str, Sequence[float]]] = None, pruebas: Optional[dict] = None) -> List[RobotQuery]:
    """Both robots' queries for Prueba 1, 2 or 3 with ``algorithm`` (rrt | prm).

    ``draw``: Prueba 2's three menu digits; ``sigma``/``iterations``/``goals``: per-robot overrides
    (Prueba 3's menu asks them per robot; Prueba 1's asks the goals)."""
    if algorithm not in registry.THESIS:
        raise ParamError(f"algorithm {algorithm!r} must be {' or '.join(registry.THESIS)} (the thesis's planners)")
    pruebas = pruebas or load_pruebas()
    if prueba not in pruebas["pruebas"]:
        raise ParamError(f"prueba {prueba!r} must be 1, 2 or 3")
    t = pruebas["pruebas"][prueba]
    out = []
    for r in ROBOTS:
        q = t["queries"][r]
        if prueba == 2:
            obstacles = "prueba2:" + ",".join(str(int(d)) for d in draw)
        elif prueba == 3 and algorithm == "prm":
            obstacles = t["obstacles_prm"][r]
        else:
            obstacles = t["obstacles"]
        defaults = t[algorithm]
        s = (sigma or {}).get(r, defaults.get("sigma")) if algorithm == "rrt" else None
        n = int((iterations or {}).get(r, defaults["iterations"]))
        goal = tuple((goals or {}).get(r, q["goal"]))
        out.append(RobotQuery(r, tuple(q["start"]), goal, obstacles, algorithm, s, n,
                              bool(defaults.get("early_stop", True))))
    return out


@dataclass
class TrialRow:
    trial: int
    robot: str
    algorithm: str
    sigma: Optional[float]
    iterations_budget: int
    seed: int
    success: bool
    status: str
    iterations: int
    nodes: int
    length: float
    time_s: float
    optimal: float = float("nan")
    reason: str = ""


def run_trials(queries: Sequence[RobotQuery], trials: int, seed: int = 0,
               base: Optional[PlannerParams] = None) -> List[TrialRow]:
    """Plan every query ``trials`` times (seeds ``seed + 1000 * trial + robot index``): planning only,
    as the thesis's tables measure it. Each row carries the optimal length at the same clearance."""
    base = base or load_params()
    rows: List[TrialRow] = []
    for i, q in enumerate(queries):
        world, oset = build_world(obstacles=q.obstacles)
        p0 = q.params(base, seed)
        if oset.region is not None:
            p0 = p0.with_overrides(region=list(oset.region))
        checker = make_checker(world, p0)
        opt = plan(world, q.start, q.goal, p0.with_overrides(algorithm="visibility"), checker=checker)
        optimal = opt.length if opt else float("nan")
        for k in range(trials):
            s = seed + 1000 * k + i
            res = plan(world, q.start, q.goal, p0.with_overrides(seed=s), checker=checker)
            rows.append(TrialRow(k, q.robot, q.algorithm, q.sigma, q.iterations, s, bool(res), res.status.name,
                                 res.iterations, res.nodes, res.length if res else float("nan"), res.time_s,
                                 optimal, res.reason))
    return rows


def _stats(values: List[float]) -> dict:
    v = [x for x in values if x == x]
    if not v:
        return {"median": float("nan"), "mean": float("nan")}
    return {"median": float(statistics.median(v)), "mean": float(statistics.fmean(v))}


@dataclass
class Summary:
    robot: str
    algorithm: str
    sigma: Optional[float]
    iterations_budget: int
    trials: int
    success_rate: float
    columns: Dict[str, dict] = field(default_factory=dict)   # iterations/nodes/length/time_s -> median, mean
    optimal: float = float("nan")


def summarize(rows: Sequence) -> List[Summary]:
    """Success rate and median/mean of every column, per (robot, algorithm, sigma, budget).

    Rows are TrialRows or dicts with the same keys; lengths and times count successful runs only."""
    groups: Dict[tuple, list] = {}
    for r in rows:
        d = r if isinstance(r, dict) else r.__dict__
        key = (d["robot"], d["algorithm"], d.get("sigma"), int(d.get("iterations_budget", 0)))
        groups.setdefault(key, []).append(d)
    out = []
    for (robot, alg, sigma, budget), ds in groups.items():
        ok = [d for d in ds if d["success"]]
        cols = {c: _stats([float(d[c]) for d in ok]) for c in ("iterations", "nodes", "length", "time_s")}
        optima = [float(d["optimal"]) for d in ds if d.get("optimal") is not None and math.isfinite(float(d["optimal"]))]
        out.append(Summary(robot, alg, sigma, budget, len(ds), len(ok) / len(ds), cols,
                           min(optima) if optima else float("nan")))
    return sorted(out, key=lambda s: (s.algorithm, -(s.sigma or 0), s.robot, s.iterations_budget))


def both_success_rate(rows: Sequence[TrialRow]) -> float:
    """Annex IV's success: both robots found a path in the same trial."""
    by_trial: Dict[int, List[bool]] = {}
    for r in rows:
        by_trial.setdefault(r.trial, []).append(r.success)
    return float(np.mean([all(v) for v in by_trial.values()])) if by_trial else float("nan")
