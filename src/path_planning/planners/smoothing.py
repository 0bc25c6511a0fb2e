"""Shortcut smoothing that never leaves free space.

Every candidate shortcut goes through the problem's motion validator (clearance and the way-out rule
for endpoints in the margin included), so the smoothed path is valid whenever the input is. Random
shortcuts between points anywhere on the path (not only its vertices) are tried first, then a greedy
pass that links each vertex to the farthest one it sees (cf. PythonRobotics' path_smoothing, with the
robot radius honoured — PythonRobotics#1230)."""
from __future__ import annotations

import bisect
import math

import numpy as np

from .problem import Problem


def greedy_shortcut(path: np.ndarray, problem: Problem) -> np.ndarray:
    """From each kept vertex jump to the farthest later vertex with a valid segment."""
    path = np.asarray(path, dtype=float)
    if len(path) <= 2:
        return path.copy()
    out = [path[0]]
    i = 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not problem.edge_free(path[i], path[j]):
            j -= 1
        out.append(path[j])
        i = j
    return np.array(out)


def shortcut(path: np.ndarray, problem: Problem, rng: np.random.Generator, iterations: int = 200) -> np.ndarray:
    """Random shortcuts between two points anywhere on the path, then a greedy vertex pass."""
    path = np.asarray(path, dtype=float)
    if len(path) <= 2:
        return path.copy()
    pts = [tuple(p) for p in greedy_shortcut(path, problem).tolist()]
    draws = rng.random((iterations, 2))
    cum = None
    for u in draws:
        if len(pts) <= 2:
            break
        if cum is None:
            cum = [0.0]
            for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:]):
                cum.append(cum[-1] + math.hypot(bx - ax, by - ay))
        total = cum[-1]
        s1, s2 = sorted((u[0] * total, u[1] * total))
        i = min(bisect.bisect_right(cum, s1) - 1, len(pts) - 2)
        j = min(bisect.bisect_right(cum, s2) - 1, len(pts) - 2)
        if j <= i:  # both points on one segment: nothing to gain
            continue
        p1, p2 = _lerp(pts, cum, i, s1), _lerp(pts, cum, j, s2)
        if problem.edge_free(p1, p2):
            new = pts[:i + 1] + [p1, p2] + pts[j + 1:]
            pts = [q for k, q in enumerate(new) if k == 0 or q != new[k - 1]]
            cum = None
    return greedy_shortcut(np.array(pts), problem)


def _lerp(pts, cum, k, s):
    seg = cum[k + 1] - cum[k]
    t = 0.0 if seg <= 0.0 else (s - cum[k]) / seg
    (ax, ay), (bx, by) = pts[k], pts[k + 1]
    if t <= 0.0:
        return pts[k]          # exactly a vertex: keeps the start/goal way-out rule applicable
    if t >= 1.0:
        return pts[k + 1]
    return (ax + t * (bx - ax), ay + t * (by - ay))
