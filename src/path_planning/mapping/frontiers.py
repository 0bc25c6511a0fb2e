"""Frontier exploration, explore_lite's way (hrnr/m-explore's ``frontier_search.cpp``), for one or
several robots on one shared map. ROS-free.

* A search from the robots' cells over free cells (breadth-first in spirit; run as Dijkstra with
  8-neighbour steps of one cell or one diagonal, so ``distance`` is the length in m of the shortest
  free-cell path, not the straight line explore_lite takes).
* A frontier cell is an unknown cell with a reached free 4-neighbour; frontier cells are grouped by
  8-connectivity; groups smaller than ``min_frontier_size`` (m, cells × resolution) are dropped.
* cost = ``potential_scale`` · distance − ``gain_scale`` · size (both in m; explore_lite multiplies
  its distance, already in m, by the resolution once more — a quirk we do not copy).
* Each frontier carries a goal a robot can be sent to: its cell nearest to its centroid that is
  outside the planner's inflation (unknown counted free, as a planner with allow_unknown sees it),
  else such a reached free cell within ``goal_reach`` of the frontier; none → the frontier is
  listed as unreachable and never assigned.
* :func:`assign` hands the robots frontiers greedily by cost, never two robots to goals closer
  than ``separation``, never a goal near a blacklisted one.
* :func:`return_goal` (with ``return_when_lost`` set): a robot the mapper has lost for that many m
  goes back to where its scans last matched the map. Exploring, it sees only what the map lacks,
  so it could stay lost for good (in one run from 28 s to the end, its walls 0.15 m off); back
  there it can relocalize.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy.ndimage import label
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from path_planning.errors import MapError, ParamError
from path_planning.collision import GridChecker
from path_planning.mapio import OccupancyGrid

Point = Tuple[float, float]


@dataclass(frozen=True)
class FrontierParams:
    potential_scale: float = 3.0     # explore_lite's default
    gain_scale: float = 1.0          # explore_lite's default
    min_frontier_size: float = 0.5   # m, explore_lite's default
    clearance: float = 0.3           # m, the planner's: goals outside its inflation
    goal_reach: float = 1.0          # m, how far from its frontier a goal may be
    separation: float = 1.0          # m, two robots' goals at least this far apart
    blacklist_radius: float = 0.5    # m, a frontier whose goal is this close to a blacklisted one is skipped
    free_value: int = 25             # cells 0..free_value are free (map_saver's threshold)
    region: Optional[Tuple[float, float, float, float]] = None   # explore only inside [x0, x1, y0, y1]
    return_when_lost: float = 0.0    # m a robot has driven lost (the mapper's ~scans: its matches
                                     # untrusted) before it is sent back, once per loss, to where its scans
                                     # last matched the map, to relocalize there; 0: never (the default,
                                     # while a relocalization can still be wrong: bench/results/exploration.md)

    def __post_init__(self):
        for name in ("potential_scale", "gain_scale", "min_frontier_size", "clearance", "goal_reach",
                     "separation", "blacklist_radius", "return_when_lost"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ParamError(f"frontier parameter {name}={v!r} must be a finite number >= 0")
        if self.region is not None:
            r = tuple(float(v) for v in self.region)
            if len(r) != 4 or not (r[0] < r[1] and r[2] < r[3]):
                raise ParamError(f"frontier region {self.region!r} must be [x_min, x_max, y_min, y_max]")


@dataclass
class Frontier:
    cells: np.ndarray                         # (K, 2) cell indices (i, j)
    size: float                               # m: cells × resolution
    centroid: Point
    goal: Optional[Point]                     # None: no cell to send a robot to
    distance: Dict[str, float] = field(default_factory=dict)   # m, per robot (inf: not reached)

    def cost(self, robot: str, p: FrontierParams) -> float:
        return p.potential_scale * self.distance.get(robot, math.inf) - p.gain_scale * self.size


class FrontierMap:
    """The frontiers of ``grid`` as seen from the robots' positions ``{name: (x, y)}``."""

    def __init__(self, grid: OccupancyGrid, robots: Dict[str, Sequence[float]], params: FrontierParams = FrontierParams()):
        if abs(grid.origin[2]) > 1e-9:
            raise MapError("frontier search needs a map with an unrotated origin")
        self.grid, self.params = grid, params
        self.res = float(grid.resolution)
        self.ox, self.oy = float(grid.origin[0]), float(grid.origin[1])
        data = np.asarray(grid.data)
        h, w = data.shape
        inside = np.ones((h, w), dtype=bool)
        if params.region is not None:
            xs, ys = self.centres(np.arange(w), np.arange(h))
            x0, x1, y0, y1 = params.region
            inside = ((ys >= y0) & (ys <= y1))[:, None] & ((xs >= x0) & (xs <= x1))[None, :]
        self.free = (data >= 0) & (data <= params.free_value)   # searched everywhere: a robot may stand outside
        self.unknown = (data < 0) & inside                       # frontiers only inside the region
        self.goal_ok = ~GridChecker(grid, params.clearance, unknown_is_obstacle=False).blocked & inside
        self.start_cells: Dict[str, Optional[Tuple[int, int]]] = {}
        self.dist: Dict[str, np.ndarray] = {}
        self._search(robots)
        self.frontiers, self.unreachable = self._group()

    # -- geometry ------------------------------------------------------------------------------------
    def centres(self, i, j):
        """(x, y) of the centres of cells (i, j)."""
        return self.ox + self.res * (np.asarray(i) + 0.5), self.oy + self.res * (np.asarray(j) + 0.5)

    def cell_of(self, xy) -> Tuple[int, int]:
        return int(math.floor((xy[0] - self.ox) / self.res)), int(math.floor((xy[1] - self.oy) / self.res))

    def _start_cell(self, xy) -> Optional[Tuple[int, int]]:
        """The robot's cell, or the nearest free cell within 0.5 m (a robot on a cell the map calls
        occupied or unknown: explore_lite's nearestCell)."""
        i, j = self.cell_of(xy)
        h, w = self.free.shape
        r = int(math.ceil(0.5 / self.res))
        i0, i1, j0, j1 = max(i - r, 0), min(i + r + 1, w), max(j - r, 0), min(j + r + 1, h)
        if i0 >= i1 or j0 >= j1:
            return None
        jj, ii = np.nonzero(self.free[j0:j1, i0:i1])
        if not len(ii):
            return None
        d = (ii + i0 - i) ** 2 + (jj + j0 - j) ** 2
        k = int(np.argmin(d))
        return int(ii[k] + i0), int(jj[k] + j0)

    def path_distance(self, robot: str, xy: Point, reach: int = 2) -> float:
        """m of the shortest free-cell path from ``robot`` to ``xy``: to a reached cell within ``reach``
        cells of it (a frontier goal is on an unknown cell), then straight on; inf when none is. A
        robot driving round a wall gets closer along it while the straight line grows."""
        dist = self.dist.get(robot)
        if dist is None:
            return math.inf
        i, j = self.cell_of(xy)
        h, w = dist.shape
        i0, i1, j0, j1 = max(i - reach, 0), min(i + reach + 1, w), max(j - reach, 0), min(j + reach + 1, h)
        if i0 >= i1 or j0 >= j1:
            return math.inf
        cx, cy = self.centres(np.arange(i0, i1), np.arange(j0, j1))
        d = dist[j0:j1, i0:i1] + np.hypot(cx[None, :] - xy[0], cy[:, None] - xy[1])
        return float(d.min())

    # -- the search ----------------------------------------------------------------------------------
    def _search(self, robots) -> None:
        h, w = self.free.shape
        idx = np.flatnonzero(self.free.ravel())
        node = np.full(h * w, -1, dtype=np.int64)
        node[idx] = np.arange(len(idx))
        rows, cols, wts = [], [], []
        jj, ii = np.divmod(idx, w)
        for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
            ni, nj = ii + di, jj + dj
            ok = (ni >= 0) & (ni < w) & (nj >= 0) & (nj < h)
            a = np.flatnonzero(ok)
            b = node[nj[ok] * w + ni[ok]]
            keep = b >= 0
            rows.append(a[keep])
            cols.append(b[keep])
            wts.append(np.full(int(keep.sum()), self.res * math.hypot(di, dj)))
        n = len(idx)
        graph = coo_matrix((np.concatenate(wts), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
        names, sources = [], []
        for name, xy in robots.items():
            cell = self._start_cell(xy)
            self.start_cells[name] = cell
            if cell is not None:
                names.append(name)
                sources.append(int(node[cell[1] * w + cell[0]]))
        self.reached = np.zeros((h, w), dtype=bool)
        if not sources:
            return
        d = np.atleast_2d(dijkstra(graph, directed=False, indices=sources))
        for name, row in zip(names, d):
            full = np.full(h * w, np.inf)
            full[idx] = row
            self.dist[name] = full.reshape(h, w)
            self.reached |= np.isfinite(self.dist[name])

    def _group(self) -> Tuple[List[Frontier], List[Frontier]]:
        reached = self.reached
        nb = np.zeros_like(reached)
        nb[1:, :] |= reached[:-1, :]
        nb[:-1, :] |= reached[1:, :]
        nb[:, 1:] |= reached[:, :-1]
        nb[:, :-1] |= reached[:, 1:]
        cells = self.unknown & nb
        labels, n = label(cells, structure=np.ones((3, 3), dtype=int))
        good, bad = [], []
        if n == 0:
            return good, bad
        jj, ii = np.nonzero(labels)
        order = np.argsort(labels[jj, ii], kind="stable")
        jj, ii = jj[order], ii[order]
        splits = np.flatnonzero(np.diff(labels[jj, ii])) + 1
        for cj, ci in zip(np.split(jj, splits), np.split(ii, splits)):
            size = len(ci) * self.res
            if size < self.params.min_frontier_size:
                continue
            xs, ys = self.centres(ci, cj)
            f = Frontier(np.column_stack([ci, cj]), size, (float(xs.mean()), float(ys.mean())), None)
            for name, dist in self.dist.items():
                f.distance[name] = self._frontier_distance(dist, ci, cj)
            f.goal = self._goal(f, ci, cj, xs, ys)
            (good if f.goal is not None else bad).append(f)
        return good, bad

    def _frontier_distance(self, dist: np.ndarray, ci, cj) -> float:
        """Path length to the frontier: the least distance of a free 4-neighbour of its cells, + 1 cell."""
        h, w = dist.shape
        best = np.inf
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            ni, nj = ci + di, cj + dj
            ok = (ni >= 0) & (ni < w) & (nj >= 0) & (nj < h)
            if ok.any():
                best = min(best, float(dist[nj[ok], ni[ok]].min()))
        return best + self.res

    def _goal(self, f: Frontier, ci, cj, xs, ys) -> Optional[Point]:
        cx, cy = f.centroid
        ok = self.goal_ok[cj, ci]
        if ok.any():
            k = int(np.argmin(np.where(ok, (xs - cx) ** 2 + (ys - cy) ** 2, np.inf)))
            return float(xs[k]), float(ys[k])
        r = int(math.ceil(self.params.goal_reach / self.res))
        h, w = self.free.shape
        i0, i1 = max(int(ci.min()) - r, 0), min(int(ci.max()) + r + 1, w)
        j0, j1 = max(int(cj.min()) - r, 0), min(int(cj.max()) + r + 1, h)
        cand = self.reached[j0:j1, i0:i1] & self.goal_ok[j0:j1, i0:i1]   # goal_ok: inside the region
        vj, vi = np.nonzero(cand)
        if not len(vi):
            return None
        gx, gy = self.centres(vi + i0, vj + j0)
        near = np.min(np.hypot(gx[:, None] - xs[None, :], gy[:, None] - ys[None, :]), axis=1)
        within = near <= self.params.goal_reach + 1e-9
        if not within.any():
            return None
        score = np.where(within, np.hypot(gx - cx, gy - cy), np.inf)
        k = int(np.argmin(score))
        return float(gx[k]), float(gy[k])


def _near(p: Point, pts: Sequence[Point], radius: float) -> bool:
    return any(math.hypot(p[0] - q[0], p[1] - q[1]) < radius for q in pts)


def assign(fmap: FrontierMap, robots: Sequence[str], kept: Dict[str, Point], blacklist: Sequence[Point],
           params: FrontierParams) -> Dict[str, Frontier]:
    """Frontiers for ``robots`` (those needing a goal), cheapest pair first, never within
    ``separation`` of another robot's goal (``kept``: goals robots keep) nor near a blacklisted goal."""
    taken = list(kept.values())
    pairs = []
    for f in fmap.frontiers:
        if _near(f.goal, blacklist, params.blacklist_radius):
            continue
        for r in robots:
            c = f.cost(r, params)
            if math.isfinite(c):
                pairs.append((c, r, f))
    pairs.sort(key=lambda t: (t[0], t[1]))
    out: Dict[str, Frontier] = {}
    for c, r, f in pairs:
        if r in out or _near(f.goal, taken, params.separation):
            continue
        out[r] = f
        taken.append(f.goal)
    return out


def return_goal(state: Optional[Mapping], params: FrontierParams, returned: Optional[int]) -> Optional[Point]:
    """Where to send a robot back to relocalize, or None: ``state`` is its entry in the mapper's
    ``~scans`` (``lost``, ``lost_distance``, ``losses``, ``trusted_pose``), ``returned`` the loss
    (``losses``) it was last sent back for: once per loss, after ``return_when_lost`` m."""
    if not params.return_when_lost or not isinstance(state, Mapping) or not state.get("lost"):
        return None
    pose = state.get("trusted_pose")
    if pose is None or state.get("losses") == returned or state.get("lost_distance", 0.0) < params.return_when_lost:
        return None
    return float(pose[0]), float(pose[1])


def goal_distances(fmap: FrontierMap, robot: str, xy: Point, goal: Point) -> Tuple[float, float]:
    """How far ``robot`` at ``xy`` still is from ``goal``, for the progress timeout: along the map's free
    cells (:meth:`FrontierMap.path_distance`; inf where they lead nowhere near it) and in a straight
    line. A robot makes progress while either shrinks: round a wall the path does while the line
    grows; on a way through unknown cells (a planner with allow_unknown) the free cells may lead
    nowhere, or the long way round, while the line shrinks."""
    return fmap.path_distance(robot, goal), math.hypot(xy[0] - goal[0], xy[1] - goal[1])


def closer(distances: Tuple[float, float], best: Tuple[float, float],
           step: float = 0.1) -> Optional[Tuple[float, float]]:
    """The new bests when either of :func:`goal_distances` is ``step`` m below its best so far, else None."""
    if not any(d < b - step for d, b in zip(distances, best)):
        return None
    return min(distances[0], best[0]), min(distances[1], best[1])


def open_frontiers(fmap: FrontierMap, blacklist: Sequence[Point], params: FrontierParams) -> List[Frontier]:
    """The frontiers some robot reaches that are not blacklisted: exploration is done when none is left."""
    return [f for f in fmap.frontiers if not _near(f.goal, blacklist, params.blacklist_radius)
            and any(math.isfinite(d) for d in f.distance.values())]


def frontier_near(fmap: FrontierMap, goal: Point, radius: float) -> Optional[Frontier]:
    """The frontier with a cell within ``radius`` of ``goal`` (is a robot's target still a frontier?)."""
    for f in fmap.frontiers + fmap.unreachable:
        xs, ys = fmap.centres(f.cells[:, 0], f.cells[:, 1])
        if np.min(np.hypot(xs - goal[0], ys - goal[1])) <= radius:
            return f
    return None
