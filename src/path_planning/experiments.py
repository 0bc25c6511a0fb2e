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
from path_planning.metrics import RunRecord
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


def draw_obstacles(seed: int, k: int = 0) -> List[int]:
    """Prueba 2's three obstacles (digits 1-7, repeats allowed, as the thesis's menu drew them): the
    ``k``-th draw of a menu session started with ``seed`` (numpy, so the same seed repeats them)."""
    return [int(d) for d in np.random.default_rng([seed, k]).integers(1, 8, size=3)]


def run_trials(queries: Sequence[RobotQuery], trials: int, seed: int = 0,
               base: Optional[PlannerParams] = None) -> List[RunRecord]:
    """Plan every query ``trials`` times (seeds ``seed + 1000 * trial + robot index``): planning only,
    as the thesis's tables measure it. Each row carries the optimal length at the same clearance."""
    base = base or load_params()
    rows: List[RunRecord] = []
    for i, q in enumerate(queries):
        world, oset = build_world(obstacles=q.obstacles)
        p0 = q.params(base, seed)
        if oset.region is not None:
            p0 = p0.with_overrides(region=list(oset.region))
        checker = make_checker(world, p0)
        opt = plan(world, q.start, q.goal, p0.with_overrides(algorithm="visibility"), checker=checker)
        for k in range(trials):
            p = p0.with_overrides(seed=seed + 1000 * k + i)
            res = plan(world, q.start, q.goal, p, checker=checker)
            rows.append(RunRecord.planned(res, p, q.robot, q.start, q.goal, trial=k, obstacles=q.obstacles,
                                          optimal_length=opt.length if opt else None))
    return rows


def _stats(values: List[float]) -> dict:
    v = [x for x in values if x is not None and x == x]
    if not v:
        return {"median": float("nan"), "mean": float("nan")}
    return {"median": float(statistics.median(v)), "mean": float(statistics.fmean(v))}


COLUMNS = ("iterations", "nodes", "path_length", "plan_time_s")   # the thesis's table columns of a row


@dataclass
class Summary:
    """Trials of one (robot, algorithm, sigma, budget): success rate, median/mean of every column."""

    robot: str
    algorithm: str
    sigma: Optional[float]
    iterations_budget: int
    trials: int
    success_rate: float
    columns: Dict[str, dict] = field(default_factory=dict)   # COLUMNS -> median, mean (successful rows)
    optimal: float = float("nan")

    def median(self, column: str) -> float:
        return self.columns[column]["median"]


def summarize(rows: Sequence[RunRecord]) -> List[Summary]:
    """Success rate and median/mean of every column, per (robot, algorithm, sigma, budget); lengths
    and times count successful runs only."""
    groups: Dict[tuple, List[RunRecord]] = {}
    for r in rows:
        groups.setdefault((r.robot, r.algorithm, r.sigma, r.iterations_budget), []).append(r)
    out = []
    for (robot, alg, sigma, budget), rs in groups.items():
        ok = [r for r in rs if r.success]
        cols = {c: _stats([float(getattr(r, c)) for r in ok]) for c in COLUMNS}
        optima = [r.optimal_length for r in rs if r.optimal_length is not None and math.isfinite(r.optimal_length)]
        out.append(Summary(robot, alg, sigma, budget, len(rs), len(ok) / len(rs), cols,
                           min(optima) if optima else float("nan")))
    return sorted(out, key=lambda s: (s.algorithm, -(s.sigma or 0), s.robot, s.iterations_budget))


def both_success_rate(rows: Sequence[RunRecord]) -> float:
    """Annex IV's success: both robots found a path in the same trial (same run and trial index)."""
    by_trial: Dict[tuple, List[bool]] = {}
    for r in rows:
        by_trial.setdefault((r.run_id, r.trial), []).append(r.success)
    return float(np.mean([all(v) for v in by_trial.values()])) if by_trial else float("nan")
