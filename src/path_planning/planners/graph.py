"""A* over a tree or roadmap given as data (nodes (N, 2), undirected edges (E, 2) index pairs).

Edge cost is Euclidean length; the heuristic (straight-line distance to the goal) is admissible and
consistent, so the first time the goal is popped its path is the shortest in the graph (Hart, Nilsson
and Raphael 1968; the thesis recommends Dijkstra or A* over its greedy walk, §3.3)."""
from __future__ import annotations

import heapq
from typing import List, Optional

import numpy as np


def adjacency(n: int, edges: np.ndarray):
    """CSR-style neighbour lists of an undirected graph: (indptr, neighbours)."""
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    src = np.concatenate([e[:, 0], e[:, 1]])
    dst = np.concatenate([e[:, 1], e[:, 0]])
    order = np.argsort(src, kind="stable")
    indptr = np.searchsorted(src[order], np.arange(n + 1))
    return indptr, dst[order]


def astar(nodes: np.ndarray, edges: np.ndarray, start: int, goal: int) -> Optional[List[int]]:
    """Node indices of the shortest start→goal path, or None when they are not connected."""
    nodes = np.asarray(nodes, dtype=float)
    n = len(nodes)
    if not (0 <= start < n and 0 <= goal < n):
        raise IndexError(f"start {start} / goal {goal} not in a graph of {n} nodes")
    if start == goal:
        return [start]
    indptr, nbrs = adjacency(n, edges)
    h = np.hypot(nodes[:, 0] - nodes[goal, 0], nodes[:, 1] - nodes[goal, 1]).tolist()
    g = [float("inf")] * n
    parent = [-1] * n
    closed = [False] * n
    g[start] = 0.0
    heap = [(h[start], 0.0, start)]
    xs, ys = nodes[:, 0].tolist(), nodes[:, 1].tolist()
    while heap:
        _, gu, u = heapq.heappop(heap)
        if closed[u]:
            continue
        if u == goal:
            path = [u]
            while parent[path[-1]] != -1:
                path.append(parent[path[-1]])
            return path[::-1]
        closed[u] = True
        for v in nbrs[indptr[u]:indptr[u + 1]].tolist():
            if closed[v]:
                continue
            gv = gu + ((xs[u] - xs[v]) ** 2 + (ys[u] - ys[v]) ** 2) ** 0.5
            if gv < g[v]:
                g[v] = gv
                parent[v] = u
                heapq.heappush(heap, (gv + h[v], gv, v))
    return None
