"""The point-offset path follower on the kinematic model: arrival, limits, corner cutting."""
import math
import os

import numpy as np
import pytest
import yaml

from path_planning.control import (ControllerParams, PathFollower, Polyline, max_deviation, saturate,
                                   simulate, unicycle_step)

PATHS = {
    "L": [(0, 0), (2, 0), (2, 2)],
    "zigzag": [(0, 0), (1, 0.3), (2, -0.3), (3, 0.3), (4, 0)],
    "uturn": [(0, 0), (2, 0), (2, 0.6), (0, 0.6)],
}


def test_defaults_file_matches_dataclass(root):
    with open(os.path.join(root, "params", "controller.yaml")) as f:
        assert ControllerParams.from_dict(yaml.safe_load(f)) == ControllerParams()


@pytest.mark.parametrize("name", sorted(PATHS))
@pytest.mark.parametrize("heading", [0.0, math.pi, -2.0])
def test_arrives_on_goal_and_stays_near_path(name, heading):
    path = PATHS[name]
    r = simulate(path, (path[0][0], path[0][1], heading))
    assert r["arrived"]
    assert r["goal_error"] <= ControllerParams().goal_tolerance
    # the wheel axis stays well inside the 0.3 m clearance minus the robot's 0.11 m half-diagonal
    assert r["max_deviation"] < 0.06
    length = Polyline(path).length
    assert r["time"] < 1.5 * length / ControllerParams().v_ref + 5.0


def test_thesis_offset_cuts_corners_into_the_clearance():
    """Why the default offset is not the thesis's 0.5 m: the wheel axis cuts corners by ~l/2."""
    r = simulate(PATHS["uturn"], (0, 0, 0), ControllerParams(offset_l=0.5))
    assert r["arrived"]
    assert r["max_deviation"] > 0.2


def test_commands_respect_limits_and_stop_when_yielding():
    f = PathFollower(PATHS["L"])
    pose = np.array([0.0, 0.0, 0.0])
    for _ in range(100):
        c = f.step(pose, 0.05)
        assert abs(c.u) <= 0.22 + 1e-12 and abs(c.w) <= 2.84 + 1e-12
        pose = unicycle_step(pose, c.u, c.w, 0.05)
    s_before = f.s
    c = f.step(pose, 0.05, speed_scale=0.0)
    assert (c.u, c.w, c.done) == (0.0, 0.0, False) and f.s == s_before


def test_saturation_keeps_curvature():
    u, w = saturate(0.44, 1.0, 0.22, 2.84)
    assert u == pytest.approx(0.22) and w / u == pytest.approx(1.0 / 0.44)
    assert saturate(0.1, 0.1, 0.22, 2.84) == (0.1, 0.1)


def test_single_point_path_and_bad_params():
    r = simulate([(1.0, 0.0)], (0.0, 0.0, 0.0))
    assert r["arrived"] and r["goal_error"] <= 0.05
    with pytest.raises(ValueError, match="offset_l=-1"):
        ControllerParams(offset_l=-1)
    with pytest.raises(ValueError, match="unknown controller params"):
        ControllerParams.from_dict({"gain": 1})
    with pytest.raises(ValueError, match="at least one point"):
        Polyline([])


def test_unicycle_and_deviation_helpers():
    p = unicycle_step((0, 0, 0), 1.0, math.pi / 2, 1.0)      # quarter circle of radius 2/pi
    assert p == pytest.approx([2 / math.pi, 2 / math.pi, math.pi / 2])
    assert max_deviation(np.array([[1.0, 0.5]]), np.array([[0, 0], [2, 0]])) == pytest.approx(0.5)


def test_the_robot_reaches_the_goal_slowly_so_it_does_not_overrun_it():
    """Arrival at full speed left robots 4-5 cm past the goal once they had braked (the wheels take
    0.3 s to stop from 0.2 m/s); the carrot brakes instead, and the last command is slow."""
    f = PathFollower([(0, 0), (2, 0)])
    pose, u = np.array([0.0, 0.0, 0.0]), []
    for _ in range(1000):
        c = f.step(pose, 0.05)
        if c.done:
            break
        u.append(c.u)
        pose = unicycle_step(pose, c.u, c.w, 0.05)
    assert c.done
    assert max(u) > 0.19                                       # full speed on the way
    assert u[-1] < 0.05, u[-10:]
    braking = u[-1] ** 2 / (2 * 0.66)                          # the Burger's 0.66 m/s^2 wheel ramp
    assert f.goal_error(pose) + braking < 0.06
