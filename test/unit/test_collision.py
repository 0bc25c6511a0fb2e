"""Collision checking: exact geometry edge cases, the lattice fast path against the plain exact test,
the occupancy-grid checker, and the way-out rule for points inside the clearance margin."""
import math

import numpy as np
import pytest

from path_planning.audit import audit_path, clearance_along
from path_planning.collision import BoxChecker, CompositeChecker, GridChecker
from path_planning.mapio import grid_from_world
from path_planning.world import Box, World

R = 0.3
BIG = (-6.0, 6.0, -6.0, 6.0)


def one_box(yaw=0.0, cx=0.0, cy=0.0, sx=1.0, sy=1.0):
    return World(boxes=(Box("b", cx, cy, sx, sy, yaw=yaw),), bounds=BIG)


def rot(p, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


@pytest.mark.parametrize("lattice", [None, 0.05])
@pytest.mark.parametrize("yaw", [0.0, 0.4, math.pi / 2, -2.3])
def test_points_on_and_off_the_inflated_boundary(yaw, lattice):
    c = BoxChecker(one_box(yaw), R, lattice=lattice)
    # a face: exactly at the clearance is free, a millimetre closer is not
    assert c.point_free(*rot((0.5 + R, 0.0), yaw))
    assert not c.point_free(*rot((0.5 + R - 1e-3, 0.0), yaw))
    # a corner: the inflated box is rounded there (distance to the corner point)
    d = (0.5 + R / math.sqrt(2), 0.5 + R / math.sqrt(2))
    assert c.point_free(*rot((d[0] + 1e-9, d[1] + 1e-9), yaw))
    assert c.point_free(*rot((0.5 + 0.25, 0.5 + 0.25), yaw))          # 0.354 m: outside the rounded grow
    assert not c.point_free(*rot((0.5 + 0.2, 0.5 + 0.2), yaw))        # 0.283 m: inside it
    assert not c.point_free(0.0, 0.0)


@pytest.mark.parametrize("lattice", [None, 0.05])
@pytest.mark.parametrize("yaw", [0.0, 0.7, -1.2])
def test_segment_grazing_a_corner(yaw, lattice):
    """A line at distance exactly R from the corner (0.5, 0.5) is free; 1 mm closer it is not."""
    c = BoxChecker(one_box(yaw), R, lattice=lattice)
    for off, free in ((R, True), (R - 1e-3, False), (R + 1e-3, True)):
        k = 1.0 + off * math.sqrt(2)                                  # the line x + y = k
        a, b = rot((k - 2.5, 2.5), yaw), rot((2.5, k - 2.5), yaw)
        assert c.segment_free(a, b) is free, (off, free)
        assert bool(c.segments_free(np.array([a]), np.array([b]))[0]) is free
    # a segment that stops before the corner region is free even though its line is not
    k = 1.0 + 0.1 * math.sqrt(2)
    assert c.segment_free(rot((k - 2.5, 2.5), yaw), rot((-0.4, k + 0.4), yaw))


def test_gap_narrower_than_twice_the_clearance_is_closed():
    for gap, free in ((0.55, False), (0.6 - 1e-4, False), (0.6 + 1e-4, True), (0.8, True)):
        w = World(boxes=(Box("l", -0.5 - gap / 2, 0, 1.0, 4.0), Box("r", 0.5 + gap / 2, 0, 1.0, 4.0)), bounds=BIG)
        c = BoxChecker(w, R)
        assert c.segment_free((0.0, -3.0), (0.0, 3.0)) is free, gap
        assert c.point_free(0.0, 0.0) is free


def test_rotated_wall_matches_the_independent_distance():
    """Random points and segments around 45° and 30° walls: the checker agrees with the audit."""
    w = World(boxes=(Box("a", 0.0, 0.0, 3.0, 0.15, yaw=math.pi / 4), Box("b", 2.0, -1.0, 2.0, 0.3, yaw=0.52)), bounds=BIG)
    exact = BoxChecker(w, R, lattice=None)
    fast = BoxChecker(w, R)
    rng = np.random.default_rng(7)
    pts = rng.uniform(-3, 4, (4000, 2))
    d = clearance_along(pts, w.boxes)
    clear = np.abs(d - R) > 1e-6
    assert np.array_equal(exact.points_free(pts)[clear], (d >= R)[clear])
    assert [fast.point_free(x, y) for x, y in pts] == exact.points_free(pts).tolist()
    a = rng.uniform(-3, 4, (1500, 2))
    b = a + rng.normal(0, 1.0, (1500, 2))
    b = np.clip(b, -6, 6)
    ex = exact.segments_free(a, b)
    assert [fast.segment_free(p, q) for p, q in zip(a, b)] == ex.tolist()
    for p, q, ok in list(zip(a, b, ex))[:300]:
        dense, _ = audit_path(np.array([p, q]), w.boxes, R, BIG, step=0.002)
        if ok:
            assert dense, (p, q)


def test_thesis_world_fast_path_equals_exact_test(request):
    from planning_cases import env
    world, _, fast = env("prueba3")
    exact = BoxChecker(world, R, lattice=None)
    rng = np.random.default_rng(3)
    a = rng.uniform(-6, 6, (3000, 2))
    b = np.clip(a + rng.normal(0, 0.7, (3000, 2)), -6, 6)
    assert [fast.segment_free(p, q) for p, q in zip(a, b)] == exact.segments_free(a, b).tolist()
    assert [fast.point_free(x, y) for x, y in a] == exact.points_free(a).tolist()


def test_bounds_are_closed_and_counted():
    c = BoxChecker(World(boxes=(), bounds=(-1, 1, -1, 1)), R)
    assert c.point_free(1.0, -1.0) and not c.point_free(1.0 + 1e-9, 0.0)
    assert c.segment_free((-1, -1), (1, 1)) and not c.segment_free((0, 0), (0, 1.01))
    c.reset_counts()
    c.points_free(np.zeros((5, 2)))
    c.segments_free(np.zeros((3, 2)), np.ones((3, 2)) * 0.5)
    c.segment_free((0, 0), (0.1, 0.1))
    assert (c.point_checks, c.segment_checks, c.calls) == (5, 4, 9)


def test_escape_from_inside_the_margin():
    w = World(boxes=(Box("wall", 0.0, 0.0, 0.2, 4.0), Box("post", 1.0, 0.0, 0.2, 0.2)), bounds=BIG)
    c = BoxChecker(w, R)
    p = (0.1 + 0.05, 0.0)                        # 0.05 m from the face, 0.25 m inside the margin
    assert not c.point_free(*p)
    assert c.escape_free(p, (0.8, 1.5))          # moving away: the clearance only increases
    assert not c.escape_free(p, (0.15, 1.5))     # along the wall: never leaves the margin
    assert not c.escape_free(p, (-1.0, 0.0))     # through the wall
    assert not c.escape_free(p, (0.12, 0.5))     # toward it
    assert not c.escape_free(p, (2.0, 0.0))      # leaves the margin, then hits the post
    assert c.escape_free(p, (0.6, -0.8))


def test_grid_checker_inflates_and_traverses_every_cell(tmp_path):
    world = World(boxes=(Box("w", 0.0, 0.0, 0.5, 0.5),), bounds=(-2, 2, -2, 2))
    grid = grid_from_world(world, resolution=0.05, origin=(-2.0, -2.0), size=(4.0, 4.0))
    c = GridChecker(grid, R)
    assert not c.point_free(0.0, 0.0)                 # occupied
    assert not c.point_free(0.25 + 0.2, 0.0)          # inflated
    assert c.point_free(0.25 + 0.45, 0.0)
    assert not c.segment_free((-1.5, 0.0), (1.5, 0.0))
    # a diagonal segment that clips only the corner of a single occupied cell is caught
    g = grid_from_world(World(boxes=(), bounds=(-2, 2, -2, 2)), 0.05, (-2.0, -2.0), (4.0, 4.0))
    g.data[40, 40] = 100                              # cell [0.0, 0.05] x [0.0, 0.05]
    c0 = GridChecker(g, 0.0)
    assert not c0.segment_free((-0.905, 1.0), (1.095, -1.0))  # x + y = 0.095: a 7 mm clip of its corner
    assert c0.segment_free((-0.895, 1.0), (1.105, -1.0))      # x + y = 0.105: misses it
    assert not c0.segment_free((-0.5, 0.049), (0.5, 0.049))
    assert c0.segment_free((-0.5, 0.051), (0.5, 0.051))
    # every cell a free segment passes through is free (dense check of the cells)
    rng = np.random.default_rng(1)
    for _ in range(300):
        a, b = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
        if c.segment_free(a, b):
            t = np.linspace(0, 1, 2000)[:, None]
            pts = a + t * (b - a)
            i = np.floor((pts[:, 0] + 2) / 0.05).astype(int).clip(0, 79)
            j = np.floor((pts[:, 1] + 2) / 0.05).astype(int).clip(0, 79)
            assert not c.blocked[j, i].any()


def test_composite_checker_needs_every_member_free():
    walls = World(boxes=(Box("w", 0.0, 0.0, 0.5, 0.5),), bounds=BIG)
    extra = World(boxes=(Box("v", 2.0, 0.0, 0.5, 0.5, kind="virtual"),), bounds=BIG)
    c = CompositeChecker([BoxChecker(walls, R), BoxChecker(extra, R)])
    assert not c.point_free(0.0, 0.0) and not c.point_free(2.0, 0.0) and c.point_free(1.0, 1.0)
    assert not c.segment_free((1.0, -2.0), (3.0, 2.0))
    assert c.obstacle_at(2.0, 0.1) == "v"
