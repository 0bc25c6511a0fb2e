"""Planners: the thesis's RRT and PRM, the registry's other planners, and the visibility-graph
optimal reference (:mod:`.registry` lists them).

``plan(world, start, goal, params, checker=None) -> PlanResult`` is the one entry point: it validates
the query (statuses, not exceptions, for planning outcomes), runs the coarse feasibility test (a
disconnected query is INFEASIBLE), seeds a numpy Generator, runs the chosen planner under the
parameters' termination condition, extracts (A* or the thesis's greedy walk), optionally smooths, and
times the whole call. ROS-free.
"""
from __future__ import annotations

import time
from typing import Optional, Sequence

import numpy as np

from ..collision import BoxChecker, CollisionChecker, exact_checker
from ..params import PlannerParams
from . import registry
from .problem import Problem
from .result import PlanResult, Status, path_length
from .search import SearchGraph, extract_astar, extract_thesis
from .seeds import derive_seed
from .smoothing import shortcut

__all__ = ["plan", "make_checker", "PlanResult", "Status", "Problem", "PlannerParams", "path_length",
           "derive_seed", "registry"]


def make_checker(world, params: Optional[PlannerParams] = None, clearance: Optional[float] = None) -> CollisionChecker:
    """The exact checker of a box world at the parameters' clearance. Its owner holds it and passes it
    to every :func:`plan` call (building it is the expensive part)."""
    c = float(clearance if clearance is not None else (params or PlannerParams()).clearance)
    return exact_checker(world, c)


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
    spec = registry.module(params.algorithm)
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
    res = PlanResult(status=Status.BUDGET_EXHAUSTED, algorithm=params.algorithm, seed=seed)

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
    if "box_only" in spec.CAPABILITIES and not isinstance(checker, BoxChecker):
        return done(Status.INVALID_PARAMS, f"the {spec.NAME} planner needs a box world, not an occupancy grid")
    if params.precheck:
        why = problem.disconnected()
        if why:
            return done(Status.INFEASIBLE, why)

    stop = params.termination()
    graph: SearchGraph = spec.solve(problem, params.planner, rng, stop)
    res.iterations, res.nodes = graph.iterations, graph.kept
    res.tree_nodes, res.tree_edges = graph.nodes, graph.edges.reshape(-1, 2).astype(int)
    res.stats.update(graph.stats)
    res.stats["stopped_by"] = stop.why
    if stop.history:   # seconds since this call began (on the termination's clock), best cost
        offset = stop.t0 - (c0 if stop.clock_name == "cpu" else t0)
        res.stats["cost_history"] = [(round(t + offset, 6), round(c, 6)) for t, c in stop.history]
    if params.extraction == "thesis":
        path, why = extract_thesis(graph, problem, params.planner.walk_radius)
        failed = Status.EXTRACTION_FAILED if graph.goal is not None else Status.BUDGET_EXHAUSTED
    else:
        path, why = extract_astar(graph)
        failed = Status.INFEASIBLE if "complete" in spec.CAPABILITIES else Status.BUDGET_EXHAUSTED
    if path is None:
        return done(failed, why)
    res.raw_path = path
    res.raw_length = path_length(path)
    res.stats["solve_s"] = time.perf_counter() - t0          # time to the (raw) path
    res.stats["solve_cpu_s"] = time.process_time() - c0
    if params.smooth and "optimal" not in spec.CAPABILITIES:
        path = shortcut(path, problem, rng, params.smooth_iterations)
    res.path = path
    res.length = path_length(path)
    return done(Status.SUCCESS)
