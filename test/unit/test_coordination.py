"""Two kinematic robots on crossing paths: the fixed-priority reservation keeps them apart."""
import numpy as np
import pytest

from path_planning.control import PathFollower, unicycle_step
from path_planning.coordination import (CoordinationParams, Coordinator, Peer, parked_obstacles,
                                        point_to_polyline, remaining_path)

DT = 0.05


def run(paths, coordinated=True, t_max=120.0):
    """Drive robots (priority = index) along their paths; returns min centre distance and arrivals."""
    followers = [PathFollower(p) for p in paths]
    coords = [Coordinator(f"r{i + 1}", i) for i in range(len(paths))]
    poses = [np.array([p[0][0], p[0][1], np.arctan2(p[1][1] - p[0][1], p[1][0] - p[0][0])]) for p in paths]
    min_dist = np.inf
    t = 0.0
    while t < t_max and not all(f.done for f in followers):
        peers = {c.name: Peer(c.name, c.priority, poses[i],
                              remaining_path(followers[i].path.points, poses[i]) if not followers[i].done
                              else np.asarray(poses[i][:2]).reshape(1, 2), parked=followers[i].done)
                 for i, c in enumerate(coords)}
        new = []
        for i, f in enumerate(followers):
            scale = coords[i].speed_scale(poses[i], peers[coords[i].name].remaining, peers) if coordinated else 1.0
            cmd = f.step(poses[i], DT, speed_scale=scale)
            new.append(unicycle_step(poses[i], cmd.u, cmd.w, DT))
        poses = new
        min_dist = min(min_dist, float(np.linalg.norm(poses[0][:2] - poses[1][:2])))
        t += DT
    return min_dist, [f.done for f in followers], t


CROSS = [[(0.0, -2.0), (0.0, 2.0)], [(-2.0, 0.0), (2.0, 0.0)]]


def test_uncoordinated_robots_would_collide():
    min_dist, arrived, _ = run(CROSS, coordinated=False)
    assert min_dist < 0.22     # two Burgers (0.11 m half-diagonal) overlap


def test_crossing_robots_keep_apart_and_both_arrive():
    min_dist, arrived, t = run(CROSS)
    assert all(arrived)
    assert min_dist > 0.4


@pytest.mark.parametrize("offset", [-1.0, -0.5, 0.0, 0.5, 1.0])
def test_crossing_with_different_timings(offset):
    paths = [[(0.0, -2.0 + offset), (0.0, 2.0)], [(-2.0, 0.0), (1.0, 0.0), (1.0, 2.0)]]
    min_dist, arrived, _ = run(paths)
    assert all(arrived) and min_dist > 0.35


def test_parked_robot_blocks_and_is_named_for_replanning():
    c = Coordinator("r2", 1)
    parked = Peer("r1", 0, (0.0, 0.3, 0.0), np.array([[0.0, 0.3]]), parked=True)
    own = np.array([[-0.5, 0.0], [2.0, 0.0]])
    assert c.speed_scale((-0.5, 0.0, 0.0), own, {"r1": parked}) == 0.0
    assert c.blocked_by_parked == "r1"
    boxes = parked_obstacles({"r1": parked}, clearance=0.3)
    assert len(boxes) == 1 and boxes[0].contains(0.0, 0.3)
    # inflated by the clearance, the box keeps a planned path safe_distance from the parked robot
    assert boxes[0].size_x / 2 + 0.3 >= CoordinationParams().safe_distance
    moving = Peer("r1", 0, (0.0, 0.3, 0.0), np.array([[0.0, 0.3], [0.0, 3.0]]))
    assert c.speed_scale((-0.5, 0.0, 0.0), own, {"r1": moving}) == 0.0 and c.blocked_by_parked is None


def test_higher_priority_robot_does_not_yield():
    c = Coordinator("r1", 0)
    other = Peer("r2", 1, (1.0, 1.0, 0.0), np.array([[1.0, 1.0], [1.0, -1.0]]))
    assert c.speed_scale((0.0, 0.0, 0.0), np.array([[0.0, 0.0], [2.0, 0.0]]), {"r2": other}) == 1.0


def test_geometry_helpers_and_params():
    assert point_to_polyline(np.array([[1.0, 1.0]]), np.array([[0, 0], [2, 0]]))[0] == pytest.approx(1.0)
    assert point_to_polyline(np.array([[3.0, 4.0]]), np.array([[0.0, 0.0]]))[0] == pytest.approx(5.0)
    rem = remaining_path(np.array([[0, 0], [2, 0], [2, 2]]), (2.1, 1.0))
    assert rem.tolist() == [[2.0, 1.0], [2.0, 2.0]]
    with pytest.raises(ValueError, match="safe_distance"):
        CoordinationParams(safe_distance=0)
