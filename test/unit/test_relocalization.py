"""The mapper's trust and relocalization: a robot whose scans see nothing to match against keeps its
scans provisional, and a wide correlative search puts them back where they belong."""
import dataclasses
import math
import re

import numpy as np
import pytest

from path_planning.errors import ParamError
from path_planning.geometry import compose
from path_planning.mapping.grid import LogOddsGrid
from path_planning.mapping.mapper import MapperConfig, MultiRobotMapper
from path_planning.mapping.matcher import CorrelativeMatcher, MatcherConfig
from path_planning.mapping.metrics import map_quality
from path_planning.mapping.offline import RecordedScan, replay
from path_planning.world import Box, World
from test_mapping import ANGLES, R_MAX, R_MIN, SMALL, _room_map, room_world, scan


def _relocalize(grid, world, true, guess, reach=None):
    m = CorrelativeMatcher()
    return m.relocalize(grid, guess, *m.end_points(scan(world, true), ANGLES, R_MIN, R_MAX), reach=reach)


def test_relocalize_recovers_a_30_degree_heading_error():
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0)])
    true = (-0.8, 0.2, 0.4)
    guess = (true[0] + 0.25, true[1] - 0.2, true[2] + math.radians(30))
    # the scan matcher's window (0.1 rad) cannot reach it
    near = CorrelativeMatcher().match(g, guess, scan(world, true), ANGLES, R_MIN, R_MAX, motion=(0.5, 1.0))
    assert abs(near.pose[2] - true[2]) > 0.3
    res = _relocalize(g, world, true, guess)
    assert res.accepted, res
    assert math.hypot(res.pose[0] - true[0], res.pose[1] - true[1]) < 0.06, res
    assert abs(res.pose[2] - true[2]) < 0.015, res
    assert res.score - res.runner_up >= CorrelativeMatcher().config.reloc_margin
    assert res.stay <= res.runner_up   # the guess, 0.32 m and 30° off, is one of the distinct poses


def test_a_wider_reach_finds_a_pose_beyond_the_default_window():
    """A robot lost for long drifts farther than ``reloc_xy``: the mapper widens the search with the
    distance lost (``reloc_growth``)."""
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0)])
    true = (-0.8, 0.2, 0.4)
    guess = (true[0] + 0.8, true[1] - 0.5, true[2] + 0.1)
    assert not _relocalize(g, world, true, guess)            # ±0.6 m
    res = _relocalize(g, world, true, guess, reach=1.2)
    assert res.accepted, res
    assert math.hypot(res.pose[0] - true[0], res.pose[1] - true[1]) < 0.06, res


def test_relocalize_refuses_an_ambiguous_or_unsupported_pose():
    # Beside one long straight wall every pose along it explains the scan as well: refused, and
    # the guess is kept.
    world = World(boxes=(Box("wall", 0.0, 0.0, 30.0, 0.15),))
    g = LogOddsGrid(SMALL)
    for x in np.arange(-2.0, 2.01, 0.5):
        g.insert_scan((x, -1.0, 0.0), scan(world, (x, -1.0, 0.0)), ANGLES, R_MIN, R_MAX)
    true, guess = (0.0, -1.0, 0.0), (0.3, -1.05, 0.1)
    res = _relocalize(g, world, true, guess)
    assert not res.accepted and res.reason.startswith("ambiguous") and res.pose == guess, res
    # nothing mapped yet, and a scan with too few end points
    assert not _relocalize(LogOddsGrid(SMALL), world, true, guess)
    m = CorrelativeMatcher()
    few = np.full(360, np.inf)
    few[:10] = 1.0
    res = m.relocalize(g, guess, *m.end_points(few, ANGLES, R_MIN, R_MAX))
    assert not res.accepted and "end points" in res.reason


