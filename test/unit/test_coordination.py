"""N kinematic robots with the fleet coordination: crossing, head-on through a corridor too narrow to
pass, swapping corners, parked robots in the way; the deadlock detector and its resolution."""
import os

import numpy as np
import pytest

from path_planning.control import PathFollower, unicycle_step
from path_planning.coordination import (CoordinationParams, Coordinator, DeadlockDetector, Peer, in_way,
                                        parked_obstacles, point_to_polyline, remaining_path, siding_candidates)
from path_planning.mission import Mission, State
from path_planning.params import PlannerParams
from path_planning.planners import make_checker
from path_planning.world import World, build_world, load_world

DT = 0.05
ROBOT_RADIUS = 0.11   # the Burger's half-diagonal
HERE = os.path.dirname(os.path.abspath(__file__))
CORRIDOR = os.path.join(HERE, "..", "worlds", "corridor.world")


def peers_of(missions, poses):
    return {r: m.peer(poses[r]) for r, m in missions.items()}


def drive(missions, poses, world=None, t_max=300.0):
    """Drive the missions on the unicycle model; returns (min centre distance, wall hits, events, t)."""
    names = list(missions)
    min_dist, hits, events, t = np.inf, [], [], 0.0
    while t < t_max and any(m.state == State.DRIVING for m in missions.values()):
        peers = peers_of(missions, poses)
        for r in names:
            tick = missions[r].tick(poses[r], peers, DT)
            events += [(round(t, 2), r, e.kind) for e in tick.events]
            poses[r] = unicycle_step(poses[r], tick.u, tick.w, DT)
            if world is not None and world.box_at(poses[r][0], poses[r][1], margin=ROBOT_RADIUS):
                hits.append((r, tuple(np.round(poses[r][:2], 2))))
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                min_dist = min(min_dist, float(np.linalg.norm(poses[a][:2] - poses[b][:2])))
        t += DT
    return min_dist, hits, events, t


def fleet(world, queries, algorithm="visibility", **kw):
    missions, poses = {}, {}
    for i, (r, (start, goal)) in enumerate(queries.items()):
        params = PlannerParams.from_dict({"algorithm": algorithm, "seed": 10 + i})
        missions[r] = Mission(r, world, params, priority=i, **kw)
        heading = np.arctan2(goal[1] - start[1], goal[0] - start[0])
        poses[r] = np.array([start[0], start[1], heading])
    for r, (start, goal) in queries.items():
        assert missions[r].plan_to(goal, poses[r]), missions[r].result.reason
    return missions, poses


def assert_all_arrive(missions, poses, goals, result, clearance=2 * ROBOT_RADIUS + 0.05):
    min_dist, hits, events, t = result
    assert not hits, hits
    assert min_dist > clearance, f"robots came {min_dist:.2f} m close; events {events}"
    for r, m in missions.items():
        assert m.state == State.ARRIVED and m.record.arrived, (r, m.state, events)
        assert np.linalg.norm(poses[r][:2] - np.asarray(goals[r])) < 0.1, (r, poses[r], events)


CROSS = {"r1": ((0.0, -2.0), (0.0, 2.0)), "r2": ((-2.0, 0.0), (2.0, 0.0))}


def open_world():
    return World(bounds=(-6.0, 6.0, -6.0, 6.0))


def test_uncoordinated_robots_would_collide():
    followers = [PathFollower(np.array(q)) for q in CROSS.values()]
    poses = [np.array([*q[0], np.arctan2(q[1][1] - q[0][1], q[1][0] - q[0][0])]) for q in CROSS.values()]
    min_dist = np.inf
    for _ in range(600):
        cmds = [f.step(pz, DT) for f, pz in zip(followers, poses)]
        poses = [unicycle_step(pz, c.u, c.w, DT) for pz, c in zip(poses, cmds)]
        min_dist = min(min_dist, float(np.linalg.norm(poses[0][:2] - poses[1][:2])))
    assert min_dist < 2 * ROBOT_RADIUS     # two Burgers overlap


def test_crossing_robots_keep_apart_and_both_arrive():
    world = open_world()
    missions, poses = fleet(world, CROSS)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in CROSS.items()}, drive(missions, poses, world))


@pytest.mark.parametrize("offset", [-1.0, -0.5, 0.0, 0.5, 1.0])
def test_crossing_with_different_timings(offset):
    queries = {"r1": ((0.0, -2.0 + offset), (0.0, 2.0)), "r2": ((-2.0, 0.0), (2.0, 0.5))}
    world = open_world()
    missions, poses = fleet(world, queries)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, drive(missions, poses, world))


