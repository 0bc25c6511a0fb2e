"""Collision checking with clearance: one interface, two implementations.

* :class:`BoxChecker` — exact geometry of points and segments against every box obstacle grown by
  the clearance (a rounded rectangle; rotated boxes included), vectorized over points × boxes;
  :class:`ShapeChecker` adds circles and polygons (:func:`exact_checker` picks the one a world needs).
* :class:`GridChecker` — an occupancy grid (map_server map) inflated by the clearance with a
  Euclidean distance transform; a segment is checked against every cell it passes through.
* :class:`CompositeChecker` — several checkers at once (a map plus the thesis's virtual obstacles).

The thesis calls the clearance "espacioRutaParedes" (0.3 m). A configuration is *free* when it is
inside the bounds and at least ``clearance`` metres from every obstacle. Every checker counts its
calls (``point_checks``, ``segment_checks``: one per point or segment, vectorized calls included).
ROS-free.
"""
from __future__ import annotations

import math
from typing import List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from .world import World


class _Lattice(NamedTuple):
    """Obstacle distances precomputed at the nodes of a square lattice (row-major ``values``)."""

    x0: float
    y0: float
    h: float            # m, lattice step
    nx: int
    ny: int
    slack: float        # m, the farthest a point lies from its nearest node (half the diagonal)
    values: List[float]

EPS = 1e-9  # a point exactly at the clearance is free (optimal paths touch the inflated boundary)


class CollisionChecker:
    """Validity checker + motion validator: the only view of the world a planner has."""

    def __init__(self, clearance: float, bounds: Sequence[float]):
        if not (clearance >= 0.0 and math.isfinite(clearance)):
            raise ValueError(f"clearance {clearance!r} must be a finite number >= 0 m")
        x0, x1, y0, y1 = (float(v) for v in bounds)
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"bounds {tuple(bounds)} must be (x_min, x_max, y_min, y_max) with min < max")
        self.clearance = float(clearance)
        self.bounds = (x0, x1, y0, y1)
        self.point_checks = 0
        self.segment_checks = 0
        self._field_cache = {}

    # -- to implement -----------------------------------------------------------------------------
    def distance(self, pts: np.ndarray) -> np.ndarray:
        """Distance [m] from each point (N, 2) to the nearest obstacle surface; <= 0 inside one."""
        raise NotImplementedError

    def _segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(N,) True where segment a[i]→b[i] keeps ``clearance`` from every obstacle (bounds aside)."""
        raise NotImplementedError

    def obstacle_at(self, x: float, y: float, margin: float = 0.0) -> Optional[str]:
        """Name of an obstacle whose surface is within ``margin`` of (x, y) (0: containing it), or None."""
        raise NotImplementedError

    def with_clearance(self, clearance: float) -> "CollisionChecker":
        raise NotImplementedError

    # -- common -----------------------------------------------------------------------------------
    @property
    def calls(self) -> int:
        return self.point_checks + self.segment_checks

    def reset_counts(self) -> None:
        self.point_checks = 0
        self.segment_checks = 0

    def in_bounds(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        x0, x1, y0, y1 = self.bounds
        return (pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)

    def points_free(self, pts: np.ndarray, clearance: Optional[float] = None) -> np.ndarray:
        """(N,) True where the point is in bounds and ``clearance`` (default: the checker's) from obstacles."""
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        self.point_checks += len(pts)
        r = self.clearance if clearance is None else clearance
        return self.in_bounds(pts) & (self.distance(pts) >= r - EPS)

    def point_free(self, x: float, y: float) -> bool:
        return bool(self.points_free(np.array([[x, y]]))[0])

    def segments_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(N,) True where the whole segment a[i]→b[i] is free (the bounds are convex: endpoints suffice)."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        self.segment_checks += len(a)
        ok = self.in_bounds(a) & self.in_bounds(b)
        if ok.any():
            idx = np.flatnonzero(ok)
            ok[idx] = self._segments_clear(a[idx], b[idx])
        return ok

    def segment_free(self, a, b) -> bool:
        return bool(self.segments_free(np.asarray(a, float)[None], np.asarray(b, float)[None])[0])

    def escape_free(self, p, q, step: float = 0.005) -> bool:
        """Segment p→q from a point p inside the clearance margin (but not inside an obstacle).

        Allowed when the clearance never decreases while it is below ``clearance`` (sampled every
        ``step`` m; the distance is 1-Lipschitz, so a dip between samples is < step/2), the segment
        leaves the margin, and the rest of it, from where the clearance is reached, is free by the
        exact check.
        """
        p = np.asarray(p, dtype=float)
        q = np.asarray(q, dtype=float)
        self.segment_checks += 1
        if not (self.in_bounds(p)[0] and self.in_bounds(q)[0]):
            return False
        length = float(np.hypot(*(q - p)))
        if length == 0.0:
            return bool(self.distance(p[None])[0] > 0.0)
        chunk = max(4.0 * self.clearance, 0.2)  # sample densely only while inside the margin
        s0, last = 0.0, -np.inf
        while s0 < length:
            s1 = min(length, s0 + chunk)
            n = max(2, int(math.ceil((s1 - s0) / step)) + 1)
            t = np.linspace(s0, s1, n) / length
            pts = p + t[:, None] * (q - p)
            d = self.distance(pts)
            if np.any(d <= 0.0):
                return False
            reached = np.flatnonzero(d >= self.clearance - EPS)
            k = int(reached[0]) if len(reached) else n
            if np.any(np.diff(np.concatenate([[last], d[:k]])) < -EPS):
                return False                   # the clearance decreased while inside the margin
            if k < n:
                return bool(self._segments_clear(pts[k][None], q[None])[0])
            last, s0 = float(d[-1]), s1
        return False  # the whole segment stays inside the margin: not a way out

    def free_field(self, resolution: float) -> Tuple[float, float, float, np.ndarray]:
        """Distances at lattice nodes over the bounds: (x0, y0, h, d[j, i]), node (i, j) at
        (x0 + i·h, y0 + j·h). Cached; the box checker reuses its construction-time lattice."""
        key = round(resolution, 9)
        if key not in self._field_cache:
            x0, x1, y0, y1 = self.bounds
            nx = int(math.ceil((x1 - x0) / resolution)) + 1
            ny = int(math.ceil((y1 - y0) / resolution)) + 1
            gx, gy = np.meshgrid(x0 + resolution * np.arange(nx), y0 + resolution * np.arange(ny))
            d = self.distance(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
            self._field_cache[key] = (x0, y0, resolution, d)
        return self._field_cache[key]


# --- exact geometry --------------------------------------------------------------------------------

def _box_sdf(dx, dy, c, s, hx, hy):
    """Signed distance from offsets (dx, dy) to boxes centred at 0 (yaw cos c, sin s, half sizes)."""
    qx = np.abs(c * dx + s * dy) - hx
    qy = np.abs(-s * dx + c * dy) - hy
    return np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0)) + np.minimum(np.maximum(qx, qy), 0.0)


