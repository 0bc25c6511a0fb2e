"""Frontier search and assignment (explore_lite's rules) on small synthetic maps."""
import math

import numpy as np
import pytest

from path_planning.mapio import OccupancyGrid
from path_planning.errors import ParamError
from path_planning.mapping.frontiers import (FrontierMap, FrontierParams, assign, closer, frontier_near,
                                             goal_distances, open_frontiers, return_goal)

RES = 0.1


def corridor_map():
    """A 6 m x 2 m corridor (walls at y 0 and 2), known free for x < 3, unknown beyond; a closed
    room behind the west wall, unknown, that no free cell touches."""
    data = np.full((20, 80), -1, np.int8)
    data[1:19, 10:30] = 0           # free x 1..3
    data[0, :] = data[19, :] = 100   # walls
    data[:, 10 - 1] = 100            # west wall at x 0.9
    return OccupancyGrid(data, RES)


def room_with_a_wall():
    """A 4 m x 4 m walled room, all known free, with a wall at x 2.0 from the south edge to y 3.0."""
    data = np.full((40, 40), 100, np.int8)
    data[1:39, 1:39] = 0
    data[1:30, 20] = 100
    return data


def test_one_frontier_at_the_corridor_end_with_its_size_distance_and_goal():
    fm = FrontierMap(corridor_map(), {"r1": (1.5, 1.0)})
    assert len(fm.frontiers) == 1 and not fm.unreachable
    f = fm.frontiers[0]
    assert f.size == pytest.approx(18 * RES)                 # the corridor's open width
    assert f.centroid == pytest.approx((3.05, 1.0))
    assert f.distance["r1"] == pytest.approx(1.5, abs=0.11)   # from x 1.55 to the frontier's column
    gx, gy = f.goal
    assert gx == pytest.approx(3.05) and abs(gy - 1.0) <= RES  # on the frontier, outside the inflation
    p = FrontierParams()
    assert f.cost("r1", p) == pytest.approx(3.0 * f.distance["r1"] - 1.8)


def test_small_frontiers_are_dropped_and_unknown_behind_walls_is_no_frontier():
    g = corridor_map()
    g.data[1:19, 30] = 100
    g.data[9, 30] = 0                 # a 1-cell gap in a wall at x 3: a 0.1 m frontier behind it
    fm = FrontierMap(g, {"r1": (1.5, 1.0)})
    assert fm.frontiers == [] and fm.unreachable == []
    fm = FrontierMap(g, {"r1": (1.5, 1.0)}, FrontierParams(min_frontier_size=0.05))
    assert len(fm.frontiers) + len(fm.unreachable) == 1


def test_a_frontier_too_narrow_for_the_robot_has_no_goal():
    g = corridor_map()
    g.data[1:19, 30] = 100
    g.data[8:12, 30] = 0              # a 0.4 m gap: frontier cells inside a 0.3 m inflation
    fm = FrontierMap(g, {"r1": (1.5, 1.0)}, FrontierParams(min_frontier_size=0.3, goal_reach=0.0))
    assert fm.frontiers == [] and len(fm.unreachable) == 1


def test_distance_is_along_free_cells_not_through_walls():
    data = room_with_a_wall()
    data[1:5, 35:39] = -1              # an unknown pocket in the corner east of the wall
    fm = FrontierMap(OccupancyGrid(data, RES), {"r1": (1.0, 0.5)}, FrontierParams(min_frontier_size=0.2))
    pocket = [f for f in fm.frontiers if f.centroid[0] > 3.0]
    assert pocket
    straight = math.hypot(3.5 - 1.0, 0.3 - 0.5)
    assert pocket[0].distance["r1"] > straight + 3.0            # around the wall's north end (about 5.6 m)


def test_path_distance_shrinks_round_a_wall_while_the_straight_line_grows():
    """The explorer's progress to a goal: a robot going north round a wall toward a goal east of it
    moves away from the goal in a straight line but gets closer along the free cells."""
    data = room_with_a_wall()
    data[4:7, 24:27] = -1                       # the goal on an unknown cell, as a frontier's is
    grid, goal = OccupancyGrid(data, RES), (2.55, 0.55)
    before, after = (1.5, 0.5), (1.5, 2.5)      # it drives 2 m north, along the wall's west face
    d0 = FrontierMap(grid, {"r1": before}).path_distance("r1", goal)
    d1 = FrontierMap(grid, {"r1": after}).path_distance("r1", goal)
    assert math.hypot(after[0] - goal[0], after[1] - goal[1]) > math.hypot(before[0] - goal[0], before[1] - goal[1])
    assert d1 < d0 - 1.5, (d0, d1)
    assert d1 == pytest.approx(0.55 + 0.65 + 2.45, abs=0.4)   # up past the wall's end, round it, down to the goal
    assert FrontierMap(grid, {"r1": before}).path_distance("r1", (9.0, 9.0)) == math.inf   # off the map
    assert FrontierMap(grid, {"r1": before}).path_distance("r2", goal) == math.inf        # no such robot


def test_region_limits_the_search():
    fm = FrontierMap(corridor_map(), {"r1": (1.5, 1.0)}, FrontierParams(region=(0.0, 2.5, 0.0, 2.0)))
    assert fm.frontiers == []                                     # the corridor's end is outside


