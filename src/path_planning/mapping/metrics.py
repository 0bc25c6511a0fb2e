"""Map quality against the world's walls: precision, recall and F1 with one cell of tolerance.

The reference is a rasterisation of the walls on the map's own grid (a cell is wall when its centre
lies inside a wall box). *Precision* is the fraction of the map's occupied cells that lie within
``tolerance`` cells (8-neighbourhood) of a wall cell; *recall* is the fraction of wall *face* cells
(wall cells with a non-wall 4-neighbour — what a laser can see) that have an occupied map cell
within ``tolerance`` cells. Given the free area the robots could reach, only faces bordering it count
(the outer face of a world's enclosing wall is out of every laser's sight). ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy.ndimage import binary_dilation, binary_erosion

from path_planning.errors import MapError
from path_planning.mapio import OccupancyGrid
from path_planning.world import World


@dataclass(frozen=True)
class MapQuality:
    precision: float
    recall: float
    occupied_cells: int
    face_cells: int

    @property
    def f1(self) -> float:
        p, r = self.precision, self.recall
        return 0.0 if p + r == 0 else 2 * p * r / (p + r)

    def __str__(self) -> str:
        return (f"precision {self.precision:.3f}  recall {self.recall:.3f}  F1 {self.f1:.3f}  "
                f"({self.occupied_cells} occupied cells, {self.face_cells} wall-face cells)")


def wall_raster(world: World, like: OccupancyGrid) -> np.ndarray:
    """bool (height, width): cells of ``like``'s grid whose centre is inside one of ``world``'s walls."""
    if abs(like.origin[2]) > 1e-9:
        raise MapError(f"map {like.source or ''} has a rotated origin (yaw {like.origin[2]}); not supported")
    res, (ox, oy) = like.resolution, like.origin[:2]
    xs = ox + res * (np.arange(like.width) + 0.5)
    ys = oy + res * (np.arange(like.height) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    if not world.boxes_only:   # cylinders and meshes too: the exact checker's distance at the centres
        from dataclasses import replace

        from path_planning.collision import exact_checker
        solid = exact_checker(replace(world, boxes=world.walls), 0.0)
        return (solid.distance(np.column_stack([gx.ravel(), gy.ravel()])) <= 0.0).reshape(gx.shape)
    out = np.zeros(gx.shape, dtype=bool)
    eps = 1e-9
    for b in world.walls:  # a handful of walls; the cells are vectorized
        c, s = math.cos(b.yaw), math.sin(b.yaw)
        dx, dy = gx - b.cx, gy - b.cy
        out |= (np.abs(c * dx + s * dy) <= b.size_x / 2 + eps) & (np.abs(-s * dx + c * dy) <= b.size_y / 2 + eps)
    return out


def map_quality(grid: OccupancyGrid, world: World, tolerance: int = 1, occupied: int = 65,
                reachable: Optional[np.ndarray] = None) -> MapQuality:
    """Precision/recall/F1 of ``grid``'s occupied cells (value ≥ ``occupied``) against ``world``'s walls;
    ``reachable`` (bool, the grid's shape): the free cells the robots could reach, whose bordering
    wall faces alone count for recall."""
    truth = wall_raster(world, grid)
    occ = np.asarray(grid.data).astype(np.int16) >= occupied
    struct = np.ones((2 * tolerance + 1, 2 * tolerance + 1), dtype=bool)
    near_wall = binary_dilation(truth, structure=struct) if tolerance > 0 else truth
    faces = truth & ~binary_erosion(truth, structure=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool),
                                    border_value=1)  # off the map is not free space
    if reachable is not None:
        if reachable.shape != truth.shape:
            raise MapError(f"reachable mask {reachable.shape} does not match the map {truth.shape}")
        faces &= binary_dilation(reachable, structure=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool))
    near_occ = binary_dilation(occ, structure=struct) if tolerance > 0 else occ
    n_occ, n_face = int(occ.sum()), int(faces.sum())
    precision = float((occ & near_wall).sum()) / n_occ if n_occ else 0.0
    recall = float((faces & near_occ).sum()) / n_face if n_face else 0.0
    return MapQuality(precision, recall, n_occ, n_face)