def test_a_shift_along_a_lone_wall_is_refused():
    """The map knows 1.2 m of a long wall (the rest unseen), the robot's scan sees another 1.2 m of it:
    the score prefers the shift that lays the seen stretch on the known one (0.4 m along the wall),
    though the wall says nothing about where along it the robot is. With the ambiguity margin off,
    the search takes that shift, unless the end points' wall normals must constrain every direction."""
    world = World(boxes=(Box("wall", 0.0, 0.0, 30.0, 0.15),))
    g = LogOddsGrid(SMALL)
    for x in (-0.4, 0.0, 0.4):
        p = (x, -0.8, 0.0)
        r = scan(world, p)
        g.insert_scan(p, np.where(np.abs(x + r * np.cos(ANGLES)) < 0.6, r, np.inf), ANGLES, R_MIN, R_MAX)
    true = (0.3, -0.8, 0.0)
    r = scan(world, true)
    seen = np.where(np.abs(true[0] + r * np.cos(ANGLES) - 0.4) < 0.6, r, np.inf)
    results = []
    for floor in (0.0, MatcherConfig().reloc_min_constraint):
        m = CorrelativeMatcher(MatcherConfig(reloc_margin=0.0, reloc_min_constraint=floor))
        results.append(m.relocalize(g, true, *m.end_points(seen, ANGLES, R_MIN, R_MAX)))
    unguarded, guarded = results
    assert unguarded and abs(unguarded.pose[0] - (true[0] - 0.4)) < 0.06, unguarded   # slid along the wall
    assert not guarded and guarded.pose == true and guarded.constraint < 0.01, guarded
    assert "one wall" in guarded.reason, guarded


def test_relocalization_refuses_the_far_face_of_a_thin_wall():
    """A thin wall's north face mapped from near its east end (beams travelling west-south-west),
    then a lost robot's scan from the south: the south face's end points, whose beams also travel
    west, score on the north face 0.12 m away (by beam direction, as the scan matcher scores: lost
    robots in mundo relocalized 0.2 m off, onto far faces), but none of them lies on a surface
    facing its way there."""
    world = World(boxes=(Box("wall", 0.0, 0.0, 5.0, 0.15),))
    g = LogOddsGrid(SMALL)
    for p in [(2.0, 0.5, 0.0), (2.2, 0.4, 0.0), (1.8, 0.6, 0.0)]:
        g.insert_scan(p, scan(world, p), ANGLES, R_MIN, R_MAX)
    true = (2.0, -0.5, 0.0)
    guess = (true[0], true[1] + 0.12, 0.0)
    results = []
    for floor in (0.0, MatcherConfig().reloc_min_facing):   # margin and constraint off: one long wall
        m = CorrelativeMatcher(MatcherConfig(reloc_margin=0.0, reloc_min_constraint=0.0, reloc_min_facing=floor,
                                             reloc_min_facing_move=0.0))
        results.append(m.relocalize(g, guess, *m.end_points(scan(world, true), ANGLES, R_MIN, R_MAX)))
    unguarded, guarded = results
    assert unguarded and unguarded.pose[1] > true[1] + 0.1 and unguarded.inliers > 0.4, unguarded  # the far face
    assert not guarded and guarded.facing == 0.0 and "facing their way" in guarded.reason, guarded


def test_a_move_across_a_thin_wall_is_refused_though_other_walls_face_their_way():
    """The far face again, now beside a post whose faces the robot's scan matches wherever along it
    the robot is: most end points on the map (the post's) face their way, so a plain share passes
    (81 %), but the post says nothing about a move along it. Weighted by how much each end point's
    surface says about the move ((n·d)², n its normal, d the move's direction), the share is what
    the thin wall's end points say: they lie on its far face (as in mundo, where a robot 2 cm from the truth was
    moved 0.19 m onto far faces with 79 % facing)."""
    world = World(boxes=(Box("wall", 0.0, 0.0, 5.0, 0.15), Box("post", 3.0, -1.6, 0.15, 3.2)))
    g = LogOddsGrid(SMALL)
    for p in [(2.0, 0.5, 0.0), (2.2, 0.4, 0.0), (1.8, 0.6, 0.0)]:   # the wall's north face, grazing
        g.insert_scan(p, scan(world, p), ANGLES, R_MIN, R_MAX)
    for p in [(2.4, -1.0, 0.0), (2.5, -1.5, 0.0), (2.4, -2.0, 0.0)]:   # the post, the wall's south face left out
        r = scan(world, p)
        g.insert_scan(p, np.where(np.abs(p[1] + r * np.sin(ANGLES)) < 0.2, np.inf, r), ANGLES, R_MIN, R_MAX)
    true = (2.0, -0.5, 0.0)
    guess = (true[0] + 0.02, true[1] + 0.01, 0.0)
    m = CorrelativeMatcher(MatcherConfig(reloc_margin=0.0, reloc_min_constraint=0.0))   # one wall and a post
    res = m.relocalize(g, guess, *m.end_points(scan(world, true), ANGLES, R_MIN, R_MAX))
    assert not res and res.pose == guess and res.facing > 0.7 and "about the move" in res.reason, res
    # a move across the post, whose face the map knows from that side: accepted
    true = (2.5, -1.5, 0.0)
    r = scan(world, true)
    seen = np.where(np.abs(true[1] + r * np.sin(ANGLES)) < 0.2, np.inf, r)
    moved = m.relocalize(g, (true[0] - 0.12, true[1], 0.0), *m.end_points(seen, ANGLES, R_MIN, R_MAX))
    assert moved and abs(moved.pose[0] - true[0]) < 0.03 and moved.facing > 0.9, moved


