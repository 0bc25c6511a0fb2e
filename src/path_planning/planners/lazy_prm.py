"""Lazy PRM (Bohlin and Kavraki 2000): build the roadmap without checking its edges (only the samples
are checked), search it by A*, and check only the edges of the path found; an edge in collision is
removed and the search repeats. When no path remains, the roadmap doubles. Collision checks go where
a path could be, so it answers fast in open worlds. Edge verdicts are kept across searches.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..paramspec import ParamSet, param
from .graph import astar
from .prm_star import grow_samples, knn_pairs
from .problem import Problem
from .search import SearchGraph
from .termination import Termination

NAME = "lazy_prm"
SUMMARY = "Lazy PRM (Bohlin and Kavraki 2000): edges checked only on candidate shortest paths"
CAPABILITIES = frozenset({"roadmap"})
ITERATIONS = 4000


@dataclass(frozen=True)
class Params(ParamSet):
    """Lazy PRM."""

    PREFIX = NAME
    initial_samples: int = param(200, "free samples in the first roadmap (it doubles when disconnected)", "",
                                 2, 10 ** 6, integer=True)
    neighbours: int = param(10, "links per node to its nearest neighbours (unchecked until used)", "", 1, 64,
                            integer=True)


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """Node 0 is the start, the last node the goal; the returned edges are the checked-free ones."""
    stats = {"edge_checks": 0}
    kept = np.zeros((0, 2))
    verdict: dict = {}           # (a, b) coordinates -> free, kept across rebuilds
    nodes = np.vstack([problem.start, problem.goal])
    while not stop.exhausted(len(kept)):
        more = grow_samples(problem, rng, kept, p.initial_samples, stop, stats)
        if len(more) == 0:
            break
        kept = np.concatenate([kept, more])
        nodes = np.vstack([problem.start, kept, problem.goal])
        n = len(nodes)
        edges = knn_pairs(nodes, p.neighbours)
        alive = np.ones(len(edges), dtype=bool)
        pos = {(int(a), int(b)): e for e, (a, b) in enumerate(edges.tolist())}
        while not stop.exhausted(len(kept)):
            idx = astar(nodes, edges[alive], 0, n - 1)
            if idx is None:
                break
            pairs = [(min(u, v), max(u, v)) for u, v in zip(idx[:-1], idx[1:])]
            unknown = [pr for pr in pairs if _key(nodes, pr) not in verdict]
            if unknown:
                ok = problem.edges_free(nodes[[a for a, _ in unknown]], nodes[[b for _, b in unknown]])
                stats["edge_checks"] += len(unknown)
                for pr, f in zip(unknown, ok.tolist()):
                    verdict[_key(nodes, pr)] = f
            bad = [pr for pr in pairs if not verdict[_key(nodes, pr)]]
            if not bad:
                good = np.array([pr for pr in pos if verdict.get(_key(nodes, pr))], dtype=int).reshape(-1, 2)
                g = SearchGraph(nodes, good, len(kept), len(kept), 0, n - 1)
                g.stats = stats
                return g
            for pr in bad:
                alive[pos[pr]] = False
    g = SearchGraph(nodes, np.zeros((0, 2), dtype=int), len(kept), len(kept), 0, None,
                    reason=f"the lazy roadmap does not connect start and goal within {stop.why or 'the budget'} "
                           f"({len(nodes)} nodes)")
    g.stats = stats
    return g


def _key(nodes: np.ndarray, pr) -> tuple:
    a, b = nodes[pr[0]], nodes[pr[1]]
    return (float(a[0]), float(a[1]), float(b[0]), float(b[1]))