def test_head_on_swap_through_a_corridor_too_narrow_to_pass():
    """The issue's reproduction stopped 0.38 m apart for ever; now r2 gives way out of the corridor."""
    world = load_world(CORRIDOR)
    queries = {"r1": ((-2.5, 0.0), (2.5, 0.0)), "r2": ((2.5, 0.0), (-2.5, 0.0))}
    missions, poses = fleet(world, queries)
    result = drive(missions, poses, world)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, result)
    gave_way = [(r, k) for _, r, k in result[2] if k in ("gave_way", "arrived")]
    assert gave_way[0] == ("r2", "gave_way")
    if ("r1", "gave_way") in gave_way:   # only once parked on its goal, to let r2 by
        assert gave_way.index(("r1", "arrived")) < gave_way.index(("r1", "gave_way"))


def test_head_on_inside_the_corridor_both_already_in():
    """Both robots start inside the corridor facing each other: the lower-ranked one backs out."""
    world = load_world(CORRIDOR)
    queries = {"r1": ((-1.2, 0.0), (2.5, 0.5)), "r2": ((0.6, 0.0), (-2.5, -0.5))}
    missions, poses = fleet(world, queries)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, drive(missions, poses, world))


def test_shared_corridor_same_direction_follow():
    world = load_world(CORRIDOR)
    queries = {"r1": ((-2.5, 0.0), (2.5, 1.0)), "r2": ((-3.5, 0.3), (2.5, -1.0))}
    missions, poses = fleet(world, queries)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, drive(missions, poses, world))


@pytest.mark.parametrize("algorithm", ["visibility", "rrt"])
def test_four_robots_swap_diagonal_corners_through_the_thesis_centre(algorithm):
    world, _ = build_world(obstacles="prueba1")
    corners = [(0.6, 1.8), (-1.0, 1.8), (-1.0, -1.2), (0.6, -1.2)]
    queries = {f"r{i + 1}": (corners[i], corners[(i + 2) % 4]) for i in range(4)}
    missions, poses = fleet(world, queries, algorithm=algorithm)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, drive(missions, poses, world))


def test_parked_robot_on_the_way_gives_way_and_returns():
    world = load_world(CORRIDOR)
    queries = {"r1": ((0.0, 0.0), (0.2, 0.0)), "r2": ((-2.5, 0.0), (2.5, 0.0))}
    missions, poses = fleet(world, queries)
    result = drive(missions, poses, world)
    assert_all_arrive(missions, poses, {r: q[1] for r, q in queries.items()}, result)
    assert ("r1", "gave_way") in [(r, k) for _, r, k in result[2]]
    assert missions["r1"].returning


def test_deadlock_detector_fires_after_waiting_without_progress():
    det = DeadlockDetector(CoordinationParams(deadlock_after=1.0))
    pose = np.array([0.0, 0.0, 0.0])
    r1 = Peer("r1", 0, (1.0, 0.0, 0.0), np.array([[1.0, 0.0], [3.0, 0.0]]))
    fired = [det.update(pose, r1, 0.1) for _ in range(12)]
    assert fired[:10] == [None] * 10 and fired[10:].count("r1") == 1
    assert det.update(pose + [0.2, 0, 0], r1, 0.1) is None        # progress resets it
    assert all(det.update(pose, None, 0.1) is None for _ in range(30))  # not waiting: never fires
    moving = [Peer("r1", 0, (1.0 + 0.01 * k, 0.0, 0.0), r1.remaining) for k in range(40)]
    assert all(det.update(pose, q, 0.1) is None for q in moving)    # waiting for a robot that moves on


def test_deadlock_with_a_lower_ranked_blocker_that_does_not_move_is_resolved():
    """r2 waits for r3 (which ranks lower and ignores it: a frozen peer). After two deadlock
    periods r2 gives way itself (r3 stands in the only corridor, so r2 cannot arrive; it never touches r3)."""
    world = load_world(CORRIDOR)
    m = Mission("r2", world, PlannerParams.from_dict({"algorithm": "visibility"}), priority=1,
                coordination=CoordinationParams(deadlock_after=1.0))
    pose = np.array([-2.5, 0.0, 0.0])
    assert m.plan_to((2.5, 0.0), pose)
    frozen = np.array([-1.0, 0.0, np.pi])
    peer = {"r3": Peer("r3", 2, frozen, np.array([[-1.0, 0.0], [-3.5, 0.0]]))}  # wants to go where r2 is
    kinds = drive_alone(m, pose, peer, 6000, frozen[:2])
    assert "deadlock" in kinds and "gave_way" in kinds, kinds