def _blind_scans():
    """Drive through the room; for 1.2 m the laser sees nothing (an open border) while the odometry's
    heading drifts by 0.3 rad about where the blindness began; then the walls come back. The scans
    as recorded, 5 per second."""
    world = room_world()
    path = [(-2.6 + 0.06 * k, -1.2 + 0.01 * k, 0.1 * math.sin(0.2 * k)) for k in range(80)]
    blind = range(25, 45)
    px, py = path[blind.start][:2]
    scans = []
    for k, true in enumerate(path):
        e = 0.3 * min(max(k - blind.start, 0), len(blind)) / len(blind)
        c, s = math.cos(e), math.sin(e)   # odometry = the true path turned by e about (px, py)
        drift = (px - c * px + s * py, py - s * px - c * py, e)
        ranges = np.full(360, np.inf) if k in blind else scan(world, true)
        scans.append(RecordedScan("a", 0.2 * k, compose(drift, true), ranges, ANGLES, R_MIN, R_MAX, true))
    return world, scans


def _fed(scans, cfg: MapperConfig):
    """A mapper fed robot "a"'s recorded ``scans`` (their gyro headings too), and its warnings."""
    warnings = []
    mapper = MultiRobotMapper(cfg, warn=warnings.append)
    mapper.add_robot("a")
    for s in scans:
        mapper.add_scan("a", s.odom_pose, s.ranges, s.angles, s.range_min, s.range_max, heading=s.heading)
    return mapper, warnings


def _blind_drive(relocalize: bool):
    world, scans = _blind_scans()
    mapper, warnings = _fed(scans, MapperConfig(grid=SMALL, relocalize=relocalize))
    return map_quality(mapper.grid.to_grid(), world), mapper, warnings, scans[-1].truth


def test_blind_drift_maps_no_walls_where_the_robot_merely_believed_it_was():
    q_old, _, quiet, _ = _blind_drive(relocalize=False)   # walls mapped turned by up to 0.3 rad: F1 0.62
    q, mapper, warnings, true = _blind_drive(relocalize=True)
    t = mapper.robots["a"]
    assert t.relocalizations >= 1 and not t.lost
    assert math.hypot(t.pose[0] - true[0], t.pose[1] - true[1]) < 0.06 and abs(t.pose[2] - true[2]) < 0.02, t.pose
    assert q.precision > 0.95 and q.f1 > 0.95 and q_old.f1 < 0.8, (q, q_old)
    assert not quiet
    assert any("provisional until it relocalizes" in w for w in warnings), warnings
    assert any("relocalized after" in w and "corrected by" in w for w in warnings), warnings


def test_a_traced_replay_tells_where_the_robot_got_lost_and_how_far_off_it_was():
    """bench/mapping_replay.py --trace: the same scans give the same map and poses as the mapper fed
    directly, and the trace has the mapper's warnings, the error every few seconds and each
    relocalization's true error before and after, stamped with the run's time."""
    _, direct, _, _ = _blind_drive(relocalize=True)
    _, scans = _blind_scans()
    lines = []
    run = replay(scans, MapperConfig(grid=SMALL), trace=lines.append, trace_every=4.0)
    assert run.mapper.robots["a"].pose == direct.robots["a"].pose
    assert np.array_equal(run.mapper.grid.logodds, direct.grid.logodds)
    assert len(run.pose_errors["a"]) == len(scans)
    every = [line for line in lines if " a error " in line]
    assert [float(line.split()[0]) for line in every] == [0.0, 4.0, 8.0, 12.0]
    assert any(" lost, " in line for line in every) and any(" ok  , " in line for line in every)
    assert any("provisional until it relocalizes" in line for line in lines), lines
    reloc = next(line for line in lines if " a relocalized: true error " in line)   # the one after the blind stretch
    before, after = (float(v) for v in reloc.split("true error ")[1].split(" m")[0].split(" -> "))
    assert before > 0.3 and after < 0.06, reloc


