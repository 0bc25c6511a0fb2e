"""Rapidly-exploring Random Tree, as the thesis describes it (§1.4.4, §2.3.1; LaValle 1998).

Each iteration draws x_rand uniformly in the sampling region — or, with probability ``goal_bias``,
takes the goal — finds the nearest tree node x_near, steps ``sigma`` metres from it toward the target
to x_new, and keeps x_new when the segment is free at the clearance. When x_new is within
``goal_radius`` of the goal and that segment is free too, the goal is linked and the search stops.
Iterations are samples drawn; nodes are the nodes kept (Tables 3.1-3.3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..paramspec import ParamSet, param
from .problem import NearestIndex, Problem
from .search import SearchGraph
from .termination import Termination

NAME = "rrt"
SUMMARY = "the thesis's RRT (LaValle 1998): one tree, fixed step, goal bias"
CAPABILITIES = frozenset({"thesis", "thesis_walk"})
ITERATIONS = 1000  # the thesis's n
SIGMA_RANGE = (0.1, 0.9)


@dataclass(frozen=True)
class Params(ParamSet):
    """RRT (thesis §2.3.1)."""

    PREFIX = NAME
    sigma: float = param(0.8, "step length from x_near toward the sample", "m", *SIGMA_RANGE,
                         fix=" (the thesis's range; pass e.g. --sigma 0.7)")
    goal_bias: float = param(0.1, "probability of steering toward the goal", "", 0.0, 1.0, fix=" (a probability)")
    goal_radius: float = param(1.5, "a new node this close to the goal with a free segment links it", "m",
                               0.0, 12.0, lo_open=True, fix=" (metres, > 0)")
    walk_radius: float = param(1.5, "search radius of the thesis's greedy walk (extraction: thesis)", "m",
                               0.0, 12.0, lo_open=True, fix=" (metres, > 0)")


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Grow the tree; node 0 is the start, the goal (when linked) is the last node."""
    n_iter = stop.iterations
    timed = stop.time_limit is not None
    start, goal = problem.start, problem.goal
    gx, gy = float(goal[0]), float(goal[1])
    sigma, radius = p.sigma, p.goal_radius
    # draw everything up front: one seed gives one tree, whatever the checker does
    bias = rng.random(n_iter) < p.goal_bias
    samples = problem.sample(rng, n_iter)
    samples[bias] = goal
    index = NearestIndex(capacity=min(n_iter, 4096) + 2, targets=samples)
    index.add(start)
    edges = []
    sx, sy = samples[:, 0].tolist(), samples[:, 1].tolist()
    edge_free = problem.edge_free

    if math.hypot(start[0] - gx, start[1] - gy) <= radius and edge_free(start, goal):
        g = index.add(goal)
        return SearchGraph(index.points, np.array([[0, g]]), 0, 0, 0, g)

    xs, ys = [float(start[0])], [float(start[1])]   # node coordinates as Python floats (fast access)
    for it in range(1, n_iter + 1):
        if timed and stop.exhausted(it - 1):
            n_iter = it - 1
            break
        tx, ty = sx[it - 1], sy[it - 1]
        near = index.nearest_target(it - 1)
        nx, ny = xs[near], ys[near]
        vx, vy = tx - nx, ty - ny
        dist = math.hypot(vx, vy)
        if dist == 0.0:
            continue
        new = (nx + sigma * vx / dist, ny + sigma * vy / dist)
        if not edge_free((nx, ny), new):
            continue
        k = index.add(new)
        xs.append(new[0])
        ys.append(new[1])
        edges.append((near, k))
        if math.hypot(new[0] - gx, new[1] - gy) <= radius and edge_free(new, goal):
            g = index.add(goal)
            edges.append((k, g))
            return SearchGraph(index.points, np.array(edges), it, index.n - 2, 0, g)
    if not stop.why:
        stop.exhausted(n_iter)
    return SearchGraph(index.points, np.array(edges, dtype=int).reshape(-1, 2), n_iter, index.n - 1, 0, None,
                       reason=f"the tree did not reach the goal within {stop.why} "
                              f"({index.n - 1} nodes, sigma {sigma} m)")
