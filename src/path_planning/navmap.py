"""What the planner node plans on: the SDF world, an occupancy grid (map server or mapper), or the
grid plus the virtual obstacles. ROS-free.

A grid is inflated by the clearance as costmap_2d's inflation layer does (every cell closer than
the clearance to an occupied cell is lethal, :class:`~path_planning.collision.GridChecker`);
unknown cells (−1) are obstacles unless ``allow_unknown`` (exploration plans into the unknown).
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from .collision import BoxChecker, CollisionChecker, CompositeChecker, GridChecker
from .mapio import MapError, OccupancyGrid
from .planners import make_checker
from .world import World

MAP_SOURCES = ("world", "map", "both")


def checker_for(source: str, world: World, grid: Optional[OccupancyGrid], clearance: float,
                allow_unknown: bool = False) -> CollisionChecker:
    """The collision checker of a map source (``world``: the SDF walls and virtual obstacles;
    ``map``: the grid alone; ``both``: the grid and the world's virtual obstacles)."""
    if source not in MAP_SOURCES:
        raise ValueError(f"map source {source!r} is not one of {', '.join(MAP_SOURCES)}")
    if source == "world":
        return make_checker(world, clearance=clearance)
    if grid is None:
        raise ValueError(f"map source {source!r} needs an occupancy grid")
    g = GridChecker(grid, clearance, unknown_is_obstacle=not allow_unknown)
    if source == "map" or not world.virtual:
        return g
    return CompositeChecker([g, BoxChecker(World(world.virtual, bounds=g.bounds), clearance)])


def apply_update(grid: OccupancyGrid, x: int, y: int, width: int, height: int, data) -> OccupancyGrid:
    """A copy of ``grid`` with the patch of a map_msgs/OccupancyGridUpdate (row-major, cell (x, y)
    its lower-left corner) written in; MapError when the patch does not fit."""
    if x < 0 or y < 0 or x + width > grid.width or y + height > grid.height:
        raise MapError(f"map update {width}x{height} at cell ({x}, {y}) does not fit the "
                       f"{grid.width}x{grid.height} map")
    patch = np.asarray(data, dtype=np.int8)
    if patch.size != width * height:
        raise MapError(f"map update {width}x{height} carries {patch.size} cells")
    out = grid.data.copy()
    out[y:y + height, x:x + width] = patch.reshape(height, width)
    return OccupancyGrid(out, grid.resolution, grid.origin, grid.frame_id, grid.source, dict(grid.meta))


def first_blocked(checker: CollisionChecker, path) -> Optional[int]:
    """Index of the first segment of ``path`` that ``checker`` finds blocked, or None. The first
    segment may leave the clearance margin the robot stands in (the planners' way-out rule)."""
    pts = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        return None
    free = checker.segments_free(pts[:-1], pts[1:])
    if not free[0] and checker.escape_free(pts[0], pts[1]):
        free[0] = True
    bad = np.flatnonzero(~free)
    return int(bad[0]) if len(bad) else None