def test_mapper_parameters_are_checked():
    with pytest.raises(ParamError, match="max_untrusted_distance"):
        MapperConfig(max_untrusted_distance=0.0)
    with pytest.raises(ParamError, match="reloc_every"):
        MapperConfig(reloc_every=0)
    with pytest.raises(ParamError, match="reloc_growth"):
        MapperConfig(reloc_growth=-0.1)
    with pytest.raises(ParamError, match="reloc_max_xy"):
        MapperConfig(reloc_max_xy=math.nan)
    with pytest.raises(ParamError, match="reloc_min_constraint"):
        MatcherConfig(reloc_min_constraint=0.6)
    with pytest.raises(ParamError, match="reloc_min_facing"):
        MatcherConfig(reloc_min_facing=1.5)
    with pytest.raises(ParamError, match="gain_xy_gyro"):
        MapperConfig(gain_xy_gyro=0.0)
    with pytest.raises(ParamError, match="gain_yaw_gyro"):
        MapperConfig(gain_yaw_gyro=1.5)


def test_mapper_parameters_come_from_a_dict_with_every_key_checked():
    """The mapper node's rosparams (a YAML file's) become a MapperConfig: nested dicts for the matcher
    and the grid, numbers typed, a misspelt key refused with a did-you-mean, not ignored."""
    cfg = MapperConfig.from_dict({"reloc_growth_gyro": 0, "trusted_points": 20.0, "relocalize": False,
                                  "matcher": {"reloc_turn_gyro": 0.01}, "grid": {"origin": [-5, -5], "width": 200}})
    assert cfg.reloc_growth_gyro == 0.0 and cfg.trusted_points == 20 and isinstance(cfg.trusted_points, int)
    assert cfg.matcher.reloc_turn_gyro == 0.01 and cfg.matcher.reloc_yaw_gyro == MatcherConfig().reloc_yaw_gyro
    assert cfg.grid.origin == (-5.0, -5.0) and cfg.grid.width == 200 and not cfg.relocalize
    assert MapperConfig.from_dict({}) == MapperConfig()
    for bad, message in [({"reloc_groth": 0.1}, "unknown parameter '~reloc_groth'; did you mean '~reloc_growth'"),
                         ({"matcher": {"reloc_yaw_gyr": 0.1}}, "did you mean '~matcher.reloc_yaw_gyro'"),
                         ({"matcher": 0.1}, "~matcher=0.1 must be a dict"),
                         ({"trusted_points": 20.5}, "~trusted_points=20.5 must be an integer"),
                         ({"relocalize": "false"}, "~relocalize='false' must be true or false"),
                         ({"grid": {"origin": [0]}}, "~grid.origin=.* must be a list of 2 numbers"),
                         ({"lost_warning_every": 0}, "lost_warning_every")]:
        with pytest.raises(ParamError, match=message):
            MapperConfig.from_dict(bad, prefix="~")


def test_a_turn_limit_beyond_the_search_window_is_refused():
    with pytest.raises(ParamError, match="'reloc_turn_gyro' .* must not exceed 'reloc_yaw_gyro'"):
        MatcherConfig(reloc_turn_gyro=0.06)


def test_a_robot_that_stays_lost_is_warned_of_with_why_it_is_not_relocalized():
    """Every ``lost_warning_every`` m lost, a warning names the refusals so far and the last one's
    reason: a robot that never relocalizes is never silent (one ran lost for 230 s with one warning)."""
    world, scans = _blind_scans()
    warnings = []
    mapper = MultiRobotMapper(MapperConfig(grid=SMALL, lost_warning_every=0.3), warn=warnings.append)
    t = mapper.add_robot("a")
    trusted_when_lost = None
    for k, s in enumerate(scans):
        mapper.add_scan("a", s.odom_pose, s.ranges, s.angles, s.range_min, s.range_max)
        if t.lost and trusted_when_lost is None:
            trusted_when_lost = t.trusted_pose
    # where its scans last matched the map (the explorer's way back): the last scan before the blind stretch
    assert math.dist(trusted_when_lost[:2], scans[24].truth[:2]) < 0.05, (trusted_when_lost, scans[24].truth)
    assert t.losses == 1 + sum("a scan of" in w for w in warnings)   # the blind stretch, then a few jumps
    still = [w for w in warnings if "still lost" in w]
    assert len(still) >= 2, warnings
    assert all(re.search(r"\d+ relocalizations? refused, the last because 0 usable end points \(< 40\)", w)
               for w in still), still
    lost_at = next(i for i, w in enumerate(warnings) if "provisional until" in w)
    found_at = next(i for i, w in enumerate(warnings) if "relocalized after" in w)
    assert all(lost_at < warnings.index(w) < found_at for w in still), warnings
    assert not any("still lost" in w for w in _blind_drive(relocalize=True)[2])   # 10 m: not for 1.2 m lost


