"""Obstacles the world file lacks, as one robot's laser sees them, plus boxes dropped by hand.

A scan hit that lies farther than ``margin`` from every known wall (and from every other robot)
marks its grid cell; a cell is an obstacle once ``hits`` scans have marked it, and decays when
``clear_after`` scans see through it again (the beam towards it reaches beyond the cell). Boxes
dropped by hand (rviz's "Publish Point" on ``/clicked_point``) stay until cleared. Both come out as
virtual :class:`~path_planning.world.Box` es for the robot's planner, and :meth:`blocking` says
whether a path runs through one of them at the planner's clearance. ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from path_planning.collision import BoxChecker
from path_planning.paramspec import ParamSet, param
from path_planning.world import Box, World

CLICKED_BOX_SIZE = 0.3   # m, side of a box dropped from rviz (the planners' and the simulator's)


@dataclass(frozen=True)
class ObstacleLayerParams(ParamSet):
    """The planner node's ``~obstacle_layer`` dict (unknown keys rejected)."""

    PREFIX = "obstacle_layer"
    resolution: float = param(0.1, "cell side", "m", 0.0, lo_open=True)
    margin: float = param(0.1, "a hit this close to a known wall is that wall (noise, tf lag)", "m", 0.0)
    robot_radius: float = param(0.2, "hits this close to another robot's centre are that robot", "m", 0.0)
    max_range: float = param(3.0, "farther hits are ignored (the LDS-01 is noisy near its 3.5 m limit)", "m", 0.0,
                             lo_open=True)
    hits: int = param(2, "scans that must mark a cell before it is an obstacle", "", 1, integer=True)
    clear_after: int = param(3, "scans that must see through a cell before it is dropped", "", 1, integer=True)


