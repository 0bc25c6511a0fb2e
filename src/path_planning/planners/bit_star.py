"""BIT*, Batch Informed Trees (Gammell, Srinivasa and Barfoot 2015): batches of samples (uniform until
a solution, then in the informed ellipse of its cost) form an implicit random geometric graph — each
point linked to its k(q) = ⌈rewire_factor·e·(1 + 1/d)·log q⌉ nearest of the q vertices and samples
(OMPL's default k-nearest form, d = 2) — which the
tree searches best-first, like A*: a vertex queue ordered by g(v) + ĥ(v) feeds an edge queue ordered
by g(v) + ĉ(v, x) + ĥ(x) (ĉ, ĥ: straight-line lower bounds), and an edge is collision-checked only
when it is popped and can still improve both its target and the solution (lazy evaluation). A
batch ends when no queued edge can beat the best cost; the next one densifies the graph. Rewiring
an existing vertex updates its subtree's costs, so the goal's cost falls as soon as any of its
ancestors improves. Invalid edges are remembered and never checked twice.
"""
from __future__ import annotations

import heapq
import math
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..paramspec import ParamSet, param
from .informed_rrt_star import ellipse_sampler
from .problem import Problem
from .search import SearchGraph
from .termination import Termination

NAME = "bit_star"
SUMMARY = "BIT* (Gammell et al. 2015): batches of informed samples searched best-first with lazy edge checks"
CAPABILITIES = frozenset({"anytime"})
ITERATIONS = 20000


@dataclass(frozen=True)
class Params(ParamSet):
    """BIT*."""

    PREFIX = NAME
    batch: int = param(200, "free samples per batch", "", 1, 10 ** 6, integer=True)
    rewire_factor: float = param(1.1, "neighbour count over the theoretical k(q) = e(1+1/d)log q", "", 0.2, 10.0)


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Point 0 is the start (the root), point 1 the goal; ``iterations`` counts free samples."""
    start, goal = problem.start, problem.goal
    cap = min(stop.iterations, 200000) + 2
    xy = np.empty((cap, 2))
    xy[0], xy[1] = start, goal
    g = np.full(cap, math.inf)                 # cost-to-come in the tree (inf: a sample)
    g[0] = 0.0
    parent = np.full(cap, -1, dtype=np.int64)
    children = defaultdict(list)
    n = 2
    invalid = set()                            # (u, v) pairs found in collision
    informed = ellipse_sampler(problem, rng)
    c_best = math.inf
    qv, qe = [], []
    kd, k_near = None, 1
    old = expanded = None
    edge_free = problem.edge_free
    stats = {"batches": 0, "edge_checks": 0, "samples_drawn": 0}

    def h(i):
        return math.hypot(xy[i, 0] - goal[0], xy[i, 1] - goal[1])

    def new_batch():
        nonlocal n, kd, k_near, old, expanded, qv, done
        done = n - 2                           # samples of the batches searched to the end
        want = min(p.batch, cap - n, stop.iterations - (n - 2))
        if want > 0:
            drawn = informed(c_best, 4 * want) if math.isfinite(c_best) else problem.sample(rng, 4 * want)
            stats["samples_drawn"] += len(drawn)
            new = drawn[problem.checker.points_free(drawn)][:want]
            xy[n:n + len(new)] = new
            n += len(new)
        stats["batches"] += 1
        kd = cKDTree(xy[:n])
        k_near = min(n, max(1, math.ceil(p.rewire_factor * math.e * 1.5 * math.log(n))) + 1)
        old = np.isfinite(g[:n]).copy()
        expanded = np.zeros(n, dtype=bool)
        qv = [(g[v] + h(v), v) for v in np.flatnonzero(old).tolist() if g[v] + h(v) < c_best]
        heapq.heapify(qv)
        return want > 0

    def expand(v):
        expanded[v] = True
        _, near = kd.query(xy[v], k=k_near)
        near = np.atleast_1d(near)
        near = near[near != v]
        if not len(near):
            return
        c_hat = np.hypot(*(xy[near] - xy[v]).T)
        h_near = np.hypot(*(xy[near] - goal).T)
        g_hat_v = math.hypot(xy[v, 0] - start[0], xy[v, 1] - start[1])
        key = g[v] + c_hat + h_near
        useful = (g_hat_v + c_hat + h_near < c_best) & (g[v] + c_hat < g[near])
        if old[v]:                              # an old vertex only reaches new samples
            useful &= ~np.isfinite(g[near])
        useful &= parent[near] != v
        for x, k in zip(near[useful].tolist(), key[useful].tolist()):
            heapq.heappush(qe, (k, v, x))

    def reparent(x, v, cost):
        if parent[x] >= 0:
            children[parent[x]].remove(x)
        parent[x] = v
        children[v].append(x)
        delta = cost - g[x] if math.isfinite(g[x]) else None
        if delta is None:
            g[x] = cost
            return
        stack = [x]
        while stack:                            # the subtree gets cheaper by the same amount
            u = stack.pop()
            g[u] += delta
            stack.extend(children[u])

    best_path, done = None, 0
    more = new_batch()
    while not stop.exhausted(done):
        if not qe and not qv:
            if not more and math.isfinite(c_best):
                stop.why = stop.why or f"{n - 2} samples (the sample budget)"
                break
            more = new_batch()
            if not more and not math.isfinite(c_best):
                stop.why = stop.why or f"{n - 2} samples (the sample budget)"
                break
            continue
        while qv and (not qe or qv[0][0] <= qe[0][0]):
            _, v = heapq.heappop(qv)
            if not expanded[v]:
                expand(v)
        if not qe:
            continue
        k, v, x = heapq.heappop(qe)
        if g[v] + h(x) + math.hypot(*(xy[x] - xy[v])) >= c_best:
            qe.clear()
            qv.clear()                           # nothing queued can beat the solution: next batch
            continue
        c = math.hypot(*(xy[x] - xy[v]))
        if g[v] + c >= g[x] or (v, x) in invalid:
            continue
        stats["edge_checks"] += 1
        if not edge_free(xy[v], xy[x]):
            invalid.add((v, x))
            invalid.add((x, v))
            continue
        new_vertex = not math.isfinite(g[x])
        reparent(x, v, g[v] + c)
        if new_vertex:
            heapq.heappush(qv, (g[x] + h(x), x))
        if math.isfinite(g[1]) and g[1] < c_best - 1e-9:
            c_best = float(g[1])
            idx = [1]
            while parent[idx[-1]] >= 0:
                idx.append(int(parent[idx[-1]]))
            best_path = xy[idx[::-1]].copy()
            stop.improved(c_best)
            if stop.satisfied(c_best):
                break
    verts = np.flatnonzero(np.isfinite(g[:n]))
    kids = verts[parent[verts] >= 0]
    edges = np.column_stack([parent[kids], kids]).astype(int) if len(kids) else np.zeros((0, 2), int)
    stats["vertices"] = int(len(verts))
    reason = "" if best_path is not None else (f"the tree did not reach the goal within {stop.why or 'the budget'} "
                                               f"({len(verts)} vertices, {n - 2} samples)")
    graph = SearchGraph(xy[:n].copy(), edges, n - 2, len(verts) - 1, 0, 1 if best_path is not None else None,
                        reason=reason, path=best_path)
    graph.stats = stats
    return graph