def _point_segment(px, py, ax, ay, bx, by):
    """Distance from points to segments a→b (all broadcastable)."""
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / np.where(dd > 0.0, dd, 1.0), 0.0, 1.0)
    return np.hypot(px - ax - t * dx, py - ay - t * dy)


def _segments_cross(ax, ay, bx, by, cx, cy, dx, dy):
    """True where segment a→b and segment c→d intersect (touching included)."""
    def orient(px, py, qx, qy, rx, ry):
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)
    o1, o2 = orient(ax, ay, bx, by, cx, cy), orient(ax, ay, bx, by, dx, dy)
    o3, o4 = orient(cx, cy, dx, dy, ax, ay), orient(cx, cy, dx, dy, bx, by)
    return (o1 * o2 <= 0.0) & (o3 * o4 <= 0.0) & ~((o1 == 0) & (o2 == 0) & (o3 == 0) & (o4 == 0)
                                                    & ((np.maximum(ax, bx) < np.minimum(cx, dx)) | (np.maximum(cx, dx) < np.minimum(ax, bx))
                                                       | (np.maximum(ay, by) < np.minimum(cy, dy)) | (np.maximum(cy, dy) < np.minimum(ay, by))))


class BoxChecker(CollisionChecker):
    """Exact point/segment checks against boxes grown by the clearance (rounded rectangles).

    Every query is one numpy expression over points × boxes; there is no loop over obstacles.
    """

    def __init__(self, world: World, clearance: float = 0.3, bounds: Optional[Sequence[float]] = None,
                 lattice: Optional[float] = 0.05):
        super().__init__(clearance, world.bounds if bounds is None else bounds)
        if type(self) is BoxChecker and not world.boxes_only:
            raise ValueError(f"{world.source or 'the world'} has circles or polygons: a BoxChecker would ignore "
                             "them; use exact_checker(world) (a ShapeChecker)")
        self.world = world
        arr = world.box_arrays()
        self.names = [b.name for b in world.boxes]
        self.center = arr["center"]            # (M, 2)
        self.half = arr["half"]                # (M, 2)
        self.cos = arr["cos"]                  # (M,)
        self.sin = arr["sin"]
        self._aabb = np.array([b.aabb() for b in world.boxes]).reshape(-1, 4)
        self._cs = list(zip(self.cos.tolist(), self.sin.tolist()))
        self._ch = [(float(cx), float(cy), float(hx), float(hy)) for (cx, cy), (hx, hy) in zip(self.center, self.half)]
        self.lattice = lattice
        self._lat = None
        if lattice and len(world.shapes):
            self._build_lattice(float(lattice))

    def with_clearance(self, clearance: float) -> "BoxChecker":
        c = type(self)(self.world, clearance, self.bounds, lattice=None)
        c.lattice, c._lat = self.lattice, self._lat   # distances do not depend on the clearance
        if self._lat is not None:
            c._lat_field, c._lat_cap = self._lat_field, self._lat_cap
        return c

    # -- exact acceleration for single queries ---------------------------------------------------
    def _build_lattice(self, h: float, reach: float = 1.0) -> None:
        """Exact distances at lattice nodes over the bounds, capped at ``clearance + reach``.

        The distance to a union of boxes is 1-Lipschitz, so the value at the nearest node bounds the
        true distance within ``h·√2/2`` either way (a capped value is still a lower bound); single
        point and segment checks use these bounds to accept or reject exactly, and fall back to the
        exact geometry when they cannot decide. Only nodes within the cap of a box are computed, in
        one vectorized pass over all (node, box) pairs.
        """
        x0, x1, y0, y1 = self.bounds
        nx = int(math.ceil((x1 - x0) / h)) + 1
        ny = int(math.ceil((y1 - y0) / h)) + 1
        cap = self.clearance + reach
        field = np.full(nx * ny, cap)
        a = self._aabb.reshape(-1, 4)
        i0 = np.clip(np.floor((a[:, 0] - cap - x0) / h), 0, nx - 1).astype(np.int64)
        i1 = np.clip(np.ceil((a[:, 1] + cap - x0) / h), 0, nx - 1).astype(np.int64)
        j0 = np.clip(np.floor((a[:, 2] - cap - y0) / h), 0, ny - 1).astype(np.int64)
        j1 = np.clip(np.ceil((a[:, 3] + cap - y0) / h), 0, ny - 1).astype(np.int64)
        ci, cj = i1 - i0 + 1, j1 - j0 + 1
        sizes = ci * cj
        box = np.repeat(np.arange(len(sizes)), sizes)
        k = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        ii = i0[box] + k % ci[box]
        jj = j0[box] + k // ci[box]
        d = _box_sdf(x0 + ii * h - self.center[box, 0], y0 + jj * h - self.center[box, 1],
                     self.cos[box], self.sin[box], self.half[box, 0], self.half[box, 1])
        np.minimum.at(field, jj * nx + ii, d)
        self._extend_lattice(field, x0, y0, h, nx, ny, cap)
        self._lat = _Lattice(x0, y0, h, nx, ny, h * math.sqrt(2.0) / 2.0 + 1e-12, field.tolist())
        self._lat_field = (x0, y0, h, field.reshape(ny, nx))
        self._lat_cap = cap

    def free_field(self, resolution: float):
        if self._lat is not None and self._lat_cap >= self.clearance + 0.1:
            return self._lat_field  # exact (capped well above the clearance) at a finer lattice
        return super().free_field(resolution)

    def _lat_d(self, x: float, y: float) -> float:
        x0, y0, h, nx, ny, _, vals = self._lat
        i = min(max(int((x - x0) / h + 0.5), 0), nx - 1)
        j = min(max(int((y - y0) / h + 0.5), 0), ny - 1)
        return vals[j * nx + i]

    def point_free(self, x: float, y: float) -> bool:
        if self._lat is None:
            return super().point_free(x, y)
        x0, x1, y0, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            self.point_checks += 1
            return False
        d, e, r = self._lat_d(x, y), self._lat.slack, self.clearance
        if d - e >= r:
            self.point_checks += 1
            return True
        if d + e < r - EPS:
            self.point_checks += 1
            return False
        return super().point_free(x, y)

    def segment_free(self, a, b) -> bool:
        """Exact, by sphere tracing on the lattice bounds from both ends; undecided segments take the
        exact test (on the boxes near the segment only)."""
        if self._lat is None:
            return super().segment_free(a, b)
        ax, ay = float(a[0]), float(a[1])
        bx, by = float(b[0]), float(b[1])
        x0, x1, y0, y1 = self.bounds
        self.segment_checks += 1
        if not (x0 <= ax <= x1 and y0 <= ay <= y1 and x0 <= bx <= x1 and y0 <= by <= y1):
            return False
        e, r = self._lat.slack, self.clearance
        dx, dy = bx - ax, by - ay
        length = math.hypot(dx, dy)
        lo, hi = 0.0, length            # [lo, hi] is the part not yet proven free
        stuck_lo = stuck_hi = False
        for _ in range(24):
            if not stuck_lo:
                t = lo / length if length > 0 else 0.0
                d = self._lat_d(ax + t * dx, ay + t * dy)
                if d + e < r - EPS:
                    return False                  # this point of the segment is not free
                step = d - e - r                  # every point this close is free
                if step < 0.01:
                    stuck_lo = True
                else:
                    lo += step
            if lo >= hi:
                return True
            if not stuck_hi:
                t = hi / length if length > 0 else 0.0
                d = self._lat_d(ax + t * dx, ay + t * dy)
                if d + e < r - EPS:
                    return False
                step = d - e - r
                if step < 0.01:
                    stuck_hi = True
                else:
                    hi -= step
            if lo >= hi:
                return True
            if stuck_lo and stuck_hi:
                break
        # exact test of the undecided part against the boxes whose inflated bounds it touches
        pa = np.array([[ax + dx * lo / length, ay + dy * lo / length]]) if length > 0 else np.array([[ax, ay]])
        pb = np.array([[ax + dx * hi / length, ay + dy * hi / length]]) if length > 0 else np.array([[bx, by]])
        near = ((self._aabb[:, 0] - r <= max(pa[0, 0], pb[0, 0])) & (self._aabb[:, 1] + r >= min(pa[0, 0], pb[0, 0])) &
                (self._aabb[:, 2] - r <= max(pa[0, 1], pb[0, 1])) & (self._aabb[:, 3] + r >= min(pa[0, 1], pb[0, 1])))
        idx = np.flatnonzero(near)
        if len(idx) > 8:
            if not np.all(self.segment_distances(pa, pb, idx) >= r - EPS):
                return False
        elif len(idx):
            ax, ay, bx, by = float(pa[0, 0]), float(pa[0, 1]), float(pb[0, 0]), float(pb[0, 1])
            if not all(self._seg_box_distance(ax, ay, bx, by, i) >= r - EPS for i in idx.tolist()):
                return False
        return self._others_clear(pa, pb)

    def _seg_box_distance(self, ax: float, ay: float, bx: float, by: float, i: int) -> float:
        """Scalar :meth:`segment_distances` for one segment and one box (few boxes: cheaper than numpy)."""
        c, s = self._cs[i]
        cx, cy, hx, hy = self._ch[i]
        ux, uy = ax - cx, ay - cy
        vx, vy = bx - cx, by - cy
        lax, lay = c * ux + s * uy, -s * ux + c * uy
        lbx, lby = c * vx + s * vy, -s * vx + c * vy
        dx, dy = lbx - lax, lby - lay
        t0, t1 = 0.0, 1.0
        for p0, dd, h in ((lax, dx, hx), (lay, dy, hy)):
            if dd == 0.0:
                if abs(p0) > h:
                    t0, t1 = 1.0, 0.0
                    break
            else:
                ta, tb = (-h - p0) / dd, (h - p0) / dd
                if ta > tb:
                    ta, tb = tb, ta
                t0, t1 = max(t0, ta), min(t1, tb)
                if t0 > t1:
                    break
        if t0 <= t1:
            return 0.0
        best = min(math.hypot(max(abs(lax) - hx, 0.0), max(abs(lay) - hy, 0.0)),
                   math.hypot(max(abs(lbx) - hx, 0.0), max(abs(lby) - hy, 0.0)))
        dd2 = dx * dx + dy * dy
        for qx, qy in ((hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)):
            t = 0.0 if dd2 == 0.0 else min(max(((qx - lax) * dx + (qy - lay) * dy) / dd2, 0.0), 1.0)
            best = min(best, math.hypot(qx - lax - t * dx, qy - lay - t * dy))
        return best

    def _others_clear(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Exact test of a segment against the obstacles that are not boxes (none here)."""
        return True

    def _extend_lattice(self, field, x0, y0, h, nx, ny, cap) -> None:
        """Lower the lattice's distances for obstacles that are not boxes (none here)."""

    def _box_distances(self, pts: np.ndarray) -> np.ndarray:
        """Signed distance (N, M) from points to every box (negative inside)."""
        d = pts[:, None, :] - self.center[None, :, :]
        return _box_sdf(d[..., 0], d[..., 1], self.cos, self.sin, self.half[:, 0], self.half[:, 1])

    def distance(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        if len(self.names) == 0:
            return np.full(len(pts), np.inf)
        return self._box_distances(pts).min(axis=1)

    def segment_distances(self, a: np.ndarray, b: np.ndarray, idx=None) -> np.ndarray:
        """Distance (N, M) from every segment a[i]→b[i] to every box (or the boxes ``idx``)."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        boxes = np.arange(len(self.names)) if idx is None else np.asarray(idx)
        seg = np.repeat(np.arange(len(a)), len(boxes))
        return self.pair_distances(a[seg], b[seg], np.tile(boxes, len(a))).reshape(len(a), len(boxes))

    def pair_distances(self, a: np.ndarray, b: np.ndarray, box: np.ndarray) -> np.ndarray:
        """Distance from segment a[k]→b[k] to box ``box[k]`` (0 when they intersect), flat over pairs.

        Two disjoint convex polygons are closest at a vertex of one of them, so the distance is the
        minimum over the segment's endpoints against the box and the box's corners against the
        segment; intersection is a slab (Liang–Barsky) test in the box's frame.
        """
        c, s = self.cos[box], self.sin[box]
        hx, hy = self.half[box, 0], self.half[box, 1]
        ux, uy = a[:, 0] - self.center[box, 0], a[:, 1] - self.center[box, 1]
        vx, vy = b[:, 0] - self.center[box, 0], b[:, 1] - self.center[box, 1]
        ax, ay = c * ux + s * uy, -s * ux + c * uy
        bx, by = c * vx + s * vy, -s * vx + c * vy
        dx, dy = bx - ax, by - ay
        t0 = np.zeros(len(box))
        t1 = np.ones(len(box))
        with np.errstate(divide="ignore", invalid="ignore"):
            for p0, dd, h in ((ax, dx, hx), (ay, dy, hy)):  # the two slab axes, not obstacles
                lo = (-h - p0) / dd
                hi = (h - p0) / dd
                par = dd == 0.0
                inside = np.abs(p0) <= h
                t0 = np.maximum(t0, np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(lo, hi)))
                t1 = np.minimum(t1, np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(lo, hi)))
        hit = t0 <= t1
        dist = np.minimum(np.hypot(np.maximum(np.abs(ax) - hx, 0.0), np.maximum(np.abs(ay) - hy, 0.0)),
                          np.hypot(np.maximum(np.abs(bx) - hx, 0.0), np.maximum(np.abs(by) - hy, 0.0)))
        dd2 = dx * dx + dy * dy
        safe = np.where(dd2 > 0.0, dd2, 1.0)
        for sx, sy in ((1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)):  # the 4 corners
            qx, qy = sx * hx, sy * hy
            t = np.clip(((qx - ax) * dx + (qy - ay) * dy) / safe, 0.0, 1.0) * (dd2 > 0.0)
            dist = np.minimum(dist, np.hypot(qx - ax - t * dx, qy - ay - t * dy))
        return np.where(hit, 0.0, dist)

    def _segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Broad phase (segment bounds vs inflated box bounds), then the exact test on the pairs left."""
        out = np.ones(len(a), dtype=bool)
        if len(self.names) == 0 or len(a) == 0:
            return out
        r = self.clearance
        chunk = max(1, 400000 // len(self.names))
        for s0 in range(0, len(a), chunk):  # memory bound on huge batches only
            pa, pb = a[s0:s0 + chunk], b[s0:s0 + chunk]
            lo = np.minimum(pa, pb)
            hi = np.maximum(pa, pb)
            box = self._aabb
            near = ((lo[:, 0:1] <= box[None, :, 1] + r) & (hi[:, 0:1] >= box[None, :, 0] - r) &
                    (lo[:, 1:2] <= box[None, :, 3] + r) & (hi[:, 1:2] >= box[None, :, 2] - r))
            seg, bi = np.nonzero(near)
            if len(seg):
                bad = self.pair_distances(pa[seg], pb[seg], bi) < r - EPS
                out[s0 + np.unique(seg[bad])] = False
        return out

    def obstacle_at(self, x: float, y: float, margin: float = 0.0) -> Optional[str]:
        if not self.names:
            return None
        d = self._box_distances(np.array([[x, y]], dtype=float))[0]
        i = int(np.argmin(d))
        return self.names[i] if d[i] <= margin else None


# --- occupancy grid --------------------------------------------------------------------------------

class GridChecker(CollisionChecker):
    """An occupancy grid inflated by the clearance.

    A cell is an obstacle when its value is >= ``occupied_value`` (or unknown, −1, when
    ``unknown_is_obstacle``). A cell's clearance is the Euclidean distance from its centre to the
    nearest obstacle cell's centre minus half a cell; a cell is *inflated* when that is below the
    clearance. A point is free when its cell is neither an obstacle nor inflated; a segment is free
    when every cell it passes through is (an exact grid traversal, not sampling).
    """

    def __init__(self, grid, clearance: float = 0.3, bounds: Optional[Sequence[float]] = None,
                 occupied_value: int = 65, unknown_is_obstacle: bool = True):
        from scipy.ndimage import distance_transform_edt

        self.grid = grid
        data = np.asarray(grid.data)
        self.res = float(grid.resolution)
        self.ox, self.oy, self.oyaw = (float(v) for v in grid.origin)
        self.h, self.w = data.shape
        ext = (self.ox, self.ox + self.w * self.res, self.oy, self.oy + self.h * self.res)
        if abs(self.oyaw) > 1e-12:
            c = np.array([[0, 0], [self.w, 0], [0, self.h], [self.w, self.h]], float) * self.res
            cs, sn = math.cos(self.oyaw), math.sin(self.oyaw)
            wc = c @ np.array([[cs, sn], [-sn, cs]]) + (self.ox, self.oy)
            ext = (wc[:, 0].min(), wc[:, 0].max(), wc[:, 1].min(), wc[:, 1].max())
        if bounds is not None:
            ext = (max(ext[0], bounds[0]), min(ext[1], bounds[1]), max(ext[2], bounds[2]), min(ext[3], bounds[3]))
        super().__init__(clearance, ext)
        self.occupied_value = occupied_value
        self.unknown_is_obstacle = unknown_is_obstacle
        occ = data >= occupied_value
        self.unknown = data < 0
        if unknown_is_obstacle:
            occ |= self.unknown
        self.occupied = occ
        if occ.any():
            self.cell_clearance = distance_transform_edt(~occ) * self.res - 0.5 * self.res
            self.cell_clearance[occ] = 0.0
        else:
            self.cell_clearance = np.full(occ.shape, np.inf)
        self.blocked = occ | (self.cell_clearance < self.clearance - EPS)

    def with_clearance(self, clearance: float) -> "GridChecker":
        return GridChecker(self.grid, clearance, self.bounds, self.occupied_value, self.unknown_is_obstacle)

    def _to_grid(self, pts: np.ndarray) -> np.ndarray:
        """World points → continuous grid coordinates (in cells, (0, 0) the lower-left corner)."""
        d = pts - (self.ox, self.oy)
        if abs(self.oyaw) > 1e-12:
            c, s = math.cos(self.oyaw), math.sin(self.oyaw)
            d = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])
        return d / self.res

    def _cells(self, g: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        i = np.floor(g[:, 0]).astype(int)
        j = np.floor(g[:, 1]).astype(int)
        inside = (i >= 0) & (i < self.w) & (j >= 0) & (j < self.h)
        return np.clip(i, 0, self.w - 1), np.clip(j, 0, self.h - 1), inside

    def distance(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        i, j, inside = self._cells(self._to_grid(pts))
        return np.where(inside, self.cell_clearance[j, i], 0.0)

    def _segment_cells(self, ga: np.ndarray, gb: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every cell whose interior the segment (grid coordinates) crosses, plus its end cells."""
        d = gb - ga
        ts = [np.array([0.0, 1.0])]
        for ax in (0, 1):
            if d[ax] != 0.0:
                lo, hi = sorted((ga[ax], gb[ax]))
                lines = np.arange(math.ceil(lo), math.floor(hi) + 1, dtype=float)
                ts.append((lines - ga[ax]) / d[ax])
        t = np.unique(np.clip(np.concatenate(ts), 0.0, 1.0))
        mids = np.concatenate([[0.0], 0.5 * (t[:-1] + t[1:]), [1.0]])
        return self._cells(ga + mids[:, None] * d)

    def _segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        ga, gb = self._to_grid(a), self._to_grid(b)
        out = np.empty(len(a), dtype=bool)
        for k in range(len(a)):  # per segment; the cells of one segment are vectorized
            i, j, inside = self._segment_cells(ga[k], gb[k])
            out[k] = bool(inside.all() and not self.blocked[j, i].any())
        return out

    def obstacle_at(self, x: float, y: float, margin: float = 0.0) -> Optional[str]:
        d = float(self.distance(np.array([[x, y]]))[0])
        if d > margin:
            return None
        i, j, inside = self._cells(self._to_grid(np.array([[x, y]])))
        if not inside[0]:
            return "outside the map"
        cell = f"({int(i[0])}, {int(j[0])})"
        if self.occupied[j[0], i[0]]:
            if self.unknown[j[0], i[0]]:
                return f"unknown map cell {cell} (unmapped space counts as an obstacle)"
            return f"occupied map cell {cell}"
        return f"map obstacle near cell {cell}"


class CompositeChecker(CollisionChecker):
    """Free only where every member checker is free (e.g. a map plus virtual obstacles)."""

    def __init__(self, members: Sequence[CollisionChecker]):
        if not members:
            raise ValueError("CompositeChecker needs at least one checker")
        b = [m.bounds for m in members]
        bounds = (max(v[0] for v in b), min(v[1] for v in b), max(v[2] for v in b), min(v[3] for v in b))
        super().__init__(members[0].clearance, bounds)
        self.members = [m.with_clearance(self.clearance) for m in members]

    def with_clearance(self, clearance: float) -> "CompositeChecker":
        return CompositeChecker([m.with_clearance(clearance) for m in self.members])

    def distance(self, pts: np.ndarray) -> np.ndarray:
        return np.min([m.distance(pts) for m in self.members], axis=0)

    def _segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        ok = np.ones(len(a), dtype=bool)
        for m in self.members:
            idx = np.flatnonzero(ok)
            if len(idx):
                ok[idx] = m._segments_clear(a[idx], b[idx])
        return ok

    def obstacle_at(self, x: float, y: float, margin: float = 0.0) -> Optional[str]:
        for m in self.members:
            name = m.obstacle_at(x, y, margin)
            if name:
                return name
        return None


class ShapeChecker(BoxChecker):
    """:class:`BoxChecker` plus exact circles (cylinders, spheres) and polygons (meshes, tilted
    elements; holes allowed): a circle's clearance is |p − c| − r, a polygon's the distance to its
    nearest edge (negative inside, by even-odd parity over its rings)."""

    def __init__(self, world: World, clearance: float = 0.3, bounds: Optional[Sequence[float]] = None,
                 lattice: Optional[float] = 0.05):
        self.cc = np.array([(c.cx, c.cy) for c in world.circles], float).reshape(-1, 2)
        self.cr = np.array([c.radius for c in world.circles], float)
        ea, eb, owner = [], [], []
        for k, p in enumerate(world.polygons):
            for ring in p.rings():
                ea.append(ring)
                eb.append(np.roll(ring, -1, axis=0))
                owner.append(np.full(len(ring), k))
        self.ea = np.concatenate(ea) if ea else np.zeros((0, 2))
        self.eb = np.concatenate(eb) if eb else np.zeros((0, 2))
        self.owner = np.concatenate(owner) if owner else np.zeros(0, int)
        self.poly_aabb = np.array([p.aabb() for p in world.polygons], float).reshape(-1, 4)
        self.other_names = [c.name for c in world.circles] + [p.name for p in world.polygons]
        super().__init__(world, clearance, bounds, lattice)

    def _circle_d(self, pts: np.ndarray) -> np.ndarray:
        return np.hypot(pts[:, None, 0] - self.cc[None, :, 0], pts[:, None, 1] - self.cc[None, :, 1]) - self.cr

    def _polygon_d(self, pts: np.ndarray, which=None) -> np.ndarray:
        """Signed distance (N, P) to every polygon (or the polygons ``which``)."""
        P = len(self.poly_aabb)
        which = np.arange(P) if which is None else np.asarray(which)
        out = np.full((len(pts), len(which)), np.inf)
        for col, k in enumerate(which.tolist()):
            e = self.owner == k
            a, b = self.ea[e], self.eb[e]
            px, py = pts[:, 0:1], pts[:, 1:2]
            d = _point_segment(px, py, a[:, 0], a[:, 1], b[:, 0], b[:, 1]).min(axis=1)
            up = (a[:, 1] > py) != (b[:, 1] > py)
            with np.errstate(divide="ignore", invalid="ignore"):
                xi = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
            inside = np.count_nonzero(up & (xi > px), axis=1) % 2 == 1
            out[:, col] = np.where(inside, -d, d)
        return out

    def _all_d(self, pts: np.ndarray) -> np.ndarray:
        parts = []
        if len(self.names):
            parts.append(self._box_distances(pts))
        if len(self.cr):
            parts.append(self._circle_d(pts))
        if len(self.poly_aabb):
            parts.append(self._polygon_d(pts))
        return np.concatenate(parts, axis=1) if parts else np.full((len(pts), 0), np.inf)

    def distance(self, pts: np.ndarray) -> np.ndarray:
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        d = self._all_d(pts)
        return d.min(axis=1) if d.shape[1] else np.full(len(pts), np.inf)

    def _extend_lattice(self, field, x0, y0, h, nx, ny, cap) -> None:
        aabbs = [c.aabb() for c in self.world.circles] + [p.aabb() for p in self.world.polygons]
        for k, (ax0, ax1, ay0, ay1) in enumerate(aabbs):      # construction only; a few shapes
            i = np.arange(max(0, int((ax0 - cap - x0) / h)), min(nx, int(math.ceil((ax1 + cap - x0) / h)) + 1))
            j = np.arange(max(0, int((ay0 - cap - y0) / h)), min(ny, int(math.ceil((ay1 + cap - y0) / h)) + 1))
            if not len(i) or not len(j):
                continue
            gi, gj = np.meshgrid(i, j)
            pts = np.column_stack([x0 + gi.ravel() * h, y0 + gj.ravel() * h])
            if k < len(self.cr):
                d = np.hypot(pts[:, 0] - self.cc[k, 0], pts[:, 1] - self.cc[k, 1]) - self.cr[k]
            else:
                d = self._polygon_d(pts, [k - len(self.cr)])[:, 0]
            flat = gj.ravel() * nx + gi.ravel()
            field[flat] = np.minimum(field[flat], d)

    def _others_clear(self, a: np.ndarray, b: np.ndarray) -> bool:
        return bool(self._others_segments_clear(a, b)[0])

    def _others_segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(N,) True where segment a[i]→b[i] keeps the clearance from every circle and polygon."""
        r = self.clearance
        ok = np.ones(len(a), dtype=bool)
        if len(self.cr):
            d = _point_segment(self.cc[None, :, 0], self.cc[None, :, 1], a[:, 0:1], a[:, 1:2], b[:, 0:1], b[:, 1:2])
            ok &= np.all(d - self.cr[None, :] >= r - EPS, axis=1)
        if len(self.poly_aabb) and ok.any():
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            pb = self.poly_aabb
            near = ((lo[:, 0:1] <= pb[None, :, 1] + r) & (hi[:, 0:1] >= pb[None, :, 0] - r) &
                    (lo[:, 1:2] <= pb[None, :, 3] + r) & (hi[:, 1:2] >= pb[None, :, 2] - r)) & ok[:, None]
            for k in np.flatnonzero(near.any(axis=0)).tolist():
                seg = np.flatnonzero(near[:, k])
                sa, sb = a[seg], b[seg]
                inside = self._polygon_d(sa, [k])[:, 0] < r - EPS
                e = self.owner == k
                ea, eb = self.ea[e][None], self.eb[e][None]
                ax, ay, bx, by = sa[:, 0:1], sa[:, 1:2], sb[:, 0:1], sb[:, 1:2]
                cx, cy, dx, dy = ea[..., 0], ea[..., 1], eb[..., 0], eb[..., 1]
                cross = _segments_cross(ax, ay, bx, by, cx, cy, dx, dy).any(axis=1)
                d = np.minimum(np.minimum(_point_segment(ax, ay, cx, cy, dx, dy), _point_segment(bx, by, cx, cy, dx, dy)),
                               np.minimum(_point_segment(cx, cy, ax, ay, bx, by), _point_segment(dx, dy, ax, ay, bx, by)))
                bad = inside | cross | (d.min(axis=1) < r - EPS)
                ok[seg[bad]] = False
        return ok

    def _segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        ok = super()._segments_clear(a, b) if len(self.names) else np.ones(len(a), dtype=bool)
        idx = np.flatnonzero(ok)
        if len(idx):
            ok[idx] = self._others_segments_clear(a[idx], b[idx])
        return ok

    def obstacle_at(self, x: float, y: float, margin: float = 0.0) -> Optional[str]:
        d = self._all_d(np.array([[x, y]], dtype=float))[0]
        if not len(d):
            return None
        i = int(np.argmin(d))
        return (self.names + self.other_names)[i] if d[i] <= margin else None


def exact_checker(world: World, clearance: float = 0.3, bounds: Optional[Sequence[float]] = None,
                  lattice: Optional[float] = 0.05) -> BoxChecker:
    """The exact checker for a world: the fast :class:`BoxChecker` when it holds only boxes."""
    cls = BoxChecker if world.boxes_only else ShapeChecker
    return cls(world, clearance, bounds, lattice)
