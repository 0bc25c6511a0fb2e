"""RRT-Connect (Kuffner and LaValle 2000): two trees, one rooted at the start and one at the goal.

Each iteration draws a uniform sample, EXTENDs the tree whose turn it is one step (at most ``sigma``
metres) toward it, and then CONNECTs the other tree toward the new node: steps of ``sigma`` along the
straight line from its nearest node, until it gets there or a step is blocked.
When the connection reaches the new node the trees meet and the search ends; the trees then swap
roles. The path is start tree → joining edge → goal tree. Not optimal (smooth it); fast to a first
solution, and the registry's default planner with a large iteration budget.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..paramspec import ParamSet, param
from .problem import NearestIndex, Problem
from .search import SearchGraph
from .termination import Termination

NAME = "rrt_connect"
SUMMARY = "RRT-Connect (Kuffner and LaValle 2000): two trees grown toward each other; fast first solution"
CAPABILITIES = frozenset()
ITERATIONS = 20000  # cheap per iteration; a budget that finds narrow corridors
_CHUNK = 256


@dataclass(frozen=True)
class Params(ParamSet):
    """RRT-Connect."""

    PREFIX = NAME
    sigma: float = param(1.5, "longest step of an extension (OMPL's range)", "m", 0.0, 20.0, lo_open=True,
                         fix=" (metres, > 0)")


class _Tree:
    """Nodes (Python floats for fast access), parents, and a nearest-neighbour index."""

    def __init__(self, root: np.ndarray):
        self.index = NearestIndex(capacity=1024)
        self.index.add(root)
        self.x, self.y = [float(root[0])], [float(root[1])]
        self.parent = [-1]

    def add(self, x: float, y: float, parent: int) -> int:
        self.index.add((x, y))
        self.x.append(x)
        self.y.append(y)
        self.parent.append(parent)
        return len(self.x) - 1

    def __len__(self):
        return len(self.x)


def _connect(tree: _Tree, problem: Problem, qx: float, qy: float, sigma: float) -> tuple:
    """Grow ``tree`` from its nearest node toward (qx, qy) in ``sigma`` steps until it gets there or a
    step is blocked; (reached, last node). When it reaches the point, the point itself is not added:
    the last node's segment to it is free."""
    last = tree.index.nearest((qx, qy))
    ax, ay = tree.x[last], tree.y[last]
    d = math.hypot(qx - ax, qy - ay)
    k = max(1, math.ceil(d / sigma - 1e-9))
    edge_free = problem.edge_free
    for i in range(1, k + 1):
        t = i / k
        bx, by = ax + t * (qx - ax), ay + t * (qy - ay)
        if not edge_free((tree.x[last], tree.y[last]), (bx, by)):
            return False, last
        if i == k:
            return True, last
        last = tree.add(bx, by, last)
    return True, last


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Node 0 is the start; the goal is the goal tree's root (after the start tree's nodes)."""
    start, goal = problem.start, problem.goal
    a, b = _Tree(start), _Tree(goal)
    trees = [a, b]
    sigma = p.sigma
    joined = None      # (start-tree node, goal-tree node) of the joining edge
    if problem.edge_free(start, goal):
        joined = (0, 0)
    it = 0
    samples = np.zeros((0, 2))
    while joined is None and not stop.exhausted(it):
        if it % _CHUNK == 0:
            samples = problem.sample(rng, _CHUNK).tolist()
        qx, qy = samples[it % _CHUNK]
        it += 1
        grow, other = trees[0], trees[1]
        near = grow.index.nearest((qx, qy))
        nx, ny = grow.x[near], grow.y[near]
        d = math.hypot(qx - nx, qy - ny)
        if d == 0.0:
            continue
        if d > sigma:
            qx, qy = nx + sigma * (qx - nx) / d, ny + sigma * (qy - ny) / d
        if problem.edge_free((nx, ny), (qx, qy)):
            new = grow.add(qx, qy, near)
            reached, last = _connect(other, problem, qx, qy, sigma)
            if reached:
                joined = (new, last) if grow is a else (last, new)
        trees.reverse()
    return _graph(a, b, joined, it, stop)


def _graph(a: _Tree, b: _Tree, joined, iterations: int, stop: Termination) -> SearchGraph:
    """Both trees as one graph (goal tree offset by len(a)), plus the joining edge when they met."""
    nodes = np.column_stack([a.x + b.x, a.y + b.y])
    off = len(a)
    edges = [(i, pa) for i, pa in enumerate(a.parent) if pa >= 0]
    edges += [(off + i, off + pb) for i, pb in enumerate(b.parent) if pb >= 0]
    if joined is not None:
        edges.append((joined[0], off + joined[1]))
    edges = np.array(edges, dtype=int).reshape(-1, 2)
    kept = len(nodes) - 2
    if joined is None:
        return SearchGraph(nodes, edges, iterations, kept, 0, None,
                           reason=f"the trees did not meet within {stop.why} ({kept} nodes)")
    return SearchGraph(nodes, edges, iterations, kept, 0, off)