def test_with_a_gyro_the_relocalization_searches_only_near_the_gyro_heading():
    """A lost robot's estimate 0.1 rad off: the full search (±reloc_yaw) finds the heading back;
    with a gyro holding the heading the search spans only ±reloc_yaw_gyro (a live run relocalized
    3.6° off its gyro's heading, onto the wrong walls), and a pose that far off is refused, not
    forced onto the map at the window's edge."""
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0)])
    true = (-0.8, 0.2, 0.4)
    guess = (true[0], true[1], true[2] + 0.1)
    m = CorrelativeMatcher()
    points = m.end_points(scan(world, true), ANGLES, R_MIN, R_MAX)
    full = m.relocalize(g, guess, *points)
    assert full and abs(full.pose[2] - true[2]) < 0.015 and math.hypot(full.pose[0] - true[0], full.pose[1] - true[1]) < 0.06
    near = m.relocalize(g, guess, *points, gyro=True)
    assert not near and "edge" in near.reason, near
    held = m.relocalize(g, (true[0] + 0.2, true[1], true[2] + 0.01), *points, gyro=True)   # the gyro's heading
    assert held and math.hypot(held.pose[0] - true[0], held.pose[1] - true[1]) < 0.06, held


def test_with_a_gyro_a_pose_turned_off_its_heading_is_refused():
    """A pose 0.03 rad off the gyro's heading lies inside the search (±reloc_yaw_gyro) and is found
    without a gyro, but a gyro drifts far less than that while a robot is lost: with one it is refused
    (a live run relocalized 1.9° off a heading the gyro held to 0.2°, and the gyro kept it there)."""
    world = room_world()
    g = _room_map(world, [(-2.0, -1.0, 0.0), (-1.5, 1.2, 1.0), (0.0, -1.2, 2.0)])
    true = (-0.8, 0.2, 0.4)
    guess = (true[0] + 0.2, true[1], true[2] + 0.03)
    m = CorrelativeMatcher()
    assert m.config.reloc_turn_gyro < 0.03 < m.config.reloc_yaw_gyro - m.config.reloc_yaw_step
    points = m.end_points(scan(world, true), ANGLES, R_MIN, R_MAX)
    free = m.relocalize(g, guess, *points)
    assert free and abs(free.pose[2] - true[2]) < 0.01, free
    held = m.relocalize(g, guess, *points, gyro=True)
    assert not held and held.pose == guess and "off the gyro's heading" in held.reason, held


def test_the_relocalization_window_grows_more_slowly_with_a_gyro():
    """With the heading held by a gyro, the wheels' drift is their slip along the path (0.1 m after
    18 m in mundo); a window grown as fast as without one let a robot lost 46 m relocalize 2.5 m off."""
    cfg = MapperConfig()
    assert cfg.reloc_reach(3.0, gyro=True) == cfg.reloc_reach(3.0, gyro=False) == cfg.matcher.reloc_xy
    assert cfg.reloc_reach(46.0, gyro=False) == cfg.reloc_max_xy
    assert cfg.reloc_reach(46.0, gyro=True) == pytest.approx(46.0 * cfg.reloc_growth_gyro)
    assert cfg.reloc_reach(46.0, gyro=True) < 1.0
    with pytest.raises(ParamError, match="reloc_growth_gyro"):
        MapperConfig(reloc_growth_gyro=-0.01)


def _gyro_jump_scans(jump: float):
    """Drive the room with a gyro, the odometry's position sliding ``jump`` m sideways (the heading
    held) while the laser sees nothing for 1.2 m, then the walls again: the scans as recorded."""
    world = room_world()
    blind = range(25, 45)
    scans = []
    for k in range(80):
        true = (-2.6 + 0.06 * k, -1.2 + 0.01 * k, 0.1 * math.sin(0.2 * k))
        slid = jump * min(max(k - blind.start, 0), len(blind)) / len(blind)
        ranges = np.full(360, np.inf) if k in blind else scan(world, true)
        scans.append(RecordedScan("a", 0.2 * k, (true[0], true[1] + slid, true[2]), ranges, ANGLES, R_MIN, R_MAX,
                                  true, heading=true[2]))
    return scans


