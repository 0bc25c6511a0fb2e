"""RRT* (Karaman and Frazzoli 2011): RRT that chooses each new node's cheapest parent among its
neighbours within r(n) = min(gamma·sqrt(log n / n), sigma) and rewires those neighbours through the new
node when that is shorter (costs of the rewired subtrees are updated). Asymptotically optimal; an
anytime planner: it runs until the termination condition and records every improvement of the best
start→goal cost. Neighbour distances are one vectorized call; edges are checked only where they
would be used (cheapest parent first, rewiring only where it pays).

:func:`grow` is shared with :mod:`.informed_rrt_star`, which only changes where samples are drawn once a
solution exists (and refines the incumbent path).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from ..paramspec import ParamSet, param
from .problem import NearestIndex, Problem
from .search import SearchGraph
from .termination import Termination

NAME = "rrt_star"
SUMMARY = "RRT* (Karaman and Frazzoli 2011): choose-parent and rewiring; anytime, asymptotically optimal"
CAPABILITIES = frozenset({"anytime"})
ITERATIONS = 3000
_CHUNK = 256


@dataclass(frozen=True)
class Params(ParamSet):
    """RRT*."""

    PREFIX = NAME
    sigma: float = param(1.5, "longest step toward a sample (OMPL's range); also caps the rewiring radius", "m",
                         0.0, 20.0, lo_open=True, fix=" (metres, > 0)")
    goal_bias: float = param(0.05, "probability of steering toward the goal", "", 0.0, 1.0, fix=" (a probability)")
    rewire_factor: float = param(1.1, "rewiring radius over the theoretical minimum gamma*", "", 1.0, 10.0)


class Tree:
    """Arrays of node coordinates, parents and cost-to-come, grown in place."""

    def __init__(self, root: np.ndarray, capacity: int):
        self.xy = np.empty((capacity + 2, 2))
        self.parent = np.full(capacity + 2, -1, dtype=np.int64)
        self.cost = np.zeros(capacity + 2)
        self.children = [[]]
        self.xy[0] = root
        self.n = 1
        self.index = NearestIndex(capacity=1024)
        self.index.add(root)

    def add(self, p, parent: int, cost: float) -> int:
        k = self.n
        self.xy[k] = p
        self.parent[k] = parent
        self.cost[k] = cost
        self.children.append([])
        self.children[parent].append(k)
        self.index.add(p)
        self.n += 1
        return k

    def reparent(self, k: int, new_parent: int, new_cost: float) -> None:
        self.children[self.parent[k]].remove(k)
        self.parent[k] = new_parent
        self.children[new_parent].append(k)
        delta = new_cost - self.cost[k]
        stack = [k]
        while stack:                           # the whole subtree gets cheaper by the same amount
            u = stack.pop()
            self.cost[u] += delta
            stack.extend(self.children[u])

    def path_to(self, k: int) -> np.ndarray:
        idx = [k]
        while self.parent[idx[-1]] >= 0:
            idx.append(int(self.parent[idx[-1]]))
        return self.xy[idx[::-1]].copy()


def grow(problem: Problem, p, rng: np.random.Generator, stop: Termination,
         informed_sample: Optional[Callable[[float, int], np.ndarray]] = None,
         refine: Optional[Callable[[np.ndarray], np.ndarray]] = None) -> SearchGraph:
    """The RRT* loop. ``informed_sample(c_best, n)`` (when given) draws the samples once a solution of
    cost c_best exists; ``refine(path)`` (when given) improves each new incumbent path."""
    start, goal = problem.start, problem.goal
    gx, gy = float(goal[0]), float(goal[1])
    x0, x1, y0, y1 = problem.region
    gamma = p.rewire_factor * 2.0 * math.sqrt(1.5 * (x1 - x0) * (y1 - y0) / math.pi)
    sigma = p.sigma
    cap = stop.iterations
    tree = Tree(start, min(cap, 200000))
    goal_links = []            # tree nodes with a free segment to the goal
    goal_d = []
    best, best_path = math.inf, None
    samples, k_s = None, _CHUNK
    informed, k_i, c_drawn = None, _CHUNK, math.inf
    it = 0

    def incumbent():
        if not goal_links:
            return math.inf, -1
        links = np.asarray(goal_links)
        c = tree.cost[links] + np.asarray(goal_d)
        j = int(np.argmin(c))
        return float(c[j]), int(links[j])

    if problem.edge_free(start, goal):
        goal_links.append(0)
        goal_d.append(float(np.hypot(*(goal - start))))
    while not stop.exhausted(it) and tree.n < len(tree.xy):
        c_tree, via = incumbent()
        if c_tree < best - 1e-9:
            best, best_path = c_tree, np.vstack([tree.path_to(via), goal])
            if refine is not None:
                best_path = refine(best_path)
                best = min(best, float(np.hypot(*np.diff(best_path, axis=0).T).sum()))
            stop.improved(best)
        if stop.satisfied(best):
            break
        it += 1
        if informed_sample is not None and math.isfinite(best):
            if k_i >= _CHUNK or c_drawn != best:     # a new incumbent shrinks the ellipse: redraw
                informed, k_i, c_drawn = informed_sample(best, _CHUNK), 0, best
            q = informed[k_i]
            k_i += 1
        else:
            if k_s >= _CHUNK:
                samples, bias, k_s = problem.sample(rng, _CHUNK), rng.random(_CHUNK) < p.goal_bias, 0
            q = goal if bias[k_s] else samples[k_s]
            k_s += 1
        near = tree.index.nearest(q)
        nxy = tree.xy[near]
        d = math.hypot(q[0] - nxy[0], q[1] - nxy[1])
        if d == 0.0:
            continue
        new = nxy + (q - nxy) * min(1.0, sigma / d)
        n = tree.n
        r = min(gamma * math.sqrt(math.log(n + 1) / (n + 1)), sigma)
        dist = np.hypot(tree.xy[:n, 0] - new[0], tree.xy[:n, 1] - new[1])
        nb = np.flatnonzero(dist <= r)
        if near not in nb:
            nb = np.append(nb, near)
        cand = tree.cost[nb] + dist[nb]
        order = np.argsort(cand)
        nb, cand = nb[order].tolist(), cand[order].tolist()
        edge_free = problem.edge_free
        j = next((i for i, u in enumerate(nb) if edge_free(tree.xy[u], new)), None)   # cheapest free parent
        if j is None:
            continue
        k = tree.add(new, nb[j], cand[j])
        # rewire: neighbours reached more cheaply through the new node (checked only where it pays)
        ck = cand[j]
        for u in nb:
            c_new = ck + float(dist[u])
            if c_new < tree.cost[u] - 1e-12 and u != nb[j] and edge_free(new, tree.xy[u]):
                tree.reparent(u, k, c_new)
        dg = math.hypot(gx - new[0], gy - new[1])
        if dg <= sigma and problem.edge_free(new, goal):
            goal_links.append(k)
            goal_d.append(dg)
    c_tree, via = incumbent()
    if c_tree < best - 1e-9:
        best, best_path = c_tree, np.vstack([tree.path_to(via), goal])
        stop.improved(best)
    nodes = tree.xy[:tree.n]
    edges = np.column_stack([tree.parent[1:tree.n], np.arange(1, tree.n)]) if tree.n > 1 else np.zeros((0, 2), int)
    if best_path is None:
        return SearchGraph(nodes, edges, it, tree.n - 1, 0, None,
                           reason=f"the tree did not reach the goal within {stop.why} ({tree.n - 1} nodes)")
    g = SearchGraph(nodes, edges, it, tree.n - 1, 0, None, path=best_path)
    g.stats["best_cost"] = best
    return g


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """RRT* from the start; the best path found when the termination condition holds."""
    return grow(problem, p, rng, stop)
