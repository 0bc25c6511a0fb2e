"""A planning query seen through a collision checker: start/goal validation, the motion validator
(with the way-out rule for endpoints inside the clearance margin), a coarse feasibility test, and an
incremental nearest-neighbour index."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, NamedTuple, Optional, Sequence, Tuple

import numpy as np
from scipy.ndimage import label
from scipy.spatial import cKDTree

from ..collision import BoxChecker, CollisionChecker
from .result import Status


@dataclass
class Problem:
    """Start, goal and the checker. ``region`` restricts sampling only (default: the bounds)."""

    checker: CollisionChecker
    start: np.ndarray
    goal: np.ndarray
    region: Optional[Tuple[float, float, float, float]] = None
    warnings: List[str] = field(default_factory=list)
    start_in_margin: bool = False
    goal_in_margin: bool = False

    def __post_init__(self):
        self.start = np.asarray(self.start, dtype=float).reshape(2)
        self.goal = np.asarray(self.goal, dtype=float).reshape(2)
        if self.region is None:
            self.region = self.checker.bounds

    # -- validation ------------------------------------------------------------------------------
    def validate(self) -> Tuple[Status, str]:
        """(SUCCESS, "") or an error status with a reason naming the coordinates and the obstacle."""
        c = self.checker
        for which, p, st_bounds, st_coll in (("start", self.start, Status.START_OUT_OF_BOUNDS, Status.START_IN_COLLISION),
                                             ("goal", self.goal, Status.GOAL_OUT_OF_BOUNDS, Status.GOAL_IN_COLLISION)):
            x, y = float(p[0]), float(p[1])
            if not np.all(np.isfinite(p)):
                return st_bounds, f"{which} ({x}, {y}) is not a finite point"
            if not c.in_bounds(p)[0]:
                b = c.bounds
                return st_bounds, (f"{which} ({x:.2f}, {y:.2f}) is outside the bounds "
                                   f"x [{b[0]:g}, {b[1]:g}], y [{b[2]:g}, {b[3]:g}]")
            d = float(c.distance(p[None])[0])
            if d <= 0.0:
                name = c.obstacle_at(x, y) or "an obstacle"
                return st_coll, f"{which} ({x:.2f}, {y:.2f}) is inside {name}"
            if d < c.clearance:
                name = c.obstacle_at(x, y, margin=d + 1e-7) or "an obstacle"
                self.warnings.append(
                    f"{which} ({x:.2f}, {y:.2f}) is {c.clearance - d:.2f} m inside the {c.clearance:.2f} m "
                    f"clearance of {name} ({d:.2f} m from it): the {'first' if which == 'start' else 'last'} "
                    f"edge may only {'increase' if which == 'start' else 'decrease'} the clearance")
                setattr(self, f"{which}_in_margin", True)
        return Status.SUCCESS, ""

    # -- motion validator ------------------------------------------------------------------------
    def _is(self, p: np.ndarray, q: np.ndarray) -> bool:
        return bool(p[0] == q[0] and p[1] == q[1])

    def edge_free(self, a, b) -> bool:
        """Segment a→b valid: free, or an escape from a start/goal inside the margin."""
        if not (self.start_in_margin or self.goal_in_margin):
            return self.checker.segment_free(a, b)
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        for end, flag in ((self.start, self.start_in_margin), (self.goal, self.goal_in_margin)):
            if flag:
                if self._is(a, end) or self._is(b, end):
                    bound = self._escape_bound()
                    if bound is not None and not bound.segment_free(a, b):
                        self.checker.segment_checks += 1
                        return False
                    return self.checker.escape_free(a, b) if self._is(a, end) else self.checker.escape_free(b, a)
        return self.checker.segment_free(a, b)

    def edges_free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Vectorized :meth:`edge_free` over rows."""
        a = np.atleast_2d(np.asarray(a, dtype=float))
        b = np.atleast_2d(np.asarray(b, dtype=float))
        special = np.zeros(len(a), dtype=bool)
        for end, flag in ((self.start, self.start_in_margin), (self.goal, self.goal_in_margin)):
            if flag:
                special |= np.all(a == end, axis=1) | np.all(b == end, axis=1)
        out = np.zeros(len(a), dtype=bool)
        plain = ~special
        if plain.any():
            out[plain] = self.checker.segments_free(a[plain], b[plain])
        rows = np.flatnonzero(special)
        bound = self._escape_bound() if len(rows) > 1 else None
        if bound is not None:
            self.checker.segment_checks += len(rows)
            rows = rows[bound.segments_free(a[rows], b[rows])]   # rejects most ways out in one call
        for i in rows:
            out[i] = self.edge_free(a[i], b[i])
        return out

    def _escape_bound(self) -> Optional[CollisionChecker]:
        """A box world's checker at the clearance of the start/goal inside the margin, less
        escape_free's sampling slack: a way out never comes closer to an obstacle than its endpoint,
        so a segment this checker rejects is no way out — a cheap exact test before the dense one
        (cached; None for grids, whose checker is costly to rebuild)."""
        if not isinstance(self.checker, BoxChecker):
            return None
        if getattr(self, "_escape_checker", None) is None:
            c = self.checker
            d = min(float(c.distance(p[None])[0]) for p, flag in ((self.start, self.start_in_margin),
                                                                  (self.goal, self.goal_in_margin)) if flag)
            self._escape_checker = c.with_clearance(max(d - 0.005, 0.0))
        return self._escape_checker

    # -- feasibility -----------------------------------------------------------------------------
    def disconnected(self, resolution: float = 0.1) -> Optional[str]:
        """A reason if start and goal are provably in different free regions, else None.

        Over-approximates free space on a lattice: a cell counts as free when its centre is at least
        ``clearance − resolution·√2/2`` from obstacles (any free point in the cell implies that, the
        distance being 1-Lipschitz), with the threshold lowered to the start's/goal's own clearance
        when they are inside the margin. If start and goal cells are not 8-connected through such
        cells, no valid path exists.
        """
        c = self.checker
        x0, y0, h, d = c.free_field(resolution)
        thr = c.clearance
        for p, flag in ((self.start, self.start_in_margin), (self.goal, self.goal_in_margin)):
            if flag:
                thr = min(thr, float(c.distance(p[None])[0]))
        cells = []
        for p in (self.start, self.goal):
            i = int(np.clip(np.floor((p[0] - x0) / h + 0.5), 0, d.shape[1] - 1))
            j = int(np.clip(np.floor((p[1] - y0) / h + 0.5), 0, d.shape[0] - 1))
            cells.append((j, i))
        key = ("components", round(thr, 9))
        lab = c._field_cache.get(key)
        if lab is None or lab[cells[0]] == 0 or lab[cells[1]] == 0:
            free = d >= thr - h * math.sqrt(2.0) / 2.0 - 1e-9   # cell = points nearest to a node
            for cell in cells:
                free[cell] = True  # the endpoints themselves are valid configurations
            lab, _ = label(free, structure=np.ones((3, 3), dtype=int))
            if not (self.start_in_margin or self.goal_in_margin):
                c._field_cache[key] = lab  # depends on the checker and the threshold only
        a, b = lab[cells[0]], lab[cells[1]]
        if a != b:
            area = h * h
            return (f"start ({self.start[0]:.2f}, {self.start[1]:.2f}) and goal ({self.goal[0]:.2f}, "
                    f"{self.goal[1]:.2f}) are in different free regions at clearance {c.clearance:.2f} m "
                    f"(the start's region is about {np.count_nonzero(lab == a) * area:.1f} m², the goal's "
                    f"{np.count_nonzero(lab == b) * area:.1f} m²)")
        return None

    def sample(self, rng: np.random.Generator, n: int = 1) -> np.ndarray:
        x0, x1, y0, y1 = self.region
        return np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)])


