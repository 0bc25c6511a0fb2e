"""Two missions on the kinematic model: Prueba 1's queries, both robots arrive, no wall, no crash."""
import numpy as np
import pytest

from path_planning.control import unicycle_step
from path_planning.mission import Mission, State
from path_planning.params import load_params
from path_planning.world import build_world

ROBOT_RADIUS = 0.11   # the Burger's half-diagonal
QUERIES = {"r1": ((3.0, -2.0), (-2.5, -0.5)), "r2": ((2.0, 3.0), (-0.5, -4.0))}


def drive(missions, poses, world, t_max=400.0, dt=0.05):
    min_dist, wall_hits, t = np.inf, [], 0.0
    while t < t_max and any(m.state == State.DRIVING for m in missions.values()):
        peers = {r: m.peer(poses[r]) for r, m in missions.items()}
        for r, m in missions.items():
            tick = m.tick(poses[r], peers, dt)
            poses[r] = unicycle_step(poses[r], tick.u, tick.w, dt)
            box = world.box_at(poses[r][0], poses[r][1], margin=ROBOT_RADIUS)
            if box is not None:
                wall_hits.append((r, box.name, tuple(np.round(poses[r][:2], 2))))
        min_dist = min(min_dist, float(np.linalg.norm(poses["r1"][:2] - poses["r2"][:2])))
        t += dt
    return min_dist, wall_hits


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_prueba1_rrt_both_arrive_without_contact(seed):
    world, _ = build_world(obstacles="prueba1")
    base = load_params().with_overrides(algorithm="rrt", sigma=0.7)
    missions = {r: Mission(r, world, base.with_overrides(seed=seed * 10 + i), priority=i)
                for i, r in enumerate(QUERIES)}
    poses = {r: np.array([*QUERIES[r][0], 0.0]) for r in QUERIES}
    for r, m in missions.items():
        assert m.plan_to(QUERIES[r][1], poses[r]), m.result.reason
    min_dist, hits = drive(missions, poses, world)
    assert not hits
    assert min_dist > 2 * ROBOT_RADIUS
    for r, m in missions.items():
        assert m.state == State.ARRIVED and m.record.arrived
        assert m.record.goal_error <= 0.1
        assert m.record.driven_distance >= 0.9 * m.record.path_length


def test_goal_inside_a_wall_is_refused_and_robot_stays():
    world, _ = build_world(obstacles="prueba1")
    m = Mission("r1", world, load_params().with_overrides(seed=1))
    r = m.plan_to((0.049, 3.102), (3.0, -2.0, 0.0))     # the centre of Wall_47
    assert not r and "Wall_47" in r.reason
    assert m.state == State.IDLE and m.tick((3.0, -2.0, 0.0), {}, 0.05).command == (0.0, 0.0)
    assert m.record.status == "GOAL_IN_COLLISION" and not m.record.success


def test_goal_error_is_final_at_rest_even_with_ticks_of_no_sim_time():
    """Ticks with dt 0 (two at one /clock) neither count as rest nor reset it: the goal error comes."""
    world, _ = build_world(obstacles="prueba1")
    m = Mission("r1", world, load_params().with_overrides(algorithm="rrt", seed=1))
    pose = np.array([3.0, -2.0, 0.0])
    assert m.plan_to((3.5, -2.0), pose)
    t = 0.0
    while m.state == State.DRIVING and t < 60.0:
        tick = m.tick(pose, {}, 0.05)
        pose = unicycle_step(pose, tick.u, tick.w, 0.05)
        t += 0.05
    assert m.state == State.ARRIVED
    final = False
    for k in range(40):   # at rest, every other tick of no sim time: 1 s of sim time in all
        m.tick(pose, {}, 0.05 if k % 2 else 0.0)
        final = final or m.take_outcome()
    assert final and m.record.goal_error <= 0.1
