"""The fleet file: validation with did-you-mean, and the launch file and rviz config generated from it."""
import os
import xml.etree.ElementTree as ET

import pytest
import yaml

from path_planning.fleet import FleetError, launch_xml, load_fleet, parse_fleet, rviz_config, write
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
    assert params["priority"] == "2" and params["goal"] == "$(arg goal_r3)"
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
