"""Mapping core: ray casting, log-odds grid, scan matcher, fusion, metrics, exploration."""
import math
from dataclasses import replace

import numpy as np
import pytest

from path_planning.mapio import OccupancyGrid
from path_planning.errors import MapError, ParamError
from path_planning.mapping.exploration import (DEFAULT_ROUTES, GrowthMonitor, WaypointFollower,
                                               parse_routes, route_problems)
from path_planning.mapping.grid import GridSpec, LogOddsGrid, SensorModel, facing_directions, trace_rays
from path_planning.geometry import compose, inverse
from path_planning.mapping.mapper import MapperConfig, MultiRobotMapper
from path_planning.mapping.matcher import CorrelativeMatcher
from path_planning.mapping.metrics import map_quality, wall_raster
from path_planning.world import Box, World, load_world

ANGLES = np.arange(360) * 2 * math.pi / 360
R_MIN, R_MAX = 0.12, 3.5


def scan(world, pose, r_max=R_MAX):
    """Exact ranges from a scanner at pose (x, y, yaw) to the world's boxes (slab method); inf beyond r_max."""
    x, y, yaw = pose
    d = np.column_stack([np.cos(yaw + ANGLES), np.sin(yaw + ANGLES)])
    best = np.full(len(ANGLES), np.inf)
    for b in world.walls:
        c, s = math.cos(b.yaw), math.sin(b.yaw)
        o = np.array([c * (x - b.cx) + s * (y - b.cy), -s * (x - b.cx) + c * (y - b.cy)])
        dl = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])
        half = np.array([b.size_x / 2, b.size_y / 2])
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - o) / dl
            t2 = (half - o) / dl
        tmin = np.nanmax(np.minimum(t1, t2), axis=1)
        tmax = np.nanmin(np.maximum(t1, t2), axis=1)
        hit = (tmax >= tmin) & (tmin > 0)
        best = np.where(hit & (tmin < best), tmin, best)
    return np.where(best <= r_max, best, np.inf)


def room_world():
    """A 6 × 4 m room with an L inside (enough structure to constrain a match). The outer walls
    reach beyond the test grid, so that their unobservable outer faces are off the map."""
    w = [Box("s", 0, -2.8, 9, 1.6), Box("n", 0, 2.8, 9, 1.6), Box("w", -3.8, 0, 1.6, 7), Box("e", 3.8, 0, 1.6, 7),
         Box("l1", 1.0, 0.5, 1.2, 0.15), Box("l2", 1.525, 0.0, 0.15, 1.0)]
    return World(boxes=tuple(w))


SMALL = GridSpec(resolution=0.05, origin=(-4.0, -3.0), width=160, height=120)


# --- ray casting -----------------------------------------------------------------------------------

def test_trace_rays_visits_every_cell_before_the_end_cell():
    spec = GridSpec(resolution=1.0, origin=(0.0, 0.0), width=20, height=20)
    cells, beam = trace_rays(spec, (0.5, 0.5), np.array([[5.5, 0.5], [3.5, 3.5], [0.5, 0.5]]))
    first = cells[beam == 0].tolist()
    assert first == [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]]          # end cell (5, 0) excluded
    assert cells[beam == 1].tolist() == [[0, 0], [1, 1], [2, 2]]       # diagonal, 8-connected
    assert not np.any(beam == 2)                                       # end in the start cell: nothing


def test_trace_rays_steep_line_is_connected_and_clipped_to_the_grid():
    spec = GridSpec(resolution=0.1, origin=(0.0, 0.0), width=10, height=10)
    cells, _ = trace_rays(spec, (0.05, 0.05), np.array([[0.33, 2.0]]))
    assert np.all(np.abs(np.diff(cells, axis=0)).max(axis=1) == 1)
    assert cells[:, 1].max() == 9 and cells[:, 0].min() >= 0