class ObstacleLayer:
    """One robot's layer; feed it scans with :meth:`add_scan`, read :meth:`boxes`."""

    def __init__(self, world: World, params: Optional[ObstacleLayerParams] = None):
        self.params = params or ObstacleLayerParams()
        self.known = BoxChecker(World(boxes=world.walls, bounds=world.bounds), 0.0)
        self.bounds = world.bounds
        self._cells: Dict[Tuple[int, int], List[int]] = {}   # cell -> [marks, misses]
        self._manual: List[Box] = []
        self.version = 0          # bumped whenever boxes() changes

    # -- input --------------------------------------------------------------------------------------
    def add_scan(self, sensor: Sequence[float], ranges: Sequence[float], angle_min: float, increment: float,
                 others: Sequence[Sequence[float]] = ()) -> List[Tuple[float, float]]:
        """Update from one scan taken at ``sensor`` = (x, y, yaw) of the scanner in the map.
        ``others`` are the other robots' (x, y). Returns the cells that became obstacles (centres)."""
        p = self.params
        r = np.asarray(ranges, dtype=float)
        ang = sensor[2] + angle_min + increment * np.arange(len(r))
        valid = np.isfinite(r) & (r <= p.max_range) & (r > 0)
        pts = np.column_stack([sensor[0] + r * np.cos(ang), sensor[1] + r * np.sin(ang)])[valid]
        new: List[Tuple[float, float]] = []
        seen = set()
        if len(pts):
            unknown = self.known.distance(pts) > p.margin
            for o in others:
                unknown &= np.hypot(pts[:, 0] - o[0], pts[:, 1] - o[1]) > p.robot_radius
            for x, y in pts[unknown]:
                key = (int(math.floor(x / p.resolution)), int(math.floor(y / p.resolution)))
                if key in seen:
                    continue
                seen.add(key)
                cell = self._cells.setdefault(key, [0, 0])
                cell[0] += 1
                cell[1] = 0
                if cell[0] == p.hits:
                    new.append(self._centre(key))
                    self.version += 1
        self._decay(sensor, r, angle_min, increment, seen)
        return new

    def _decay(self, sensor, r: np.ndarray, angle_min: float, increment: float, marked) -> None:
        """Cells this scan saw through (its beam towards them went on beyond) lose their mark."""
        p = self.params
        for key in [k for k in self._cells if k not in marked]:
            cx, cy = self._centre(key)
            d = math.hypot(cx - sensor[0], cy - sensor[1])
            if d > p.max_range:
                continue
            bearing = math.atan2(cy - sensor[1], cx - sensor[0]) - sensor[2] - angle_min
            i = int(round((bearing % (2 * math.pi)) / increment)) % len(r)
            if not (r[i] > d + p.resolution):   # the beam stops at or before the cell: no news
                continue
            cell = self._cells[key]
            cell[1] += 1
            if cell[1] >= p.clear_after:
                if cell[0] >= p.hits:
                    self.version += 1
                del self._cells[key]

    def add_box(self, x: float, y: float, size: float = CLICKED_BOX_SIZE) -> Box:
        """A box dropped by hand at (x, y); it stays until :meth:`clear`."""
        if not (math.isfinite(x) and math.isfinite(y) and size > 0):
            raise ValueError(f"box at ({x}, {y}) size {size}: not a finite point and a positive size")
        box = Box(name=f"clicked_{len(self._manual) + 1}", cx=float(x), cy=float(y), size_x=size, size_y=size,
                  kind="virtual")
        self._manual.append(box)
        self.version += 1
        return box

    def clear(self) -> None:
        self._cells.clear()
        self._manual.clear()
        self.version += 1

    # -- output -------------------------------------------------------------------------------------
    def _centre(self, key) -> Tuple[float, float]:
        res = self.params.resolution
        return (key[0] + 0.5) * res, (key[1] + 0.5) * res

    def boxes(self, exclude: Optional[Sequence[float]] = None, exclude_radius: float = 0.0) -> List[Box]:
        """The layer's obstacles as virtual boxes: the dropped ones, and the laser's cells merged into
        runs along x or along y (whichever gives fewer boxes: a wall is one box, not forty). Laser
        cells within ``exclude_radius`` of ``exclude`` (the robot itself: the laser cannot see under
        it) are left out."""
        res = self.params.resolution
        keys = []
        for key, (marks, _) in sorted(self._cells.items()):
            if marks < self.params.hits:
                continue
            cx, cy = self._centre(key)
            if exclude is not None and math.hypot(cx - exclude[0], cy - exclude[1]) < exclude_radius:
                continue
            keys.append(key)
        runs = min((_runs(keys, axis) for axis in (0, 1)), key=len)
        out = list(self._manual)
        for axis, (i0, j0), n in runs:
            if axis == 0:
                cx, cy, sx, sy = (i0 + n / 2.0) * res, (j0 + 0.5) * res, n * res, res
            else:
                cx, cy, sx, sy = (i0 + 0.5) * res, (j0 + n / 2.0) * res, res, n * res
            out.append(Box(name=f"laser_{i0}_{j0}", cx=cx, cy=cy, size_x=sx, size_y=sy, kind="virtual"))
        return out

    def blocking(self, path: np.ndarray, clearance: float, boxes: Optional[List[Box]] = None,
                 skip: float = 0.0) -> Optional[str]:
        """Name of a layer obstacle that ``path`` (K, 2) passes within ``clearance`` of, beyond its
        first ``skip`` m (where a robot already inside the margin is on its way out), or None."""
        boxes = self.boxes() if boxes is None else boxes
        path = np.asarray(path, dtype=float).reshape(-1, 2)
        if not boxes or len(path) < 2:
            return None
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.arange(min(skip, cum[-1]), cum[-1] + 1e-9, 0.5 * self.params.resolution)
        pts = np.column_stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])])
        for b in boxes:   # axis-aligned: distance to the rectangle
            dx = np.maximum(np.abs(pts[:, 0] - b.cx) - b.size_x / 2.0, 0.0)
            dy = np.maximum(np.abs(pts[:, 1] - b.cy) - b.size_y / 2.0, 0.0)
            if np.any(dx * dx + dy * dy < clearance * clearance):
                return b.name
        return None


def _runs(keys, axis: int):
    """Cells (i, j) merged into runs of consecutive cells along ``axis``: (axis, first cell, length)."""
    other = 1 - axis
    ordered = sorted(keys, key=lambda k: (k[other], k[axis]))
    runs = []
    for k in ordered:
        if runs:
            ax, first, n = runs[-1]
            if first[other] == k[other] and first[axis] + n == k[axis]:
                runs[-1] = (ax, first, n + 1)
                continue
        runs.append((axis, k, 1))
    return runs
