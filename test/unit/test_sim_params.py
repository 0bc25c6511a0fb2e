"""The simulator's typed parameters and URDF geometry (no pybullet, no ROS)."""
import math
import os
import xml.etree.ElementTree as ET

import pytest

from path_planning.control import ControllerParams
from path_planning.sim.params import ParamError, RobotSpec, SimParams, parse_robots
from path_planning.sim.robot import Pose2D, WheelOdometry, read_geometry


def test_defaults_are_the_thesis_launch():
    p = SimParams()
    assert [(r.name, r.x, r.y, r.yaw) for r in p.robots] == [("r1", 0.0, 0.0, 0.0), ("r2", 2.11, 2.44, 0.0)]
    assert (p.max_linear, p.max_angular, p.cmd_timeout) == (0.22, 2.84, 0.5)
    assert (p.lidar_beams, p.lidar_range_min, p.lidar_range_max, p.lidar_rate) == (360, 0.12, 3.5, 5.0)
    # /clock at least at the controllers' rate (every control tick wakes on one), at most every step
    assert ControllerParams().rate <= p.clock_rate <= p.step_rate
    assert p.wheel_tf_rate <= p.odom_rate


def test_from_dict_types_and_robots():
    p = SimParams.from_dict({"rtf": 0, "gui": "false", "seed": 3,
                             "robots": [{"name": "a", "x": 1, "y": -2}, {"name": "b", "yaw": 1.5}]})
    assert p.rtf == 0.0 and p.gui is False and p.seed == 3
    assert p.robots == (RobotSpec("a", 1.0, -2.0, 0.0), RobotSpec("b", 0.0, 0.0, 1.5))


@pytest.mark.parametrize("d, words", [
    ({"rft": 1.0}, ["unknown parameter", "rft"]),
    ({"rtf": "fast"}, ["rtf", "number"]),
    ({"rtf": -1.0}, ["rtf", ">= 0"]),
    ({"seed": 1.5}, ["seed", "integer"]),
    ({"robots": [{"name": "r1"}, {"name": "r1", "x": 1}]}, ["r1", "twice"]),
    ({"robots": [{"name": "r1", "z": 1}]}, ["robots[0]", "z"]),
    ({"robots": [{"name": "1bad"}]}, ["1bad", "ROS name"]),
    ({"robots": []}, ["robots", "empty"]),
    ({"robots": "r1"}, ["robots", "list"]),
    ({"odom_rate": 1000.0}, ["odom_rate", "physics_rate"]),
    ({"clock_rate": 200.0}, ["clock_rate", "step_rate"]),
    ({"clock_rate": 0.0}, ["clock_rate", "positive"]),
    ({"sync_publish": "yes"}, ["sync_publish", "true or false"]),
    ({"await_controllers": "r1 r3"}, ["await_controllers", "r3", "not among the robots"]),
    ({"await_controllers": 3}, ["await_controllers", "robot names"]),
    ({"controllers_timeout": -1.0}, ["controllers_timeout", ">= 0"]),
])
def test_bad_params_name_the_key(d, words):
    with pytest.raises(ParamError) as e:
        SimParams.from_dict(d)
    for w in words:
        assert w in str(e.value)


def test_awaited_controllers_from_a_string_or_a_list():
    assert SimParams.from_dict({"await_controllers": "r1 r2"}).await_controllers == ("r1", "r2")
    assert SimParams.from_dict({"await_controllers": ["r2"]}).await_controllers == ("r2",)
    assert SimParams.from_dict({"await_controllers": ""}).await_controllers == ()


def test_a_start_wait_that_cannot_apply_is_named():
    assert SimParams(rtf=0.0, await_controllers=("r1",), await_mapper=True).ignored_waits() == ()
    lines = SimParams(rtf=1.0, await_controllers=("r1", "r2"), await_mapper=True).ignored_waits()
    assert len(lines) == 2 and "await_controllers (r1, r2) is ignored: rtf is 1, not 0" in lines[0], lines
    assert "await_mapper is ignored: rtf is 1" in lines[1], lines
    assert "lockstep_lag is 0" in SimParams(rtf=0.0, lockstep_lag=0.0, await_controllers=("r1",)).ignored_waits()[0]
    assert SimParams(rtf=0.0, mapper_timeout=0.0, await_mapper=True).ignored_waits() == (
        "await_mapper is ignored: mapper_timeout is 0, so the first scans do not wait for a mapper",)
    assert SimParams(rtf=1.0).ignored_waits() == ()


def test_parse_robots_rejects_non_numbers():
    with pytest.raises(ParamError, match="x must be a number"):
        parse_robots([{"name": "r1", "x": "zero"}])


def test_urdf_geometry_is_robotis_burger(root):
    urdf = os.path.join(root, "urdf", "turtlebot3_burger.urdf")
    g = read_geometry(urdf)
    assert g.wheel_radius == pytest.approx(0.033)
    assert g.wheel_separation == pytest.approx(0.160)
    assert g.scan_offset == pytest.approx((-0.032, 0.0, 0.182))
    robot = ET.parse(urdf).getroot()
    joints = {j.get("name"): j for j in robot.findall("joint")}
    chain = {j.find("child").get("link"): j.find("parent").get("link") for j in joints.values()}
    assert chain["base_link"] == "base_footprint" and chain["base_scan"] == "base_link"
    assert joints["wheel_left_joint"].get("type") == joints["wheel_right_joint"].get("type") == "continuous"
    assert "caster_back_link" in chain
    for link in robot.findall("link"):  # primitive shapes only: rviz cannot resolve package:// meshes here
        assert link.find(".//mesh") is None, link.get("name")
    # every link that collides also has mass
    for link in robot.findall("link"):
        if link.find("collision") is not None:
            assert float(link.find("inertial/mass").get("value")) > 0


def test_wheel_odometry_integrates_arcs_exactly():
    g = read_geometry(os.path.join(os.path.dirname(__file__), "..", "..", "urdf", "turtlebot3_burger.urdf"))
    odo = WheelOdometry(g, Pose2D(1.0, 2.0, 0.0), (0.0, 0.0))
    # a quarter circle of radius R, in 10 increments: both wheels on arcs about the same centre
    R, n = 0.5, 10
    half = g.wheel_separation / 2.0
    for k in range(1, n + 1):
        th = math.pi / 2 * k / n
        odo.update(((R - half) * th / g.wheel_radius, (R + half) * th / g.wheel_radius))
    assert odo.pose.x == pytest.approx(1.0 + R, abs=1e-9)
    assert odo.pose.y == pytest.approx(2.0 + R, abs=1e-9)
    assert odo.pose.yaw == pytest.approx(math.pi / 2, abs=1e-9)


def test_pose_compose_inverse():
    a = Pose2D(1.0, -2.0, 0.7)
    b = Pose2D(0.3, 0.4, -2.0)
    c = a.compose(b).compose(b.inverse())
    assert (c.x, c.y, c.yaw) == pytest.approx((a.x, a.y, a.yaw))