def test_insert_scan_free_along_beam_occupied_at_hit_nothing_for_inf():
    g = LogOddsGrid(GridSpec(resolution=0.1, origin=(0, 0), width=50, height=10))
    ranges = np.array([2.0, np.inf, np.nan, 0.05])
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2])
    hits = g.insert_scan((0.55, 0.55, 0.0), ranges, angles, range_min=0.12, range_max=3.5)
    assert hits == 1
    occ = g.occupancy()
    assert g.logodds[5, 25] == pytest.approx(g.model.l_occ)        # hit at x = 2.55
    assert np.all(g.logodds[5, 5:25] == pytest.approx(g.model.l_free))
    # the inf beam (up), the NaN beam and the beam below range_min changed nothing
    assert np.count_nonzero(g.logodds) == 21
    assert occ[5, 25] == -1 or occ[5, 25] == 100
    assert (occ[6:, :] == -1).all()


def test_log_odds_accumulate_and_clamp():
    g = LogOddsGrid(GridSpec(resolution=0.1, origin=(0, 0), width=30, height=3), SensorModel(l_max=2.0))
    for _ in range(10):
        g.insert_scan((0.05, 0.15, 0.0), np.array([1.0]), np.array([0.0]))
    assert g.logodds[1, 10] == pytest.approx(2.0)
    assert g.occupancy()[1, 10] == 100
    assert (g.occupancy()[1, 0:10] == 0).all()
    # a finite reading at range_max clears but marks no hit
    g2 = LogOddsGrid(GridSpec(resolution=0.1, origin=(0, 0), width=50, height=3))
    g2.insert_scan((0.05, 0.15, 0.0), np.array([3.5]), np.array([0.0]), range_max=3.5)
    assert g2.logodds.max() == 0 and g2.logodds.min() < 0


def test_room_mapped_from_true_poses_matches_the_walls():
    world = room_world()
    g = LogOddsGrid(SMALL)
    for pose in [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0), (2.2, 1.3, -2.5), (2.3, -1.3, 0.3)]:
        g.insert_scan(pose, scan(world, pose), ANGLES, R_MIN, R_MAX)
    q = map_quality(g.to_grid(), world)
    assert q.precision > 0.97, q
    assert q.recall > 0.9, q


# --- metrics ----------------------------------------------------------------------------------------

def test_metrics_perfect_shifted_and_empty_maps():
    from scipy.ndimage import binary_erosion

    world = room_world()
    empty = OccupancyGrid(np.full((SMALL.height, SMALL.width), -1, np.int8), 0.05, (-4.0, -3.0, 0.0))
    truth = wall_raster(world, empty)
    faces = truth & ~binary_erosion(truth, border_value=1)
    perfect = OccupancyGrid(np.where(faces, 100, 0).astype(np.int8), 0.05, (-4.0, -3.0, 0.0))
    q = map_quality(perfect, world)
    assert q.recall == 1.0 and q.precision == 1.0 and q.f1 == 1.0
    assert q.face_cells == faces.sum() > 0
    one = OccupancyGrid(np.roll(perfect.data, 1, axis=0), 0.05, (-4.0, -3.0, 0.0))   # within tolerance
    assert map_quality(one, world).precision == 1.0
    shifted = OccupancyGrid(np.roll(perfect.data, 4, axis=0), 0.05, (-4.0, -3.0, 0.0))  # 0.2 m north
    qs = map_quality(shifted, world)
    assert qs.f1 < 0.7, qs
    assert map_quality(empty, world).f1 == 0.0


def test_recall_counts_only_the_wall_faces_bordering_the_reachable_area():
    # a thick enclosing wall: its outer faces are out of every laser's sight
    world = World(boxes=(Box("n", 0.0, 1.0, 2.4, 0.4), Box("s", 0.0, -1.0, 2.4, 0.4),
                         Box("e", 1.0, 0.0, 0.4, 2.4), Box("w", -1.0, 0.0, 0.4, 2.4)))
    grid = OccupancyGrid(np.full((60, 60), -1, np.int8), 0.05, (-1.5, -1.5, 0.0))
    walls = wall_raster(world, grid)
    xs = -1.5 + 0.05 * (np.arange(60) + 0.5)
    inside = (np.abs(xs)[:, None] < 0.8) & (np.abs(xs)[None, :] < 0.8) & ~walls
    seen = walls & np.roll(inside, 1, 0) | walls & np.roll(inside, -1, 0) | walls & np.roll(inside, 1, 1) \
        | walls & np.roll(inside, -1, 1)
    inner = OccupancyGrid(np.where(seen, 100, 0).astype(np.int8), 0.05, (-1.5, -1.5, 0.0))
    assert map_quality(inner, world).recall < 0.6
    q = map_quality(inner, world, reachable=inside)
    assert q.recall == 1.0 and q.precision == 1.0
    with pytest.raises(MapError):
        map_quality(inner, world, reachable=inside[:-1])


