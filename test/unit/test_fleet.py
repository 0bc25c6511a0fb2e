"""The fleet file: validation with did-you-mean, and the launch file and rviz config generated from it."""
import os
import xml.etree.ElementTree as ET

import pytest
import yaml

from path_planning.fleet import (FleetError, check_overrides, command_line_overrides, launch_xml, load_fleet,
                                  normalize_overrides, parse_fleet, rviz_config, write)
from path_planning.world import package_root

ROOT = package_root()
TEMPLATE = os.path.join(ROOT, "rviz", "path_planning.rviz")


def test_default_fleet_is_the_thesis_two_robots():
    fleet = load_fleet(os.path.join(ROOT, "params", "fleet.yaml"))
    assert fleet.names == ["r1", "r2"]
    assert fleet.robots[0].goal == (-2.5, -0.5) and fleet.robots[0].planner["rrt"]["sigma"] == 0.7


@pytest.mark.parametrize("data, needle", [
    ({"robots": [{"name": "r1", "spwan": [0, 0, 0]}]}, "did you mean 'spawn'"),
    ({"robots": [{"name": "r1", "spawn": [0, 0, 0], "planner": {"rrt": {"sigam": 0.5}}}]}, "did you mean 'rrt.sigma'"),
    ({"robots": [{"name": "r1", "spawn": [0, 0]}]}, "3 finite numbers"),
    ({"robots": [{"name": "r1", "spawn": [0, 0, 0]}, {"name": "r1", "spawn": [1, 0, 0]}]}, "used twice"),
    ({"robots": [{"name": "r1", "spawn": [0, 0, 0], "priority": 0}, {"name": "r2", "spawn": [1, 0, 0], "priority": 0}]},
     "share a priority"),
    ({"robot": []}, "did you mean 'robots'"),
])
def test_bad_fleet_files_fail_naming_the_key(data, needle):
    with pytest.raises(FleetError, match=needle.replace("(", r"\(").replace(".", r"\.")):
        parse_fleet(data)


def test_launch_and_rviz_have_one_of_everything_per_robot(tmp_path):
    fleet = load_fleet(os.path.join(ROOT, "test", "fleets", "corners.yaml"))
    root = ET.fromstring(launch_xml(fleet, "x.rviz"))
    groups = [g for g in root.iter("group") if g.get("ns")]
    assert [g.get("ns") for g in groups] == ["r1", "r2", "r3", "r4"]
    planner = groups[2].find("node")
    params = {p.get("name"): p.get("value") for p in planner.findall("param")}
    assert params["priority"] == "2" and "goal_r3" in params["goal"]
    loaded = {r.get("param"): yaml.safe_load(r.text) for r in planner.findall("rosparam") if r.text}
    assert loaded["planner"]["seed"] == 3 and loaded["planner"]["algorithm"] == "rrt"
    assert yaml.safe_load([r for r in root.iter("rosparam") if r.get("param") == "/fleet/robots"][0].text) == \
        ["r1", "r2", "r3", "r4"]
    cfg = yaml.safe_load(rviz_config(fleet, TEMPLATE))
    tools = cfg["Visualization Manager"]["Tools"]
    assert [t["Topic"] for t in tools if t["Class"] == "rviz/SetGoal"] == [f"/r{i}/move_base_simple/goal" for i in range(1, 5)]
    assert len([t for t in tools if t["Class"] == "rviz/SetInitialPose"]) == 4
    names = [d["Name"] for d in cfg["Visualization Manager"]["Displays"]]
    assert "r4 Path" in names and "r4 planner markers" in names and names.count("Map") == 1
    launch, rviz = write(fleet, str(tmp_path), TEMPLATE)
    assert os.path.isfile(launch) and os.path.isfile(rviz) and rviz in open(launch).read()


@pytest.mark.parametrize("argv, waits", [
    (["rtf:=1"], {"/sim/await_controllers": ""}),
    (["rtf:=1", "await_mapper:=true"], {"/sim/await_controllers": ""}),
    (["rtf:=0"], {"/sim/await_controllers": "r1 r2 r3"}),
    (["rtf:=0", "await_mapper:=true"], {"/sim/await_controllers": "r1 r2 r3", "/sim/await_mapper": True}),
    (["rtf:=0", "lockstep:=false", "await_mapper:=true"], {"/sim/await_controllers": ""}),
    (["rtf:=0", "await_controllers:=none"], {"/sim/await_controllers": ""}),
])
def test_the_start_waits_reach_the_simulator_only_at_rtf_0_in_lockstep(tmp_path, argv, waits):
    """Elsewhere they cannot apply, and the simulator warns of one that is set (SimParams.ignored_waits)."""
    assert _params_of_three(tmp_path, argv, "await") == waits


