"""Planners: RRT and PRM as the thesis describes them, and the visibility-graph optimal reference.

``plan(world, start, goal, params, checker=None) -> PlanResult`` is the one entry point: it validates
the query (statuses, not exceptions, for planning outcomes), runs the coarse feasibility test, seeds a
numpy Generator, runs the planner, extracts (A* or the thesis's greedy walk), optionally smooths, and
times the whole call. ROS-free.
"""
from __future__ import annotations

import time
from collections import OrderedDict
from typing import Optional, Sequence

import numpy as np

from ..collision import BoxChecker, CollisionChecker, exact_checker
from ..params import PlannerParams
from . import prm, rrt, visibility
from .problem import Problem
from .result import PlanResult, Status, path_length
from .search import SearchGraph, extract_astar, extract_thesis
from .smoothing import shortcut

__all__ = ["plan", "make_checker", "PlanResult", "Status", "Problem", "PlannerParams", "path_length"]

SOLVERS = {"rrt": rrt.solve, "prm": prm.solve, "visibility": visibility.solve}


_CHECKERS: "OrderedDict[tuple, tuple]" = OrderedDict()   # (id(world), clearance) -> (world, checker)


def make_checker(world, params: Optional[PlannerParams] = None, clearance: Optional[float] = None) -> CollisionChecker:
    """The exact checker of a box world at the parameters' clearance (the last few are cached)."""
    c = float(clearance if clearance is not None else (params or PlannerParams()).clearance)
    key = (id(world), c)
    hit = _CHECKERS.get(key)
    if hit is not None and hit[0] is world:
        _CHECKERS.move_to_end(key)
        return hit[1]
    checker = exact_checker(world, c)
    _CHECKERS[key] = (world, checker)   # holding the world keeps its id unique while cached
    while len(_CHECKERS) > 4:
        _CHECKERS.popitem(last=False)
    return checker


def plan(world, start: Sequence[float], goal: Sequence[float], params: Optional[PlannerParams] = None,
         checker: Optional[CollisionChecker] = None) -> PlanResult:
    """Plan from ``start`` to ``goal`` (x, y in metres).

    ``world`` is a :class:`~path_planning.world.World` (ignored when ``checker`` is given; pass a
    :class:`~path_planning.collision.GridChecker` for a map). Build the checker once per world and
    pass it in to amortise its construction. Misuse (wrong types) raises; every planning outcome,
    a start inside a wall included, is a status in the result.
    """
    params = params or PlannerParams()
    if not isinstance(params, PlannerParams):
        raise TypeError(f"params must be a PlannerParams, not {type(params).__name__}")
    t0, c0 = time.perf_counter(), time.process_time()
    if checker is None:
        if world is None:
            raise ValueError("plan() needs a world or a checker")
        checker = make_checker(world, params)
    elif abs(checker.clearance - params.clearance) > 1e-12:
        checker = checker.with_clearance(params.clearance)
    seed = params.seed if params.seed is not None else int(np.random.SeedSequence().entropy % (2 ** 63))
    rng = np.random.default_rng(seed)
    calls0 = checker.calls
    res = PlanResult(status=Status.NO_PATH, algorithm=params.algorithm, seed=seed)

    def done(status: Status, reason: str = "") -> PlanResult:
        res.status, res.reason = status, reason
        res.checks = checker.calls - calls0
        res.time_s = time.perf_counter() - t0
        res.stats["cpu_s"] = time.process_time() - c0
        return res

    try:
        problem = Problem(checker, np.asarray(start, float), np.asarray(goal, float), region=params.region)
    except ValueError as exc:
        return done(Status.INVALID_PARAMS, f"start/goal must be two numbers each ({exc})")
    status, reason = problem.validate()
    res.warnings = list(problem.warnings)
    if not status:
        return done(status, reason)
    if params.algorithm == "visibility" and not isinstance(checker, BoxChecker):
        return done(Status.INVALID_PARAMS, "the visibility planner needs a box world, not an occupancy grid")
    if params.precheck:
        why = problem.disconnected()
        if why:
            return done(Status.NO_PATH, why)

    graph: SearchGraph = SOLVERS[params.algorithm](problem, params, rng)
    res.iterations, res.nodes = graph.iterations, graph.kept
    res.tree_nodes, res.tree_edges = graph.nodes, graph.edges.reshape(-1, 2).astype(int)
    res.stats.update(graph.stats)
    if params.extraction == "thesis" and params.algorithm != "visibility":
        radius = params.rrt.goal_radius if params.algorithm == "rrt" else max(params.prm.goal_radius, 1.5)
        path, why = extract_thesis(graph, problem, radius)
    else:
        path, why = extract_astar(graph)
    if path is None:
        return done(Status.NO_PATH, why)
    res.raw_path = path
    res.raw_length = path_length(path)
    res.stats["solve_s"] = time.perf_counter() - t0          # time to the first (raw) path
    res.stats["solve_cpu_s"] = time.process_time() - c0
    if params.smooth and params.algorithm != "visibility":
        path = shortcut(path, problem, rng, params.smooth_iterations)
    res.path = path
    res.length = path_length(path)
    return done(Status.SUCCESS)