def test_wall_raster_agrees_with_box_contains_for_a_rotated_wall():
    box = Box("d", 0.1, -0.2, 2.0, 0.2, yaw=0.6)
    grid = OccupancyGrid(np.zeros((60, 70), np.int8), 0.05, (-1.5, -1.6, 0.0))
    r = wall_raster(World(boxes=(box,)), grid)
    expect = np.array([[box.contains(-1.5 + 0.05 * (i + 0.5), -1.6 + 0.05 * (j + 0.5)) for i in range(70)]
                       for j in range(60)])
    assert r.sum() > 100 and (r == expect).all()


def test_facing_directions_point_against_the_surface_normal_whatever_the_beam():
    # a straight wall 1 m north of the scanner (y = 1): every beam that hits it, head-on or at
    # 60° incidence, faces north (+y, pi/2); beams with no return or no neighbour have no surface
    a = np.radians(np.arange(360.0))
    with np.errstate(divide="ignore"):
        r = np.where((a > 0.2) & (a < math.pi - 0.2), 1.0 / np.sin(a), np.inf)
    facing, cos_inc = facing_directions(r, a, np.isfinite(r))
    for deg in (90, 30, 150):
        assert abs(facing[deg] - math.pi / 2) < 1e-6 and abs(cos_inc[deg] - abs(math.sin(a[deg]))) < 1e-6
    assert np.isnan(facing[270]) and np.isnan(facing[12]) and np.isnan(cos_inc[12])   # none / the wall's end


# --- scan matcher -----------------------------------------------------------------------------------

def _room_map(world, poses):
    g = LogOddsGrid(SMALL)
    for p in poses:
        g.insert_scan(p, scan(world, p), ANGLES, R_MIN, R_MAX)
    return g


@pytest.mark.parametrize("offset", [(0.08, -0.06, 0.05), (-0.1, 0.1, -0.07), (0.0, 0.12, 0.0)])
def test_matcher_recovers_a_perturbed_pose(offset):
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0)])
    true = (-0.8, 0.2, 0.4)
    guess = (true[0] + offset[0], true[1] + offset[1], true[2] + offset[2])
    # the odometry error of 0.5 m and a turn of 1 rad since the last scan (the prior's width)
    res = CorrelativeMatcher().match(g, guess, scan(world, true), ANGLES, R_MIN, R_MAX, motion=(0.5, 1.0))
    assert res.accepted
    assert math.hypot(res.pose[0] - true[0], res.pose[1] - true[1]) < 0.06, res  # about one cell
    assert abs(res.pose[2] - true[2]) < 0.015, res


def test_matcher_does_not_pull_a_scan_onto_the_far_face_of_a_thin_wall():
    # A lone 0.15 m wall mapped only from the north; the scan seen from the south must not be matched
    # to the north face (0.15 m away, inside the search window).
    world = World(boxes=(Box("wall", 0.0, 0.0, 3.0, 0.15), Box("post", -1.6, 1.0, 0.15, 0.15),
                         Box("post2", 1.6, -1.0, 0.15, 0.15)))
    g = LogOddsGrid(SMALL)
    for p in [(-0.5, 1.0, 0.0), (0.5, 1.0, 0.0), (0.0, 1.5, 0.0)]:
        g.insert_scan(p, scan(world, p), ANGLES, R_MIN, R_MAX)
    true = (0.0, -0.8, 0.0)
    res = CorrelativeMatcher().match(g, true, scan(world, true), ANGLES, R_MIN, R_MAX)
    assert abs(res.pose[1] - true[1]) < 0.05, res


