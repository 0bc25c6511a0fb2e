"""Noiseless wheel odometry stays on the ground truth over a long route with turns (issue 13).

The drift was 0.5-1.1 m after a Prueba run: the wheel motors stepped to a new speed at the stall
torque, the tyres spun at every sharp turn-in-place start, and odometry counted the slip (0.1 rad
of heading after the first turn). The simulator now ramps the wheel speeds (``wheel_acceleration``).
"""
import math
import os

import pytest

pytest.importorskip("pybullet", reason="pybullet is not importable (it comes with the venv: make setup)")

from path_planning.control import PathFollower  # noqa: E402
from path_planning.sim import RobotSpec, SimParams, resolve_paths  # noqa: E402
from path_planning.sim.simulator import Simulator  # noqa: E402

ONE_WALL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "worlds", "one_wall.world")


def drive(route, **params):
    """Follow ``route`` on the ground truth; returns (distance driven, odometry - truth distance)."""
    x, y = route[0]
    p = resolve_paths(SimParams(world=ONE_WALL, robots=(RobotSpec("r1", x, y, 0.0),), rtf=0.0, **params))
    with Simulator(p) as sim:
        follower = PathFollower(route)
        driven, last, t = 0.0, None, 0.0
        sim.step()
        while not follower.done and t < 400.0:
            g = sim.truth("r1").pose
            cmd = follower.step((g.x, g.y, g.yaw), sim.period)
            sim.step({"r1": (cmd.u, cmd.w)})
            if last is not None:
                driven += math.hypot(g.x - last[0], g.y - last[1])
            last, t = (g.x, g.y), t + sim.period
        sim.run(0.5, {"r1": (0.0, 0.0)})
        o, g = sim.odometry("r1").pose, sim.truth("r1").pose
        assert follower.done, "the robot did not finish the route"
        return driven, math.hypot(o.x - g.x, o.y - g.y)


SQUARES = [(-1.5, -1.0), (0.5, -1.0), (0.5, 1.0), (-1.5, 1.0)] * 2 + [(-1.5, -1.0), (0.0, 0.5), (-1.0, -0.5)]


def test_noiseless_odometry_drifts_under_2_percent_over_a_long_route_with_turns():
    driven, drift = drive(SQUARES)
    assert driven > 15.0
    assert drift < 0.02 * driven, f"odometry {drift:.3f} m from the truth after {driven:.1f} m"


def test_a_motor_step_at_full_torque_slips_which_is_why_the_ramp_exists():
    """Without the ramp (an unlimited acceleration) the same route drifts several times more."""
    _, ramped = drive(SQUARES)
    _, stepped = drive(SQUARES, wheel_acceleration=1e6)
    assert stepped > 2.0 * ramped
