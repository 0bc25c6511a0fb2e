"""Anytime path shortening over an informed PRM* (cf. OMPL's AnytimePathShortening and its
PathSimplifier): a roadmap grown in batches — uniform samples until start and goal connect, then
samples in the informed ellipse of the best cost (Gammell et al. 2014), the only states that can
still shorten the path — each new node linked to its k(n) = ⌈k_factor·e·(1 + 1/d)·log n⌉ nearest
neighbours (the PRM* rate, d = 2; every new edge checked once, in one vectorized call per batch).
After each batch the roadmap's shortest path (Dijkstra) is shortened when it changed (optionally random
and greedy shortcuts first): :func:`tighten` pulls its vertices toward the straight line between their
neighbours, subdividing so that the path wraps the inflated corners' arcs, as a taut string would.
Every move goes through the problem's motion validator, so the path stays valid. Shortening is
interleaved with sampling — a few passes per batch on the new path, a few on the incumbent until it
stops shortening — so the roadmap keeps growing, and a route around other obstacles (another
homotopy class) replaces the incumbent when its shortened length is lower.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from ..paramspec import ParamSet, param
from .informed_rrt_star import ellipse_sampler
from .problem import Problem
from .result import path_length
from .search import SearchGraph
from .smoothing import shortcut
from .termination import Termination

NAME = "aps"
SUMMARY = "anytime path shortening: informed PRM* batches; the roadmap path and the incumbent pulled taut"
CAPABILITIES = frozenset({"anytime", "roadmap"})
ITERATIONS = 20000
_FRACTIONS = (1.0, 0.5, 0.25, 0.125)   # of the way to the neighbours' midpoint, largest valid first


@dataclass(frozen=True)
class Params(ParamSet):
    """Anytime path shortening."""

    PREFIX = NAME
    batch: int = param(150, "free samples per batch (the roadmap grows by as many again, up to max_batch)", "",
                       2, 10 ** 6, integer=True)
    max_batch: int = param(400, "largest batch: bounds one batch's time so the budget is kept", "", 2, 10 ** 6,
                           integer=True)
    k_factor: float = param(0.6, "neighbour count over the PRM* rate e(1+1/d)log n", "", 0.1, 10.0)
    shortcuts: int = param(0, "random shortcut attempts on each new roadmap path before tighten (0: none; "
                           "tighten's own vertex drops shortcut locally, and cheaper)", "", 0, 10 ** 5, integer=True)
    passes: int = param(4, "subdivide-and-pull passes per batch on a new roadmap path and on the incumbent", "",
                        0, 10 ** 4, integer=True)
    min_segment: float = param(0.02, "segments shorter than this are not subdivided", "m", 0.0, 10.0,
                               lo_open=True, fix=" (metres, > 0)")


def tighten(path: np.ndarray, problem: Problem, passes: int, min_segment: float, stop: Termination,
            iteration: int, report=None, tol: float = 1e-4) -> np.ndarray:
    """Shorten a valid path by passes of: subdivide the segments longer than ``min_segment``, move
    every interior vertex (odd ones, then even ones, their neighbours fixed) toward its neighbours'
    midpoint by the largest fraction that keeps both edges valid, drop the vertices whose neighbours
    see each other. Each move shortens the path (its length is convex in a vertex, least on the chord),
    so the length never increases; it stops when a pass gains under ``tol`` m or the budget ends.
    ``report(path)``, when given, sees the path after every pass (the anytime record)."""
    p = np.asarray(path, dtype=float)
    edges_free = problem.edges_free
    fr = np.asarray(_FRACTIONS)[:, None, None]
    for _ in range(passes):
        if len(p) <= 2 or stop.exhausted(iteration):
            break
        before = path_length(p)
        seg = np.hypot(*np.diff(p, axis=0).T)
        mids = (p[:-1] + p[1:]) / 2.0
        keep = seg > min_segment
        out = np.empty((len(p) + int(keep.sum()), 2))
        pos = np.arange(len(p)) + np.concatenate([[0], np.cumsum(keep)])
        out[pos] = p
        out[pos[:-1][keep] + 1] = mids[keep]
        p = out
        for parity in (1, 2):
            idx = np.arange(parity, len(p) - 1, 2)
            idx = idx[np.hypot(*((p[idx - 1] + p[idx + 1]) / 2.0 - p[idx]).T) > 1e-9]   # already straight
            if not len(idx):
                continue
            cand = p[idx] + fr * ((p[idx - 1] + p[idx + 1]) / 2.0 - p[idx])     # (fractions, vertices, 2)
            prev, nxt = np.broadcast_to(p[idx - 1], cand.shape), np.broadcast_to(p[idx + 1], cand.shape)
            m = cand.shape[0] * cand.shape[1]
            ok = edges_free(np.concatenate([prev.reshape(m, 2), cand.reshape(m, 2)]),
                            np.concatenate([cand.reshape(m, 2), nxt.reshape(m, 2)]))
            ok = (ok[:m] & ok[m:]).reshape(cand.shape[:2])                       # all fractions in one call
            moved = ok.any(axis=0)
            first = ok.argmax(axis=0)                                            # the largest valid one
            p[idx[moved]] = cand[first[moved], np.flatnonzero(moved)]
        for parity in (1, 2):
            idx = np.arange(parity, len(p) - 1, 2)
            if len(idx):
                drop = idx[edges_free(p[idx - 1], p[idx + 1])]
                p = np.delete(p, drop, axis=0)
        if report is not None:
            report(p)
        if before - path_length(p) < tol:
            break
    return p


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Node 0 is the start, node 1 the goal; ``iterations`` counts free samples."""
    cap = stop.iterations + 2
    nodes = np.empty((min(cap, 200000), 2))
    nodes[0], nodes[1] = problem.start, problem.goal
    n = 2
    ei, ej, w = [], [], []            # checked-free edges, by batch
    informed = ellipse_sampler(problem, rng)
    best, best_path, last_route = math.inf, None, None
    settled = True                    # the incumbent stopped shortening under tighten()
    stats = {"batches": 0, "shortened": 0, "samples_drawn": 0}
    clearance = problem.checker.clearance

    def offer(path):
        nonlocal best, best_path
        c = path_length(path)
        if c < best - 1e-9:
            best, best_path = c, path.copy()
            stop.improved(best)
    while not stop.exhausted(n - 2) and n < len(nodes):
        want = min(max(p.batch, min(n - 2, p.max_batch)), len(nodes) - n, stop.iterations - (n - 2))
        drawn = informed(best, 4 * want) if math.isfinite(best) else problem.sample(rng, 4 * want)
        stats["samples_drawn"] += len(drawn)
        new = drawn[problem.checker.points_free(drawn, clearance=clearance)][:want]
        if not len(new):
            stats["empty_batches"] = stats.get("empty_batches", 0) + 1
            if stats["empty_batches"] >= 20:   # the region (or ellipse) has no free space to speak of
                stop.why = stop.why or f"{stats['samples_drawn']} samples drawn, none free"
                break
            continue
        lo, n = n, n + len(new)
        nodes[lo:n] = new
        k = max(1, math.ceil(p.k_factor * math.e * 1.5 * math.log(n)))
        _, nbr = cKDTree(nodes[:n]).query(new, k=min(n, k + 1))
        i = np.repeat(np.arange(lo, n), nbr.shape[1] - 1)
        j = nbr[:, 1:].ravel()
        keys = np.unique(np.minimum(i, j).astype(np.int64) * n + np.maximum(i, j))
        a, b = keys // n, keys % n     # pairs with a new node: none was checked before
        a, b = a[a != b], b[a != b]
        free = problem.edges_free(nodes[a], nodes[b])
        ei.append(a[free])
        ej.append(b[free])
        w.append(np.hypot(*(nodes[a[free]] - nodes[b[free]]).T))
        stats["batches"] += 1
        route = _shortest(nodes, n, ei, ej, w)
        if route is not None and (last_route is None or not np.array_equal(route, last_route)):
            last_route = route
            cand = nodes[route]
            offer(cand)
            if p.shortcuts:
                cand = shortcut(cand, problem, rng, p.shortcuts)
                offer(cand)
            before = best
            tighten(cand, problem, p.passes, p.min_segment, stop, n - 2, report=offer)
            stats["shortened"] += 1
            if best < before:
                settled = False       # the new route is the incumbent now: polish it from here
        if not settled and not stop.satisfied(best):
            before = best
            tighten(best_path, problem, p.passes, p.min_segment, stop, n - 2, report=offer)
            settled = before - best < 1e-4
        if stop.satisfied(best):
            break
    stats["nodes"] = n
    edges = np.column_stack([np.concatenate(ei), np.concatenate(ej)]).astype(int) if ei else np.zeros((0, 2), int)
    reason = "" if best_path is not None else (f"the roadmap does not connect start and goal within "
                                               f"{stop.why or 'the budget'} ({n} nodes, {len(edges)} edges)")
    g = SearchGraph(nodes[:n].copy(), edges, n - 2, n - 2, 0, 1, reason=reason, path=best_path)
    g.stats = stats
    return g


def _shortest(nodes: np.ndarray, n: int, ei, ej, w):
    """Node indices of the roadmap's shortest start (0) → goal (1) path, or None."""
    a, b, c = np.concatenate(ei), np.concatenate(ej), np.concatenate(w)
    if not len(a):
        return None
    graph = coo_matrix((c, (a, b)), shape=(n, n)).tocsr()
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not math.isfinite(dist[1]):
        return None
    route = [1]
    while route[-1] != 0:
        route.append(int(pred[route[-1]]))
    return np.array(route[::-1])