def test_estimate_follows_odometry_along_a_lone_wall():
    # Driving 2.4 m beside one straight wall with perfect odometry: the scans cannot tell where along
    # the wall the robot is, so the estimate must stay on the odometry (a loose prior let it slide by
    # whole cells towards the map's discretization, 0.09 m here). It may move by less than a cell:
    # the mapped wall ends where the laser's range does, mid-cell, and the end cell's surface point
    # (the mean of its hits) lies inside it, which moves it 0.0375 m once.
    world = World(boxes=(Box("wall", 0.0, 0.0, 30.0, 0.15),))
    mapper = MultiRobotMapper(MapperConfig(grid=SMALL))
    mapper.add_robot("a")
    for k in range(60):
        p = (-1.5 + 0.04 * k, -1.0, 0.0)
        est = mapper.add_scan("a", p, scan(world, p), ANGLES, R_MIN, R_MAX)
        assert math.hypot(est[0] - p[0], est[1] - p[1]) < 0.04 and abs(est[2]) < 0.005, (k, est)
    assert mapper.robots["a"].accepted >= 55


def test_a_match_error_repeated_scan_after_scan_does_not_add_up():
    """A matcher that puts every scan 1 cm farther along a lone wall than it is (in mundo, a wall end
    mapped short pulled the matches 1.2 cm a scan, always the same way): when each prediction starts
    from the last match (gains 1) the estimate slides half a metre in 60 scans; with the default
    gains it starts from a track that keeps the odometry's motion and a share of each correction, and
    no scan is inserted more than a few centimetres off."""
    class Pulled(CorrelativeMatcher):
        def match(self, *args, **kwargs):
            res = super().match(*args, **kwargs)
            return replace(res, pose=(res.pose[0] + 0.01,) + res.pose[1:]) if res else res

    world = World(boxes=(Box("wall", 0.0, 0.0, 30.0, 0.15),))
    worst = {}
    for gains in ({"gain_xy_gyro": 1.0, "gain_yaw_gyro": 1.0}, {}):
        mapper = MultiRobotMapper(MapperConfig(grid=SMALL, **gains))
        mapper.matcher = Pulled(mapper.config.matcher)
        mapper.add_robot("a")
        errors = []
        for k in range(60):
            p = (-1.5 + 0.04 * k, -1.0, 0.0)
            est = mapper.add_scan("a", p, scan(world, p), ANGLES, R_MIN, R_MAX, heading=0.0)
            errors.append(math.hypot(est[0] - p[0], est[1] - p[1]))
        assert mapper.robots["a"].accepted >= 55
        worst[bool(gains)] = max(errors)
    assert worst[True] > 0.4, worst
    assert worst[False] < 0.05, worst


def test_matcher_keeps_the_prediction_without_structure():
    g = LogOddsGrid(SMALL)
    res = CorrelativeMatcher().match(g, (0.0, 0.0, 0.0), np.full(360, np.inf), ANGLES, R_MIN, R_MAX)
    assert not res and res.pose == (0.0, 0.0, 0.0)


# --- multi-robot mapper -----------------------------------------------------------------------------

def test_pose_algebra():
    a, b = (1.0, 2.0, 0.5), (-0.3, 0.7, -1.2)
    assert np.allclose(compose(compose(a, b), inverse(b)), a)
    assert np.allclose(compose(a, inverse(a)), (0, 0, 0), atol=1e-12)