def _gyro_jump_drive(jump: float, cfg: MapperConfig):
    """The mapper's track and warnings after :func:`_gyro_jump_scans`, and the true end pose."""
    scans = _gyro_jump_scans(jump)
    mapper, warnings = _fed(scans, cfg)
    return mapper.robots["a"], warnings, scans[-1].truth


def test_with_a_gyro_a_relocalization_moves_the_robot_no_farther_than_its_wheels_can_have_slipped():
    """With the heading held, odometry drifts by the wheels' slip alone, a few cm over metres; in mundo
    the relocalizations that moved a robot 0.55 m were onto the wrong walls. A move beyond
    ``reloc_move_gyro`` + ``reloc_move_per_m_gyro`` · (m lost) is refused and named; a small one is taken."""
    cfg = MapperConfig(grid=SMALL, lost_warning_every=1.0)
    assert cfg.reloc_max_move(5.3, gyro=True) < 0.3 and cfg.reloc_max_move(5.3, gyro=False) == math.inf
    small, _, true = _gyro_jump_drive(0.12, cfg)
    assert small.relocalizations >= 1 and not small.lost
    assert math.hypot(small.pose[0] - true[0], small.pose[1] - true[1]) < 0.06, small.pose
    far, warnings, _ = _gyro_jump_drive(0.45, cfg)
    assert far.lost and far.relocalizations == 0, far
    assert sum("a: a relocalization refused: it would move the robot" in w for w in warnings) == 1, warnings
    assert any(re.search(r"the last because it would move the robot 0\.4\d m, farther than its odometry "
                         r"can have drifted in \d\.\d m lost \(0\.2\d m\)", w) for w in warnings), warnings
    lines = []
    replay(_gyro_jump_scans(0.45), cfg, trace=lines.append)
    refused = [line for line in lines if "a relocalization refused as too far: true error" in line]
    assert len(refused) == 1 and float(refused[0].split("true error ")[1].split()[0]) > 0.3, lines
    wide, _, _ = _gyro_jump_drive(0.45, MapperConfig(grid=SMALL, reloc_move_gyro=0.6))
    assert wide.relocalizations >= 1 and not wide.lost
    assert math.hypot(wide.pose[0] - true[0], wide.pose[1] - true[1]) < 0.06, wide.pose
    with pytest.raises(ParamError, match="reloc_move_per_m_gyro"):
        MapperConfig(reloc_move_per_m_gyro=-0.01)


def test_a_relocalization_within_a_local_match_s_reach_keeps_what_the_prior_says(monkeypatch):
    """The wide search has no motion prior: where a wall's faces are mapped a cell or two apart it may
    land 0.1 m off a pose that was right (in mundo: a robot 0.05 m off after 67 m lost moved to
    0.10 m off, and the whole map with it). A found pose within ``search_xy`` of the one the robot had
    is re-matched from that one, whose prior weighs the move: a search made to land 0.1 m off
    leaves the robot where it was; a move beyond the local match's reach stays the search's."""
    found = CorrelativeMatcher.relocalize

    def off_by(shift):
        def relocalize(self, *args, **kwargs):
            r = found(self, *args, **kwargs)
            return dataclasses.replace(r, pose=(r.pose[0] + shift, r.pose[1], r.pose[2])) if r else r
        return relocalize

    monkeypatch.setattr(CorrelativeMatcher, "relocalize", off_by(0.1))
    near, warnings, true = _gyro_jump_drive(0.0, MapperConfig(grid=SMALL))
    assert near.relocalizations >= 1 and not near.lost
    assert math.hypot(near.pose[0] - true[0], near.pose[1] - true[1]) < 0.05, near.pose
    assert all("corrected by (+0.00 m," in w or "corrected by (-0.00 m," in w for w in warnings if "relocalized" in w), warnings
    monkeypatch.setattr(CorrelativeMatcher, "relocalize", off_by(0.2))
    far, _, _ = _gyro_jump_drive(0.0, MapperConfig(grid=SMALL, reloc_move_gyro=0.5))
    assert far.relocalizations >= 1 and math.hypot(far.pose[0] - true[0], far.pose[1] - true[1]) > 0.15, far.pose