def _params_of_three(tmp_path, argv, needle):
    """The parameters whose name holds ``needle`` that test/fleets/three.yaml's generated launch sets
    with ``argv``, as roslaunch's own XmlLoader reads them."""
    config, xmlloader = pytest.importorskip("roslaunch.config"), pytest.importorskip("roslaunch.xmlloader")
    launch, _ = write(load_fleet(os.path.join(ROOT, "test", "fleets", "three.yaml")), str(tmp_path), TEMPLATE)
    cfg = config.ROSLaunchConfig()
    xmlloader.XmlLoader().load(launch, cfg, argv=argv, verbose=False)
    return {k: v.value for k, v in cfg.params.items() if needle in k}


@pytest.mark.parametrize("argv, gyro", [
    ([], {}),   # the simulator's own defaults: the TurtleBot3 Gazebo model's gyro
    (["gyro_bias:=1.7e-4", "gyro_noise:=0.001"], {"/sim/gyro_bias": 1.7e-4, "/sim/gyro_noise": 0.001}),
])
def test_a_worse_gyro_reaches_the_simulator_only_when_asked(tmp_path, argv, gyro):
    assert _params_of_three(tmp_path, argv, "gyro") == gyro


def test_an_override_the_fleet_does_not_declare_is_an_error_with_a_hint():
    fleet = load_fleet(os.path.join(ROOT, "test", "fleets", "three.yaml"))
    check_overrides(fleet, ["goal_r3:=none", "x_r3:=1", "seed:=4", "map_source_r2:=map", "goals:=false"])
    for bad, hint in (("goal_r4:=1 2", "goal_r3"), ("r3_x:=1", "x_r3"), ("sigam_r1:=0.5", "sigma_r1")):
        with pytest.raises(FleetError, match=f"unknown launch arg '{bad.split(':=')[0]}'; did you mean '{hint}'"):
            check_overrides(fleet, [bad])


def test_empty_goal_means_none_and_other_empty_overrides_the_default():
    assert normalize_overrides(["goal_r1:=", "rtf:=", "seed:=3", "goal_r2:=1 2"]) == \
        ["goal_r1:=none", "seed:=3", "goal_r2:=1 2"]


def test_command_line_overrides_are_those_roslaunch_got_for_the_wrapper_and_it_does_not_declare():
    wrapper = os.path.join(ROOT, "launch", "bringup.launch")
    argv = ["/usr/bin/python3", "/usr/bin/roslaunch", "-p", "11311", "path_planning", "bringup.launch",
            "rtf:=0", "goal_r1:=none", "goal_r2:=", "_private:=1"]
    assert command_line_overrides(wrapper, argv) == ["goal_r1:=none", "goal_r2:="]
    assert command_line_overrides(wrapper, ["roslaunch", wrapper, "x_r1:=1"]) == ["x_r1:=1"]
    assert command_line_overrides(wrapper, ["roslaunch", "path_planning", "prueba.launch", "goal_r1:=1 2"]) == []
    assert command_line_overrides(wrapper, ["/usr/bin/rostest", "path_planning", "x.test", "tb3:=none"]) == []


def test_fleet_wide_args_reach_every_planner_and_robot_args_win():
    fleet = load_fleet(os.path.join(ROOT, "test", "fleets", "three.yaml"))
    root = ET.fromstring(launch_xml(fleet))
    r3 = [g for g in root.iter("group") if g.get("ns") == "r3"][0].find("node")
    params = {p.get("name"): p.get("value") for p in r3.findall("param")}
    assert params["seed"] == "$(eval str(arg('seed_r3')) or (str(int(arg('seed')) + 2) if str(arg('seed')) else ''))"
    assert params["obstacles"] == "$(eval str(arg('obstacles_r3')) or str(arg('obstacles')) or 'prueba1')"
    assert "arg('goals')" in params["goal"]