def test_mapper_corrects_drifting_odometry_and_fuses_two_robots():
    world = room_world()
    cfg = MapperConfig(grid=SMALL)
    mapper = MultiRobotMapper(cfg)
    raw = MultiRobotMapper(MapperConfig(grid=SMALL, correct=False))
    for m in (mapper, raw):
        m.add_robot("a")
        m.add_robot("b")
    rng = np.random.default_rng(3)
    drift = {"a": np.zeros(3), "b": np.zeros(3)}
    path = {"a": [(-2.0 + 0.05 * k, -1.0 + 0.03 * k, 0.02 * k) for k in range(60)],
            "b": [(2.2 - 0.05 * k, 1.3 - 0.02 * k, -2.5 + 0.01 * k) for k in range(60)]}
    for k in range(60):
        for n in ("a", "b"):
            true = path[n][k]
            drift[n] += (0.004, -0.003, 0.002) + rng.normal(0, [0.002, 0.002, 0.001])  # odometry drifts
            odom = tuple(np.add(true, drift[n]))
            for m in (mapper, raw):
                m.add_scan(n, odom, scan(world, true), ANGLES, R_MIN, R_MAX)
    for n in ("a", "b"):
        est = mapper.robots[n].pose
        assert math.hypot(est[0] - path[n][-1][0], est[1] - path[n][-1][1]) < 0.05, (n, est)
        assert mapper.robots[n].accepted > 50
    q, q_raw = map_quality(mapper.grid.to_grid(), world), map_quality(raw.grid.to_grid(), world)
    assert q.f1 > 0.9 and q.f1 > q_raw.f1 + 0.2, (q, q_raw)
    # map -> odom takes the odometry pose to the corrected pose
    t = mapper.robots["a"]
    assert np.allclose(compose(t.map_to_odom, t.last_odom), t.pose)


def test_mapper_drops_beams_that_end_on_the_other_robot():
    mapper = MultiRobotMapper(MapperConfig(grid=SMALL, correct=False))
    mapper.add_robot("a")
    mapper.add_robot("b")
    mapper.add_scan("b", (1.0, 0.0, 0.0), np.full(360, np.inf), ANGLES, R_MIN, R_MAX)
    ranges = np.full(360, np.inf)
    ranges[0] = 0.9  # beam 0 of robot a (at the origin) ends 0.1 m in front of robot b
    mapper.add_scan("a", (0.0, 0.0, 0.0), ranges, ANGLES, R_MIN, R_MAX)
    assert not mapper.grid.occupied_mask().any()
    with pytest.raises(KeyError, match="unknown robot 'c'"):
        mapper.add_scan("c", (0, 0, 0), ranges, ANGLES, R_MIN, R_MAX)


# --- exploration ------------------------------------------------------------------------------------

def test_default_routes_keep_clear_of_the_walls(root):
    from path_planning.collision import BoxChecker

    world = load_world(f"{root}/worlds/mundo.world")
    checker = BoxChecker(world, 0.3, bounds=(-6, 6, -6, 6))
    starts = {"r1": (0.0, 0.0), "r2": (2.11, 2.44)}  # the thesis's spawn poses
    for name, route in DEFAULT_ROUTES.items():
        assert route_problems(checker, starts[name], route) == [], name


def test_follower_reaches_every_waypoint_with_unicycle_kinematics():
    f = WaypointFollower([(1.0, 0.0), (1.0, 1.0), (0.0, 0.5)])
    x, y, yaw, dt = 0.0, 0.0, math.pi, 0.05
    for _ in range(2000):
        v, w = f.command((x, y, yaw))
        assert abs(v) <= 0.22 + 1e-9
        x, y, yaw = x + v * math.cos(yaw) * dt, y + v * math.sin(yaw) * dt, yaw + w * dt
        if f.done:
            break
    assert f.done and math.hypot(x - 0.0, y - 0.5) < 0.15
    assert f.command((x, y, yaw)) == (0.0, 0.0)


def test_growth_monitor():
    g = GrowthMonitor(window=10.0, min_growth=1.0)
    assert not g.update(0.0, 0.0)
    assert not g.update(5.0, 20.0)
    assert not g.update(10.0, 30.0)
    assert not g.update(16.0, 30.5)    # window 6..16 still contains growth from 20 m²... (5 s sample dropped)
    assert g.update(21.0, 30.6)


def test_parse_routes_errors_name_the_robot_and_waypoint():
    assert parse_routes({"r1": [[0, 1], [2, 3]]}) == {"r1": ((0.0, 1.0), (2.0, 3.0))}
    with pytest.raises(ParamError, match="'r1', waypoint 1"):
        parse_routes({"r1": [[0, 1], [2]]})
    with pytest.raises(ParamError, match="r2"):
        parse_routes({"r2": []})
    with pytest.raises(ParamError, match="mapping"):
        parse_routes([[0, 1]])