def drive_alone(m, pose, peers, steps, keep_from):
    """Drive one mission among fixed peers; every step stays two half-diagonals from ``keep_from``."""
    kinds = []
    for _ in range(steps):
        if m.state != State.DRIVING:
            break
        tick = m.tick(pose, peers, DT)
        kinds += [e.kind for e in tick.events]
        pose = unicycle_step(pose, tick.u, tick.w, DT)
        assert np.linalg.norm(pose[:2] - keep_from) > 2 * ROBOT_RADIUS
    return kinds


def test_blocked_by_parked_robot_replans_around_it():
    """A parked peer that does not give way (no siding of its own) is a deadlock; the resolution
    replans around it with its corridor blocked."""
    world, _ = build_world(obstacles="prueba1")
    m = Mission("r2", world, PlannerParams.from_dict({"algorithm": "rrt", "seed": 3, "rrt": {"sigma": 0.5}}),
                priority=1, coordination=CoordinationParams(deadlock_after=1.0))
    pose = np.array([-5.0, -4.5, 0.0])
    assert m.plan_to((-5.0, -2.5), pose)
    parked_at = m.follower.path.at(1.0)[0]
    parked = {"r1": Peer("r1", 0, (*parked_at, 0.0), parked_at.reshape(1, 2), parked=True)}
    kinds = drive_alone(m, pose, parked, 4000, parked_at)
    assert m.state == State.ARRIVED and m.record.replans >= 1
    assert "deadlock" in kinds and "replanned" in kinds


def test_higher_priority_robot_does_not_yield():
    c = Coordinator("r1", 0)
    other = Peer("r2", 1, (1.0, 1.0, 0.0), np.array([[1.0, 1.0], [1.0, -1.0]]))
    d = c.decide((0.0, 0.0, 0.0), np.array([[0.0, 0.0], [2.0, 0.0]]), {"r2": other})
    assert d.scale == 1.0 and not d.give_way_to


def test_lower_ranked_robot_in_the_way_is_told_to_give_way():
    c = Coordinator("r2", 1)
    r1 = Peer("r1", 0, (-2.0, 0.0, 0.0), np.array([[-2.0, 0.0], [2.0, 0.0]]))
    assert c.decide((1.0, 0.2, np.pi), np.array([[1.0, 0.2], [-2.0, 0.2]]), {"r1": r1}).give_way_to == ["r1"]
    # a parked robot ranks below every moving one, whatever its priority
    c1 = Coordinator("r1", 0)
    r2 = Peer("r2", 1, (-2.0, 0.0, 0.0), np.array([[-2.0, 0.0], [2.0, 0.0]]))
    assert c1.decide((1.0, 0.2, 0.0), np.array([[1.0, 0.2]]), {"r2": r2}, done=True).give_way_to == ["r2"]
    # just behind a robot is not in its way
    assert not in_way((-2.3, 0.0), r1, 0.5) and in_way((-1.5, 0.1), r1, 0.5)


def test_far_peers_are_skipped_by_a_bound_that_never_exceeds_the_distance():
    """The bounding-box gap that lets each control step skip far peers is a lower bound of the
    distance to the path (were it not, a peer in the way could be skipped)."""
    from path_planning.coordination import _box_gap, bounding_box
    rng = np.random.default_rng(3)
    for _ in range(500):
        poly = rng.uniform(-3, 3, size=(rng.integers(2, 8), 2))
        pt = rng.uniform(-6, 6, size=2)
        gap, dist = _box_gap(pt, bounding_box(poly)), point_to_polyline(pt[None], poly)[0]
        assert gap <= dist + 1e-12
        assert (gap == 0.0) == (poly.min(axis=0) <= pt).all() & (pt <= poly.max(axis=0)).all()


def test_a_peer_box_given_or_computed_is_its_remaining_paths():
    rem = np.array([[0.0, 1.0], [2.0, -1.0], [1.0, 3.0]])
    assert Peer("a", 0, (0.0, 1.0, 0.0), rem).box == (0.0, -1.0, 2.0, 3.0)
    assert Peer("a", 0, (0.0, 1.0, 0.0), rem, bounds=(9.0, 9.0, 9.0, 9.0)).box == (9.0, 9.0, 9.0, 9.0)


