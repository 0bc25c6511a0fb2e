"""Optimal reference: visibility graph over the inflated obstacles' corners + A*.

Each box grown by the clearance is a rounded rectangle; its corner arcs are replaced by the
circumscribed polygon (``arc_segments`` tangent edges per quarter arc), so the graph's shortest path
is valid and longer than the exact one by at most ``r·(2m·tan(π/4m) − π/2)`` per quarter turn
(0.0062 m at r = 0.3, m = 4). A circle of radius ρ grown by r becomes the regular
``CIRCLE_SIDES``-gon circumscribing it; a polygon footprint (mesh) is grown by shapely's buffer at
r/cos(π/4m) with m segments per quarter arc, so its arcs' chords lie outside the true inflated
region. A taut path around a circle of radius R lengthens by θ·dR when R grows by dR (θ: the angle
it wraps, < π), so the graph's path is longer than the exact optimum by at most
π·(ρ + r)·(sec(π/n) − 1) per circle it passes (0.0068 m at ρ = 0.15, r = 0.3, n = 32) and
π·r·(sec(π/4m) − 1) per polygon corner (0.018 m at r = 0.3, m = 4). Only edges tangent to the obstacle at both polygon ends can be on a
shortest path, so the others are dropped before collision checking (the reduced visibility graph of
Lozano-Pérez and Wesley 1979). The obstacle-to-obstacle part is cached per checker. Passages
between an inflated obstacle and the bounds are not modelled (none exist in the thesis's worlds).
"""
from __future__ import annotations

import math
from typing import Tuple

import numpy as np

from ..collision import BoxChecker
from ..params import PlannerParams
from .problem import Problem
from .search import SearchGraph

ARC_SEGMENTS = 4
CIRCLE_SIDES = 32


def circle_excess_bound(radius: float, clearance: float, n: int = CIRCLE_SIDES) -> float:
    """Upper bound [m] on how much longer than the exact optimum a path around one circle is."""
    return math.pi * (radius + clearance) * (1.0 / math.cos(math.pi / n) - 1.0)


def _other_rings(checker, m: int):
    """Vertex rings of the inflated circles and polygons of a ShapeChecker's world."""
    rings = []
    r = checker.clearance + 1e-7
    world = checker.world
    ang = 2 * math.pi * np.arange(CIRCLE_SIDES) / CIRCLE_SIDES
    for c in world.circles:
        rad = (c.radius + r) / math.cos(math.pi / CIRCLE_SIDES)
        rings.append(np.column_stack([c.cx + rad * np.cos(ang), c.cy + rad * np.sin(ang)]))
    if world.polygons:
        import shapely
        for p in world.polygons:
            grown = shapely.buffer(p.geom, r / math.cos(math.pi / (4 * m)), quad_segs=m)
            for part in shapely.get_parts(grown):
                for ring in [part.exterior, *part.interiors]:
                    rings.append(np.asarray(ring.coords)[:-1, :2])
    return rings


def inflated_polygons(checker: BoxChecker, m: int = ARC_SEGMENTS) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Polygon vertices (V, 2) of every inflated box, CCW, with each vertex's previous and next vertex."""
    r = checker.clearance + 1e-7
    M = len(checker.names)
    if M == 0 and not getattr(checker, "other_names", None):
        z = np.zeros((0, 2))
        return z, z, z
    if r <= 1e-7:
        local = np.array([[1, -1], [1, 1], [-1, 1], [-1, -1]], float)[None] * checker.half[:, None, :]
    else:
        rad = r / math.cos(math.pi / (4 * m))
        corner_sign = np.array([[1, -1], [1, 1], [-1, 1], [-1, -1]], float)   # CCW, arcs from -90°, 0°, 90°, 180°
        theta0 = np.array([-0.5, 0.0, 0.5, 1.0]) * math.pi
        k = (np.arange(m) + 0.5) * (math.pi / 2) / m
        ang = (theta0[:, None] + k[None, :]).ravel()                          # (4m,)
        offs = rad * np.column_stack([np.cos(ang), np.sin(ang)])             # (4m, 2)
        corner = np.repeat(corner_sign, m, axis=0)                            # (4m, 2)
        local = corner[None] * checker.half[:, None, :] + offs[None]         # (M, 4m, 2)
    c, s = checker.cos[:, None], checker.sin[:, None]
    wx = checker.center[:, 0:1] + c * local[..., 0] - s * local[..., 1]
    wy = checker.center[:, 1:2] + s * local[..., 0] + c * local[..., 1]
    poly = np.stack([wx, wy], axis=-1)                                        # (M, P, 2)
    rings = list(poly) + (_other_rings(checker, m) if hasattr(checker, "other_names") else [])
    return (np.concatenate(rings), np.concatenate([np.roll(g, 1, axis=0) for g in rings]),
            np.concatenate([np.roll(g, -1, axis=0) for g in rings]))