def test_two_robots_get_different_frontiers():
    data = np.full((20, 100), -1, np.int8)
    data[1:19, 30:70] = 0
    data[0, :] = data[19, :] = 100
    fm = FrontierMap(OccupancyGrid(data, RES), {"r1": (3.5, 1.0), "r2": (4.0, 1.0)})
    assert len(fm.frontiers) == 2                                  # west end and east end
    p = FrontierParams()
    got = assign(fm, ["r1", "r2"], {}, [], p)
    assert set(got) == {"r1", "r2"} and got["r1"] is not got["r2"]
    assert got["r1"].centroid[0] < 3.5 < got["r2"].centroid[0]   # r1 is nearer the west end
    only = assign(fm, ["r1"], {"r2": got["r1"].goal}, [], p)      # r2 keeps the west one
    assert only["r1"] is got["r2"]
    black = assign(fm, ["r1", "r2"], {}, [got["r1"].goal], p)     # the west one blacklisted
    assert list(black) == ["r1"] or list(black) == ["r2"]
    assert len(open_frontiers(fm, [f.goal for f in fm.frontiers], p)) == 0
    assert frontier_near(fm, got["r2"].goal, 0.3) is got["r2"]
    assert frontier_near(fm, (5.0, 1.0), 0.3) is None


def test_robot_on_an_unknown_cell_starts_from_the_nearest_free_cell_and_far_away_reaches_nothing():
    fm = FrontierMap(corridor_map(), {"r1": (1.5, 1.0), "r2": (7.5, 1.0)})
    assert fm.start_cells["r2"] is None and math.isinf(fm.frontiers[0].distance.get("r2", math.inf))
    g = corridor_map()
    g.data[10, 15] = -1
    fm = FrontierMap(g, {"r1": (1.55, 1.05)})
    assert fm.start_cells["r1"] != (15, 10) and fm.frontiers


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="gain_scale"):
        FrontierParams(gain_scale=-1)
    with pytest.raises(ValueError, match="region"):
        FrontierParams(region=(1, 0, 0, 1))


def test_missing_rays_clear_open_space_without_a_hit():
    from path_planning.mapping.grid import GridSpec, LogOddsGrid

    spec = GridSpec(resolution=0.1, origin=(-5.0, -5.0), width=100, height=100)
    ranges = np.array([np.inf, np.nan, 1.0])
    angles = np.array([0.0, np.pi / 2, np.pi])
    plain, missing = LogOddsGrid(spec), LogOddsGrid(spec)
    for _ in range(3):
        plain.insert_scan((0.05, 0.05, 0.0), ranges, angles, 0.12, 3.5)
        missing.insert_scan((0.05, 0.05, 0.0), ranges, angles, 0.12, 3.5, missing_ray_length=2.0)
    occ_plain, occ = plain.occupancy(), missing.occupancy()
    east = occ[50, 51:70]                                 # along +x: the inf beam, cleared to 2 m
    assert (east == 0).all() and occ[50, 72] == -1 and (occ_plain[50, 51:70] == -1).all()
    assert (occ[51:70, 50] == -1).all()                   # the NaN beam (a dropped one) clears nothing
    assert (occ == 100).sum() == (occ_plain == 100).sum() == 1   # only the real return is a hit


def test_a_robot_outside_the_region_still_reaches_the_frontiers_inside():
    fm = FrontierMap(corridor_map(), {"r1": (1.5, 1.0)}, FrontierParams(region=(2.0, 6.0, 0.0, 2.0)))
    assert fm.start_cells["r1"] is not None and len(fm.frontiers) == 1
    assert fm.frontiers[0].goal[0] >= 2.0


def test_a_robot_lost_for_long_is_sent_back_once_per_loss():
    """The mapper's ~scans entry says lost, how far and where the last trusted match was: after
    ``return_when_lost`` m the robot goes back there, once per loss; never when found or disabled."""
    p = FrontierParams(return_when_lost=8.0)
    lost = {"lost": True, "lost_distance": 9.0, "losses": 2, "trusted_pose": [1.5, -2.0]}
    assert return_goal(lost, p, None) == (1.5, -2.0)
    assert return_goal(lost, p, 1) == (1.5, -2.0)           # sent back for an earlier loss
    assert return_goal(lost, p, 2) is None                  # already sent back for this one
    assert return_goal(dict(lost, lost_distance=7.9), p, None) is None
    assert return_goal(dict(lost, lost=False), p, None) is None
    assert return_goal(dict(lost, trusted_pose=None), p, None) is None   # never trusted: nowhere to go
    assert return_goal(None, p, None) is None               # another mapper: no ~scans
    assert return_goal(lost, FrontierParams(return_when_lost=0.0), None) is None
    with pytest.raises(ParamError, match="return_when_lost"):
        FrontierParams(return_when_lost=-1.0)


def test_progress_is_either_distance_shrinking():
    """Round a wall the path shrinks while the line grows; through unknown cells (allow_unknown) the
    line shrinks while the free cells lead nowhere: both are progress, neither shrinking is not."""
    grid, goal = OccupancyGrid(room_with_a_wall(), RES), (2.55, 0.55)
    d0 = goal_distances(FrontierMap(grid, {"r1": (1.5, 0.5)}), "r1", (1.5, 0.5), goal)
    d1 = goal_distances(FrontierMap(grid, {"r1": (1.5, 2.5)}), "r1", (1.5, 2.5), goal)
    assert d1[1] > d0[1] and closer(d1, d0) == (d1[0], d0[1])
    far = goal_distances(FrontierMap(grid, {"r1": (1.5, 0.5)}), "r1", (2.5, 4.5), (2.5, 4.9))   # off the map
    assert far[0] == math.inf and closer(far, (math.inf, 1.0)) == (math.inf, pytest.approx(0.4))
    assert closer((5.0, 3.0), (5.05, 3.05)) is None                   # less than 0.1 m closer: no progress
