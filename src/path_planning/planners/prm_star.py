"""PRM* (Karaman and Frazzoli 2011): a roadmap of free samples where every node is linked to all its
k(n) = ⌈e·(1 + 1/d)·log n⌉ nearest neighbours with a free segment (d = 2), the connection count that
makes the shortest roadmap path converge to the optimum. Anytime by batches: the sample count doubles
each round (starting at ``initial_samples``), the roadmap is relinked (all candidate edges checked in
one vectorized call) and searched by A*; every shorter start→goal path is recorded, and the best
one found in any round is returned.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from sklearn.neighbors import KDTree

from ..paramspec import ParamSet, param
from .graph import astar
from .prm import _draw_kept
from .problem import Problem
from .search import SearchGraph
from .termination import Termination

NAME = "prm_star"
SUMMARY = "PRM* (Karaman and Frazzoli 2011): k(n) = e(1+1/d)log n nearest links, doubled in batches; anytime"
CAPABILITIES = frozenset({"anytime", "roadmap"})
ITERATIONS = 4000


@dataclass(frozen=True)
class Params(ParamSet):
    """PRM*."""

    PREFIX = NAME
    initial_samples: int = param(100, "free samples in the first batch (each later batch doubles the roadmap)", "",
                                 2, 10 ** 6, integer=True)
    k_factor: float = param(1.0, "neighbour count over the theoretical k(n) = e(1+1/d)log n", "", 0.2, 10.0)


def knn_pairs(nodes: np.ndarray, k: int) -> np.ndarray:
    """(E, 2) undirected index pairs (lo, hi), each once: every node with its k nearest neighbours."""
    n = len(nodes)
    q = min(n, k + 1)
    _, nbr = KDTree(nodes).query(nodes, k=q)
    i = np.repeat(np.arange(n), q - 1)
    j = nbr[:, 1:].ravel()
    keys = np.unique(np.minimum(i, j).astype(np.int64) * n + np.maximum(i, j))
    return np.column_stack([keys // n, keys % n]).astype(int)


def grow_samples(problem: Problem, rng: np.random.Generator, kept: np.ndarray, first: int, stop: Termination,
                 stats: dict) -> np.ndarray:
    """The next batch: as many free samples again as there are (``first`` at the start), within budget."""
    want = min(max(first, len(kept)), stop.iterations - len(kept))
    return _draw_kept(problem, rng, want, problem.checker.clearance, stats)


def link_all(problem: Problem, nodes: np.ndarray, k: int) -> np.ndarray:
    """Undirected edges from each node to its k nearest neighbours whose segment is free (each pair once)."""
    pairs = knn_pairs(nodes, k)
    return pairs[problem.edges_free(nodes[pairs[:, 0]], nodes[pairs[:, 1]])]


def path_cost(nodes: np.ndarray, idx) -> float:
    p = nodes[idx]
    return float(np.hypot(*np.diff(p, axis=0).T).sum())


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Rounds of doubling; node 0 is the start, the last node the goal. ``iterations`` counts samples."""
    stats: dict = {}
    kept = np.zeros((0, 2))
    best, best_path, rounds = math.inf, None, 0
    nodes, edges = np.vstack([problem.start, problem.goal]), np.zeros((0, 2), dtype=int)
    while not stop.exhausted(len(kept)):
        more = grow_samples(problem, rng, kept, p.initial_samples, stop, stats)
        if len(more) == 0:
            break
        kept = np.concatenate([kept, more])
        nodes = np.vstack([problem.start, kept, problem.goal])
        k = max(1, math.ceil(p.k_factor * math.e * 1.5 * math.log(len(nodes))))
        edges = link_all(problem, nodes, k)
        rounds += 1
        idx = astar(nodes, edges, 0, len(nodes) - 1)
        if idx is not None:
            c = path_cost(nodes, idx)
            if c < best - 1e-9:   # a later, denser roadmap's k-nearest links can miss an earlier shortcut
                best, best_path = c, nodes[idx]
                stop.improved(best)
            if stop.satisfied(best):
                break
    stats["rounds"] = rounds
    reason = "" if math.isfinite(best) else (f"the roadmap does not connect start and goal within {stop.why or 'the budget'} "
                                             f"({len(nodes)} nodes, {len(edges)} edges)")
    g = SearchGraph(nodes, edges, len(kept), len(kept), 0, len(nodes) - 1, reason=reason, path=best_path)
    g.stats = stats
    return g