class _Prefetch(NamedTuple):
    """Static-tree answers for targets[lo:hi], valid while the tree is the one built at ``version``."""

    lo: int
    hi: int
    version: int
    dist: List[float]
    index: List[int]


class NearestIndex:
    """Nearest neighbour among points added one at a time: a static KD-tree rebuilt every ``batch``
    insertions plus a vectorized scan of the (fewer than ``batch``) newest points. No Python loop
    over nodes; each rebuild costs O(n log n), once every ``batch`` insertions.

    When the query points are known in advance (RRT draws its samples up front), ``targets`` lets
    the static tree answer them in vectorized chunks instead of one call per query.
    """

    CHUNK = 128

    def __init__(self, capacity: int = 1024, batch: int = 256, targets: Optional[np.ndarray] = None):
        self.z = np.empty(max(16, capacity), dtype=complex)   # points as x + iy: one-call distances
        self.n = 0
        self.batch = batch
        self.tree: Optional[cKDTree] = None
        self.tree_n = 0
        self.targets = targets
        self._pf = _Prefetch(0, 0, -1, [], [])

    def add(self, p) -> int:
        if self.n == len(self.z):
            self.z = np.concatenate([self.z, np.empty_like(self.z)])
        self.z[self.n] = complex(p[0], p[1])
        self.n += 1
        if self.n - self.tree_n >= self.batch:
            self.tree = cKDTree(self.points)
            self.tree_n = self.n
        return self.n - 1

    def _scan(self, q, best_d: float, best_i: int) -> int:
        if self.n > self.tree_n:
            dist = np.abs(self.z[self.tree_n:self.n] - complex(q[0], q[1]))
            k = int(dist.argmin())
            if dist[k] < best_d:
                return self.tree_n + k
        return best_i

    def nearest(self, q) -> int:
        """Index of the point nearest to q = (x, y)."""
        if self.tree is None:
            return self._scan(q, math.inf, -1)
        d, i = self.tree.query(q)
        return self._scan(q, d, int(i))

    def nearest_target(self, k: int) -> int:
        """:meth:`nearest` for ``targets[k]``."""
        q = self.targets[k]
        if self.tree is None:
            return self._scan(q, math.inf, -1)
        lo, hi, ver, dd, ii = self._pf
        if not (lo <= k < hi and ver == self.tree_n):
            hi = min(len(self.targets), k + self.CHUNK)
            d, i = self.tree.query(self.targets[k:hi])
            lo, ver, dd, ii = k, self.tree_n, d.tolist(), i.tolist()
            self._pf = _Prefetch(lo, hi, ver, dd, ii)
        return self._scan(q, dd[k - lo], ii[k - lo])

    @property
    def points(self) -> np.ndarray:
        z = self.z[:self.n]
        return np.column_stack([z.real, z.imag])