def _tangent(v: np.ndarray, pv: np.ndarray, nv: np.ndarray, w: np.ndarray) -> np.ndarray:
    """True where the line v→w leaves the convex polygon at v on one side (prev and next on the same side)."""
    dx, dy = w[:, 0] - v[:, 0], w[:, 1] - v[:, 1]
    s1 = dx * (pv[:, 1] - v[:, 1]) - dy * (pv[:, 0] - v[:, 0])
    s2 = dx * (nv[:, 1] - v[:, 1]) - dy * (nv[:, 0] - v[:, 0])
    return s1 * s2 >= -1e-12


def _vertex_graph(checker: BoxChecker, m: int):
    key = ("visibility", m, checker.clearance)
    cache = checker._field_cache
    if key in cache:
        return cache[key]
    v, pv, nv = inflated_polygons(checker, m)
    keep = checker.points_free(v) if len(v) else np.zeros(0, bool)
    v, pv, nv = v[keep], pv[keep], nv[keep]
    n = len(v)
    i, j = np.triu_indices(n, k=1)
    ok = _tangent(v[i], pv[i], nv[i], v[j]) & _tangent(v[j], pv[j], nv[j], v[i])
    i, j = i[ok], j[ok]
    free = checker.segments_free(v[i], v[j]) if len(i) else np.zeros(0, bool)
    cache[key] = (v, pv, nv, np.column_stack([i[free], j[free]]))
    return cache[key]


def solve(problem: Problem, params: PlannerParams, rng: np.random.Generator = None,
          arc_segments: int = ARC_SEGMENTS) -> SearchGraph:
    """Visibility graph with start (node 0) and goal (last node); no sampling, ``rng`` unused."""
    checker = problem.checker
    if not isinstance(checker, BoxChecker):
        raise TypeError("the visibility planner needs a box world (BoxChecker), not an occupancy grid")
    v, pv, nv, vedges = _vertex_graph(checker, arc_segments)
    n = len(v)
    nodes = np.vstack([problem.start, v, problem.goal])
    g = n + 1
    a_idx, b_idx = [], []
    for end, idx in ((problem.start, 0), (problem.goal, g)):
        if n:
            tang = _tangent(v, pv, nv, np.repeat(end[None], n, axis=0))
            cand = np.flatnonzero(tang)
            ok = problem.edges_free(np.repeat(end[None], len(cand), axis=0), v[cand])
            a_idx.append(np.full(int(ok.sum()), idx))
            b_idx.append(cand[ok] + 1)
    edges = [vedges + 1] if len(vedges) else []
    if problem.edge_free(problem.start, problem.goal):
        edges.append(np.array([[0, g]]))
    if a_idx:
        edges.append(np.column_stack([np.concatenate(a_idx), np.concatenate(b_idx)]))
    edges = np.vstack(edges).astype(int) if edges else np.zeros((0, 2), dtype=int)
    return SearchGraph(nodes, edges, 0, n, 0, g)
