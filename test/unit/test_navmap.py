"""The planner node's map sources: grid inflation, unknown cells, virtual obstacles on a map, map
updates, and the check that replans a path a new map blocks."""
import numpy as np
import pytest

from path_planning.audit import audit_path
from path_planning.collision import BoxChecker, CompositeChecker, GridChecker
from path_planning.mapio import MapError, OccupancyGrid, grid_from_world
from path_planning.mission import Mission, State
from path_planning.navmap import apply_update, checker_for, first_blocked
from path_planning.params import PlannerParams
from path_planning.planners import plan
from path_planning.world import Box, World, build_world


@pytest.fixture(scope="module")
def mundo():
    world, _ = build_world(None, "prueba2:4,1,7")
    return world, grid_from_world(World(world.walls, world.bounds))


def test_world_source_is_the_box_checker(mundo):
    world, grid = mundo
    assert isinstance(checker_for("world", world, None, 0.3), BoxChecker)
    with pytest.raises(ValueError, match="needs an occupancy grid"):
        checker_for("map", world, None, 0.3)
    with pytest.raises(ValueError, match="not one of world, map, both"):
        checker_for("costmap", world, grid, 0.3)


def test_map_source_plans_on_the_inflated_grid(mundo):
    world, grid = mundo
    c = checker_for("map", world, grid, 0.3)
    assert isinstance(c, GridChecker)
    assert not c.point_free(0.049, 3.102)                 # inside Wall_47
    assert not c.point_free(0.049 + 0.3, 3.102)           # within the clearance of it
    params = PlannerParams(seed=3)
    for seed in range(5):
        r = plan(None, (3.0, -2.0), (-2.5, -0.5), PlannerParams(seed=seed), checker=c)
        assert r, r.reason
        ok, why = audit_path(r.path, world.walls, 0.3 - 0.05 * np.sqrt(2), world.bounds)   # one cell of raster error
        assert ok, why
    assert not plan(None, (3.0, -2.0), (0.049, 3.102), params, checker=c)


def test_both_adds_the_virtual_obstacles(mundo):
    world, grid = mundo
    v = world.virtual[0]
    c = checker_for("both", world, grid, 0.3)
    assert isinstance(c, CompositeChecker)
    assert not c.point_free(v.cx, v.cy) and v.name in c.obstacle_at(v.cx, v.cy)
    assert checker_for("map", world, grid, 0.3).point_free(v.cx, v.cy)


def test_unknown_cells_by_allow_unknown():
    data = np.zeros((40, 40), np.int8)
    data[:, 20:] = -1
    grid = OccupancyGrid(data, 0.1)
    blocked = checker_for("map", World(), grid, 0.2, allow_unknown=False)
    assert not blocked.point_free(3.0, 2.0) and "unknown map cell" in blocked.obstacle_at(3.0, 2.0)
    assert not blocked.point_free(1.9, 2.0)               # inflated by the unknown edge
    assert checker_for("map", World(), grid, 0.2, allow_unknown=True).point_free(3.0, 2.0)


def test_map_update_patches_a_copy():
    grid = OccupancyGrid(np.zeros((10, 20), np.int8), 0.1)
    out = apply_update(grid, 5, 2, 3, 2, [100] * 6)
    assert out.data[2:4, 5:8].tolist() == [[100] * 3] * 2 and out.data.sum() == 600
    assert grid.data.sum() == 0
    with pytest.raises(MapError, match="does not fit"):
        apply_update(grid, 18, 0, 3, 1, [0, 0, 0])
    with pytest.raises(MapError, match="carries 2 cells"):
        apply_update(grid, 0, 0, 3, 1, [0, 0])


def test_first_blocked_finds_the_new_wall_and_lets_the_robot_leave_its_margin():
    grid = OccupancyGrid(np.zeros((40, 40), np.int8), 0.1)
    path = np.array([[0.5, 2.0], [3.5, 2.0], [3.5, 3.5]])
    free = checker_for("map", World(), grid, 0.3)
    assert first_blocked(free, path) is None
    grid.data[15:25, 30:32] = 100                          # a wall across the first segment, at x 3.0-3.2
    c = checker_for("map", World(), grid, 0.3)
    assert first_blocked(c, path) == 0
    near = OccupancyGrid(np.zeros((40, 40), np.int8), 0.1)
    near.data[18:22, 2] = 100                              # the robot stands 0.25 m from a wall, leaving it
    c = checker_for("map", World(), near, 0.3)
    assert first_blocked(c, np.array([[0.5, 2.0], [2.5, 2.0], [2.5, 3.5]])) is None
    assert first_blocked(c, np.array([[2.5, 3.5], [2.5, 2.0], [0.5, 2.0]])) == 1


def test_mission_on_a_map_replans_around_parked_robots_on_the_map(mundo):
    world, grid = mundo
    m = Mission("r1", world, PlannerParams(seed=1))
    m.use_checker(checker_for("map", world, grid, 0.3))
    parked = Box("parked_r2", 1.0, -1.0, 0.6, 0.6, kind="virtual")
    r = m.plan_to((-0.5, -1.0), (3.0, -2.0), extra_obstacles=[parked])
    assert r and m.state == State.DRIVING
    pts = np.asarray(r.path)
    ok, why = audit_path(pts, [parked], 0.3, world.bounds)
    assert ok, why
    ok, why = audit_path(pts, world.walls, 0.3 - 0.05 * np.sqrt(2), world.bounds)
    assert ok, why
    m.cancel()
    assert m.state == State.IDLE and m.tick((3.0, -2.0, 0.0), {}, 0.05).command == (0.0, 0.0)
