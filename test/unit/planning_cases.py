"""Shared data for the planning tests: the thesis's queries and worlds (shared/reference)."""
import functools
import os

from path_planning.collision import BoxChecker
from path_planning.world import build_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORLD = os.path.join(ROOT, "worlds", "mundo.world")
OBSTACLES = os.path.join(ROOT, "params", "obstacles.yaml")

# name: (obstacle set for RRT/visibility, obstacle set for PRM, start, goal)
QUERIES = {
    "prueba1/r1": ("prueba1", "prueba1", (3.0, -2.0), (-2.5, -0.5)),
    "prueba1/r2": ("prueba1", "prueba1", (2.0, 3.0), (-0.5, -4.0)),
    "prueba2/r1": ("prueba2:4,1,7", "prueba2:4,1,7", (0.0, -1.5), (5.0, -4.5)),
    "prueba2/r2": ("prueba2:4,1,7", "prueba2:4,1,7", (-5.0, -1.0), (-3.0, 4.5)),
    "prueba3/r1": ("prueba3", "prueba3_prm_r1", (1.0, -2.0), (-1.0, 4.5)),
    "prueba3/r2": ("prueba3", "prueba3_prm_r2", (5.5, -1.5), (-3.0, -3.5)),
}
MAZE = ("prueba3/r1", "prueba3/r2")


@functools.lru_cache(maxsize=None)
def env(oset: str):
    """(world, obstacle set, exact checker at 0.3 m), built once per test session."""
    world, s = build_world(WORLD, oset, OBSTACLES)
    return world, s, BoxChecker(world, 0.3)
