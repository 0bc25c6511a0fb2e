"""Probabilistic Roadmap, as the thesis describes it (§1.4.4, §2.3.2; Kavraki et al. 1996).

Samples are drawn uniformly in the sampling region and kept when they clear every obstacle by
``sample_clearance`` (0.4 m). Sampling stops when a kept sample lands within ``goal_radius`` (1 m) of
the goal with a free segment after more than ``min_samples`` (40) samples, or after ``iterations``
kept samples. ``early_stop`` false is the thesis's Prueba 3 (its test numbers 41/42): no stop near
the goal, all n−1 samples are drawn and the goal is the n-th node (iterations = nodes = n, Table 3.4).
Then every node (start and goal included) is linked to its ``neighbours`` (4) nearest
neighbours whose segment is free at the clearance (scikit-learn KDTree, as the thesis). Unlike the
thesis's code, edges are checked at the clearance, and a configured sampling region is applied.

``expand`` (an extension, not the thesis): while start and goal are not connected and the budget
allows, sample as many nodes again and relink (OMPL-style growth until a first solution).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from sklearn.neighbors import KDTree

from ..paramspec import ParamSet, param
from .problem import Problem
from .search import SearchGraph
from .termination import Termination

NAME = "prm"
SUMMARY = "the thesis's PRM (Kavraki et al. 1996): cleared samples, k nearest free neighbours"
CAPABILITIES = frozenset({"thesis", "thesis_walk", "roadmap"})
ITERATIONS = 1000  # the thesis's n


@dataclass(frozen=True)
class Params(ParamSet):
    """PRM (thesis §2.3.2)."""

    PREFIX = NAME
    sample_clearance: float = param(0.4, "a sample must clear every obstacle by this much", "m", 0.0, 5.0,
                                    fix=" (metres)")
    neighbours: int = param(4, "each sample is linked to its k nearest collision-free neighbours", "", 1, 64,
                            integer=True)
    goal_radius: float = param(1.0, "sampling stops when a sample lands this close to the goal...", "m",
                               0.0, 12.0, lo_open=True, fix=" (metres, > 0)")
    min_samples: int = param(40, "...with a free segment, after more than this many samples", "", 0, 10 ** 7,
                             integer=True)
    early_stop: bool = param(True, "the thesis's stop near the goal (false: always draw the whole budget)")
    expand: bool = param(False, "extension: keep sampling until start and goal connect (not the thesis)")
    walk_radius: float = param(1.5, "search radius of the thesis's greedy walk (extraction: thesis)", "m",
                               0.0, 12.0, lo_open=True, fix=" (metres, > 0)")

_BATCH = 256
_ROUNDS = 4  # candidate ranks searched per node: neighbours × _ROUNDS


def _draw_kept(problem: Problem, rng: np.random.Generator, want: int, clearance: float, stats: dict) -> np.ndarray:
    """``want`` samples that clear the obstacles by ``clearance`` (fewer if the region is hopeless)."""
    chunks, have, drawn = [], 0, 0
    limit = max(1000, 200 * want)
    while have < want and drawn < limit:
        s = problem.sample(rng, _BATCH)
        drawn += _BATCH
        s = s[problem.checker.points_free(s, clearance=clearance)]
        chunks.append(s)
        have += len(s)
    stats["samples_drawn"] = stats.get("samples_drawn", 0) + drawn
    out = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    return out[:want]


def link(problem: Problem, nodes: np.ndarray, k: int, bridge: bool = False) -> np.ndarray:
    """Undirected edges: each node to its ``k`` nearest neighbours with a free segment.

    The ``k × 4`` nearest candidates of every node are checked in one vectorized call (each pair
    once); each node keeps its first ``k`` free ones by distance. With ``bridge`` (the ``expand``
    extension), free candidate edges that join two different components are added as well,
    shortest first (Kruskal), so that a narrow passage crossed by any checked candidate connects.
    """
    n = len(nodes)
    if n < 2:
        return np.zeros((0, 2), dtype=int)
    q = min(n, k * _ROUNDS + 1)
    dist, nbr = KDTree(nodes).query(nodes, k=q)       # sorted by distance; column 0 is the node itself
    nbr, dist = nbr[:, 1:], dist[:, 1:]
    i = np.repeat(np.arange(n), nbr.shape[1])
    j = nbr.ravel()
    keys = np.minimum(i, j).astype(np.int64) * n + np.maximum(i, j)
    uniq, inverse = np.unique(keys, return_inverse=True)
    free_u = problem.edges_free(nodes[uniq // n], nodes[uniq % n])
    free = free_u[inverse].reshape(nbr.shape)
    rank = np.cumsum(free, axis=1)
    take = free & (rank <= k)
    chosen = keys.reshape(nbr.shape)[take]
    edges = np.unique(chosen)
    if bridge:
        cand = uniq[free_u]
        extra = cand[~np.isin(cand, edges)]
        if len(extra):
            length = np.hypot(*(nodes[extra // n] - nodes[extra % n]).T)
            parent = _components(n, edges)
            added = []
            for key in extra[np.argsort(length, kind="stable")].tolist():
                ra, rb = _find(parent, key // n), _find(parent, key % n)
                if ra != rb:
                    parent[ra] = rb
                    added.append(key)
            edges = np.concatenate([edges, np.array(added, dtype=np.int64)])
    return np.column_stack([edges // n, edges % n]).astype(int)


def _find(parent, a):
    while parent[a] != a:
        parent[a] = parent[parent[a]]
        a = parent[a]
    return a


def _components(n: int, keys: np.ndarray) -> list:
    """Union-find parents (as a list) of the graph whose edges are the keys lo·n + hi."""
    edges = np.column_stack([keys // n, keys % n]) if len(keys) else np.zeros((0, 2), dtype=int)
    if len(edges) == 0:
        return list(range(n))
    m = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, lab = connected_components(m, directed=False)
    first = np.full(lab.max() + 1, -1)
    order = np.arange(n)
    first[lab[::-1]] = order[::-1]          # a representative node per component
    return first[lab].tolist()


def _connected(n: int, edges: np.ndarray, a: int, b: int) -> bool:
    if len(edges) == 0:
        return a == b
    m = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, lab = connected_components(m, directed=False)
    return bool(lab[a] == lab[b])


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Sample, then link. Node 0 is the start, the last node the goal."""
    n_max = stop.iterations
    stats = {}
    goal = problem.goal
    kept = np.zeros((0, 2))
    stop_at = None
    want = n_max if p.early_stop else n_max - 1    # without the stop, the goal is the n-th node
    while len(kept) < want and stop_at is None and not stop.exhausted(len(kept)):
        batch = _draw_kept(problem, rng, min(_BATCH, want - len(kept)), p.sample_clearance, stats)
        if len(batch) == 0:
            break
        base = len(kept)
        kept = np.concatenate([kept, batch])
        if not p.early_stop:
            continue
        near = np.hypot(batch[:, 0] - goal[0], batch[:, 1] - goal[1]) < p.goal_radius
        idx = np.flatnonzero(near & (base + np.arange(len(batch)) + 1 > p.min_samples))
        for i in idx.tolist():
            if problem.edge_free(batch[i], goal):
                stop_at = base + i
                break
    if stop_at is not None:
        kept = kept[:stop_at + 1]
    goal_counts = 0 if p.early_stop else 1

    def build(samples):
        nodes = np.vstack([problem.start, samples, goal])
        edges = link(problem, nodes, p.neighbours, bridge=p.expand)
        if stop_at is not None:
            # the sample that ended the sampling is linked to the goal (its segment was checked)
            edges = np.unique(np.vstack([edges, [[stop_at + 1, len(nodes) - 1]]]), axis=0)
        return nodes, edges

    nodes, edges = build(kept)
    if p.expand:
        while (not _connected(len(nodes), edges, 0, len(nodes) - 1) and len(kept) < want
               and not stop.exhausted(len(kept))):
            more = _draw_kept(problem, rng, min(len(kept), want - len(kept)) or 1, p.sample_clearance, stats)
            if len(more) == 0:
                break
            kept = np.concatenate([kept, more])
            nodes, edges = build(kept)
    iterations = len(kept) + goal_counts
    reason = ""
    if not _connected(len(nodes), edges, 0, len(nodes) - 1):
        if stop_at is not None:
            why = f"the thesis's rule stopped the sampling near the goal after {iterations} samples"
        elif p.early_stop:
            why = f"no sample landed within {p.goal_radius} m of the goal in {iterations} samples"
        else:
            why = f"all {iterations - 1} samples drawn, no early stop"
        if stop.why:
            why += f"; budget: {stop.why}"
        reason = (f"the roadmap does not connect start and goal ({why}; {len(nodes)} nodes, "
                  f"{len(edges)} edges, {p.neighbours} neighbours each)")
    g = SearchGraph(nodes, edges, iterations, len(kept) + goal_counts, 0, len(nodes) - 1, reason=reason)
    g.stats = stats
    return g