def test_sidings_lie_outside_every_band_and_in_free_space():
    world = load_world(CORRIDOR)
    checker = make_checker(world, PlannerParams())
    band = np.array([[-3.0, 0.0], [3.0, 0.0]])
    cands = siding_candidates(checker, (2.0, 0.0), [band], [(2.0, 0.0)])
    assert len(cands) > 10
    assert np.all(point_to_polyline(cands, band) >= 0.65 - 1e-9)
    assert all(checker.point_free(*c) for c in cands[:50])
    d = np.linalg.norm(cands - [2.0, 0.0], axis=1)
    assert np.all(np.diff(d) >= -1e-9)
    x0, x1, y0, y1 = checker.bounds   # a robot that overshoots a siding stays inside the bounds
    assert np.all((cands[:, 0] >= x0 + 0.5) & (cands[:, 0] <= x1 - 0.5) & (cands[:, 1] >= y0 + 0.5) & (cands[:, 1] <= y1 - 0.5))


def test_a_short_path_is_cut_where_the_numpy_search_cuts_it():
    """remaining_path searches paths of up to SHORT_PATH points in plain Python: the same cut as
    geometry.nearest_on_polyline, over random paths, points on them, beside them and at vertices."""
    from path_planning.coordination import SHORT_PATH, _nearest_on_short
    from path_planning.geometry import nearest_on_polyline
    rng = np.random.default_rng(7)
    for k in [2, 3, 12, SHORT_PATH]:
        for _ in range(200):
            path = np.cumsum(rng.uniform(-0.6, 0.6, (k, 2)), axis=0)
            q = path[rng.integers(k)] + (rng.normal(0, 0.3, 2) if rng.random() < 0.7 else 0.0)
            i, x, y = nearest_on_polyline(q, path)
            j, u, v = _nearest_on_short(path.tolist(), float(q[0]), float(q[1]))
            assert (i, pytest.approx(x), pytest.approx(y)) == (j, u, v)
    long = np.column_stack([np.linspace(0, 10, SHORT_PATH + 1), np.zeros(SHORT_PATH + 1)])
    assert remaining_path(long, (5.05, 0.2))[0].tolist() == pytest.approx([5.05, 0.0])


def test_geometry_helpers_and_params():
    assert point_to_polyline(np.array([[1.0, 1.0]]), np.array([[0, 0], [2, 0]]))[0] == pytest.approx(1.0)
    assert point_to_polyline(np.array([[3.0, 4.0]]), np.array([[0.0, 0.0]]))[0] == pytest.approx(5.0)
    rem = remaining_path(np.array([[0, 0], [2, 0], [2, 2]]), (2.1, 1.0))
    assert rem.tolist() == [[2.0, 1.0], [2.0, 2.0]]
    with pytest.raises(ValueError, match="safe_distance"):
        CoordinationParams(safe_distance=0)
    boxes = parked_obstacles({"r1": Peer("r1", 0, (0.0, 0.3, 0.0), np.array([[0.0, 0.3]]), parked=True)}, 0.3)
    assert len(boxes) == 1 and boxes[0].contains(0.0, 0.3)
    assert boxes[0].size_x / 2 + 0.3 >= CoordinationParams().safe_distance



def cross_a_higher_robot_that_never_clears(starve_after, steps=2000):
    """r1 ranks first and stays on its way with a path across r2's route that never clears (as a
    higher robot that keeps receiving goals across it): r2 from (-3, 0) to (3, 0) on an open floor."""
    world = World(bounds=(-4.0, 4.0, -4.0, 4.0))
    m = Mission("r2", world, PlannerParams.from_dict({"algorithm": "visibility"}), priority=1,
                coordination=CoordinationParams(starve_after=starve_after))
    pose = np.array([-3.0, 0.0, 0.0])
    assert m.plan_to((3.0, 0.0), pose)
    r1 = np.array([0.0, 2.5, -np.pi / 2])
    kinds = drive_alone(m, pose, {"r1": Peer("r1", 0, r1, np.array([[0.0, 2.5], [0.0, -2.5]]))}, steps, r1[:2])
    return m, kinds


def test_a_robot_kept_waiting_by_a_higher_one_starves_then_ranks_first_and_arrives():
    m, kinds = cross_a_higher_robot_that_never_clears(starve_after=20.0)
    assert m.state == State.ARRIVED and "starving" in kinds, kinds
    starved, kinds = cross_a_higher_robot_that_never_clears(starve_after=1e6)   # without it: for ever
    assert starved.state == State.DRIVING and not starved.record.arrived and "starving" not in kinds
