"""The tree/roadmap a sampling planner built, and the two ways of extracting a path from it."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Tuple

import numpy as np
from sklearn.neighbors import KDTree

from .graph import astar
from .problem import Problem


@dataclass
class SearchGraph:
    """Nodes (N, 2), undirected edges (E, 2), the thesis's counters, and where start/goal are."""

    nodes: np.ndarray
    edges: np.ndarray
    iterations: int
    kept: int
    start: int
    goal: Optional[int]          # None: the goal was never added/linked
    reason: str = ""
    stats: dict = field(default_factory=dict)
    path: Optional[np.ndarray] = None   # set by planners that keep their own best path (the anytime ones)


def extract_astar(graph: SearchGraph) -> Tuple[Optional[np.ndarray], str]:
    """Shortest start→goal path over the graph's edges (A*), or the planner's own best path."""
    if graph.path is not None:
        return graph.path, ""
    if graph.goal is None:
        return None, graph.reason or "the goal is not in the graph"
    idx = astar(graph.nodes, graph.edges, graph.start, graph.goal)
    if idx is None:
        return None, graph.reason or (f"the roadmap does not connect start and goal "
                                      f"({len(graph.nodes)} nodes, {len(graph.edges)} edges)")
    return graph.nodes[idx], ""


def extract_thesis(graph: SearchGraph, problem: Problem, radius: float) -> Tuple[Optional[np.ndarray], str]:
    """The thesis's greedy walk (§2.3.3), reconstructed: from the goal, repeatedly take the
    unvisited node within ``radius`` (scikit-learn KDTree, Chebyshev metric) that is closest to the
    start and reachable by a free segment, until the start is reachable. It ignores the graph's
    edges, so it can enter dead ends or never reach the start, as the thesis observed."""
    if graph.goal is None:
        return None, graph.reason or "the goal is not in the graph"
    nodes = graph.nodes
    tree = KDTree(nodes, metric="chebyshev")
    start = problem.start
    visited = np.zeros(len(nodes), dtype=bool)
    cur = graph.goal
    visited[cur] = True
    walk = [cur]
    dist_to_start = np.hypot(nodes[:, 0] - start[0], nodes[:, 1] - start[1])
    for _ in range(len(nodes)):
        if cur == graph.start:
            break
        cand = tree.query_radius(nodes[cur][None], r=radius)[0]
        cand = cand[~visited[cand]]
        if len(cand) == 0:
            return None, f"thesis extraction: dead end at ({nodes[cur][0]:.2f}, {nodes[cur][1]:.2f})"
        cand = cand[np.argsort(dist_to_start[cand], kind="stable")]
        ok = problem.edges_free(np.repeat(nodes[cur][None], len(cand), axis=0), nodes[cand])
        visited[cand[~ok]] = True
        if not ok.any():
            return None, f"thesis extraction: no free neighbour at ({nodes[cur][0]:.2f}, {nodes[cur][1]:.2f})"
        cur = int(cand[np.argmax(ok)])
        visited[cur] = True
        walk.append(cur)
    if cur != graph.start:
        return None, "thesis extraction: the walk did not reach the start"
    return nodes[walk[::-1]], ""