def test_a_gyro_heading_keeps_the_map_straight_where_the_wheels_heading_drifts():
    """A robot drives from one wall, across 1.2 m where its laser sees nothing, to another wall,
    its wheels' heading drifting 1° per 0.1 m step (slip) on the way, where no scan can correct it:
    on the wheels alone it maps the far wall turned and keeps the heading error; with the gyro's
    heading it maps both walls straight."""
    world = World(boxes=(Box("west", -4.5, 1.0, 3.0, 0.15), Box("east", 6.5, 1.0, 3.0, 0.15)))
    spec = GridSpec(resolution=0.05, origin=(-7.0, -3.0), width=280, height=120)
    results = {}
    for gyro in (False, True):
        mapper = MultiRobotMapper(MapperConfig(grid=spec))
        mapper.add_robot("a")
        odom = (-4.0, 0.0, 0.0)
        for k in range(90):
            true = (-4.0 + 0.1 * k, 0.0, 0.0)
            if k:   # the true step, turned by the wheels' slip
                odom = compose(odom, (0.1, 0.0, math.radians(1.0)))
            mapper.add_scan("a", odom, scan(world, true), ANGLES, R_MIN, R_MAX, heading=0.0 if gyro else None)
        results[gyro] = (mapper.robots["a"].pose, map_quality(mapper.grid.to_grid(), world))
    (wheels, q_wheels), (fused, q_fused) = results[False], results[True]
    assert abs(fused[2]) < math.radians(0.5) and math.hypot(fused[0] - 4.9, fused[1]) < 0.1, fused
    assert abs(wheels[2]) > math.radians(3.0), wheels
    assert q_fused.f1 > q_wheels.f1 + 0.1, (q_fused, q_wheels)


def test_headings_unwrap_interpolate_and_say_where_they_have_none():
    from path_planning.mapping.headings import GAP, Headings

    h = Headings()
    assert h.at(1.0) is None and not h.covers(0.0)
    for k, yaw in enumerate([3.0, -3.1, -2.9]):           # through +π: +3.0 → +3.18 → +3.38
        h.add(0.1 * k, yaw)
    assert h.at(0.1) == pytest.approx(2 * math.pi - 3.1)
    assert h.at(0.15) == pytest.approx(0.5 * (2 * math.pi - 3.1) + 0.5 * (2 * math.pi - 2.9))
    assert h.covers(0.2) and not h.covers(0.25) and h.at(0.25) is None and h.at(-0.01) is None
    h.add(0.15, 0.0)                                      # out of order: ignored
    assert h.count == 3
    h.add(0.2 + 2 * GAP, -2.9)
    assert h.at(0.2 + GAP) is None                        # a gap in the samples: no heading there
    h.add(0.0, 1.0)                                       # time went back: the old samples go
    h.add(0.1, 1.1)
    assert h.at(0.05) == pytest.approx(1.05) and h.count == 6


def test_a_match_finds_the_walls_where_they_are_inside_their_cells():
    """The room mapped from true poses, its wall faces on cell borders (y = −2.0 m, x = 3.0 m, ...:
    0.025 m from the centres of the cells their hits fall in), a scan matched from a guess 0.05 m off
    with a loose prior: the match lands within the matcher's finest step of the true pose. Matched
    to the occupied cells' centres it landed 0.034 m off, half a cell towards them: at each new wall
    a creep that the map then followed. The cells' surface points (the mean of their hits) are
    where the faces are."""
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0), (2.2, 1.0, 3.0)])
    m = CorrelativeMatcher()
    worst = 0.0
    for true in [(-1.0, 0.3, 0.4), (0.4, -0.8, 2.0), (2.4, 0.9, -1.0), (-2.2, -1.2, 3.0)]:
        guess = (true[0] + 0.04, true[1] - 0.03, true[2])
        res = m.match(g, guess, scan(world, true), ANGLES, R_MIN, R_MAX, motion=(1.0, 0.0))
        worst = max(worst, math.hypot(res.pose[0] - true[0], res.pose[1] - true[1]))
    assert worst < 0.025, worst
