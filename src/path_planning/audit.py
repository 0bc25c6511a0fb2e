"""Independent path audit: dense sampling against every obstacle, one obstacle at a time.

Deliberately shares no code with :mod:`path_planning.collision` (different formulas, a plain loop
over the obstacles, no lattice, no acceleration; polygons through shapely's GEOS distance), so tests
and benchmarks can re-check what the planners return. Obstacles are the world's shapes: boxes,
circles and polygons (``World.shapes``). A path is valid when every sample (every ``step`` metres) is inside the bounds and at least
``clearance`` from every box — except on the first (last) segment when the start (goal) is inside the
margin: there the clearance, capped at ``clearance``, must never decrease moving away from the start
(toward the goal it must never increase), and nothing may be inside a box.
"""
from __future__ import annotations

import math
from typing import List, Sequence, Tuple

import numpy as np


def _box_distance(px: np.ndarray, py: np.ndarray, box) -> np.ndarray:
    """Euclidean distance from points to one (rotated) box; 0 inside."""
    c, s = math.cos(-box.yaw), math.sin(-box.yaw)
    dx, dy = px - box.cx, py - box.cy
    lx = np.abs(c * dx - s * dy)
    ly = np.abs(s * dx + c * dy)
    ex = np.clip(lx - box.size_x / 2.0, 0.0, None)
    ey = np.clip(ly - box.size_y / 2.0, 0.0, None)
    return np.sqrt(ex * ex + ey * ey)


def _shape_distance(points: np.ndarray, shape) -> np.ndarray:
    """Distance from points to one obstacle of any kind; 0 inside."""
    if hasattr(shape, "geom"):                                   # a polygon footprint
        import shapely
        return shapely.distance(shape.geom, shapely.points(points))
    if hasattr(shape, "radius"):                                 # a circle
        return np.clip(np.sqrt((points[:, 0] - shape.cx) ** 2 + (points[:, 1] - shape.cy) ** 2) - shape.radius,
                       0.0, None)
    return _box_distance(points[:, 0], points[:, 1], shape)


def clearance_along(points: np.ndarray, shapes: Sequence) -> np.ndarray:
    d = np.full(len(points), np.inf)
    for shape in shapes:
        d = np.minimum(d, _shape_distance(points, shape))
    return d


def densify(path: np.ndarray, step: float) -> List[np.ndarray]:
    """Samples of each segment, endpoints included, at most ``step`` apart."""
    out = []
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(math.ceil(math.hypot(*(b - a)) / step)) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        out.append(a + t * (b - a))
    return out


def audit_path(path, boxes: Sequence, clearance: float, bounds: Sequence[float],
               step: float = 0.005, tol: float = 1e-6) -> Tuple[bool, str]:
    """(ok, reason). ``boxes``: the obstacles, any of :class:`path_planning.world.Box`, ``Circle``,
    ``Polygon`` (pass ``world.shapes``)."""
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 1:
        return False, "path must be a (K, 2) array with K >= 1"
    if not np.all(np.isfinite(path)):
        return False, "path has non-finite coordinates"
    x0, x1, y0, y1 = bounds
    if len(path) == 1:
        path = np.vstack([path, path])
    segs = densify(path, step)
    allpts = np.concatenate(segs)
    dall = clearance_along(allpts, boxes)          # every sample against every box, once
    ends = np.cumsum([len(p) for p in segs])
    for k, pts in enumerate(segs):
        d = dall[ends[k] - len(pts):ends[k]]
        if np.any((pts[:, 0] < x0 - tol) | (pts[:, 0] > x1 + tol) | (pts[:, 1] < y0 - tol) | (pts[:, 1] > y1 + tol)):
            return False, f"segment {k} leaves the bounds"
        if np.any(d <= 0.0):
            i = int(np.argmin(d))
            return False, f"segment {k} enters an obstacle at ({pts[i, 0]:.3f}, {pts[i, 1]:.3f})"
        low = d < clearance - tol
        if not low.any():
            continue
        first, last = k == 0, k == len(segs) - 1
        g = np.minimum(d, clearance)
        ok = False
        if first and low[0]:
            ok = bool(np.all(np.diff(g) >= -tol))      # leaving the start's margin, never closer
        if not ok and last and low[-1]:
            ok = bool(np.all(np.diff(g) <= tol))       # approaching the goal's margin, never away
        if not ok:
            i = int(np.flatnonzero(low)[0])
            return False, (f"segment {k} passes {d[i]:.4f} m from an obstacle at ({pts[i, 0]:.3f}, "
                           f"{pts[i, 1]:.3f}), inside the {clearance} m clearance")
    return True, ""
