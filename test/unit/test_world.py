"""World model: the SDF loader against the thesis's wall table, the obstacle sets, bad input."""
import math
import os

import pytest

from path_planning.world import Box, ObstacleCatalog, World, WorldError, build_world, load_world


def test_sdf_loader_reproduces_thesis_walls(root, reference):
    world = load_world(os.path.join(root, "worlds", "mundo.world"))
    walls = {b.name: b for b in world.walls}
    assert len(walls) == 13
    for w in reference["gazebo_walls"]:
        b = walls[w["name"]]
        assert b.cx == pytest.approx(w["cx"], abs=1e-3)
        assert b.cy == pytest.approx(w["cy"], abs=1e-3)
        assert b.size_x == pytest.approx(w["length"], abs=1e-3)
        assert b.size_y == pytest.approx(reference["wall_thickness"], abs=1e-3)
        assert b.size_z == pytest.approx(reference["wall_height"], abs=1e-3)
        d = math.atan2(math.sin(b.yaw - w["yaw"]), math.cos(b.yaw - w["yaw"]))
        assert abs(d) < 1e-3


def _sdf(tmp_path, body, name="w.world"):
    p = tmp_path / name
    p.write_text(f"<?xml version='1.0'?><sdf version='1.6'><world name='default'>{body}</world></sdf>")
    return str(p)


BOX = ("<link name='L'><pose>{lp}</pose><collision name='c'><pose>{cp}</pose>"
       "<geometry><box><size>2 0.2 1</size></box></geometry></collision></link>")


def test_poses_compose_with_yaw(tmp_path):
    body = "<model name='m'><pose>1 0 0 0 0 1.5707963</pose>" + BOX.format(lp="1 0 0 0 0 0", cp="0 0 0.5 0 0 0") + "</model>"
    b = load_world(_sdf(tmp_path, body)).walls[0]
    assert (b.cx, b.cy) == pytest.approx((1.0, 1.0), abs=1e-6)
    assert b.yaw == pytest.approx(math.pi / 2, abs=1e-6)
    assert b.z == pytest.approx(0.5)


def test_state_pose_overrides_link_pose(tmp_path):
    body = ("<model name='m'><pose>0 0 0 0 0 0</pose>" + BOX.format(lp="0 0 0 0 0 0", cp="0 0 0 0 0 0") + "</model>"
            "<state world_name='default'><model name='m'><pose>9 9 0 0 0 0</pose>"
            "<link name='L'><pose>3 4 0 0 0 0.5</pose></link></model></state>")
    b = load_world(_sdf(tmp_path, body)).walls[0]
    assert (b.cx, b.cy, b.yaw) == pytest.approx((3.0, 4.0, 0.5))


def test_unresolved_include_is_warned_and_a_cylinder_is_a_circle(tmp_path):
    body = ("<include><uri>model://shelf</uri></include><model name='m'><link name='L'>"
            "<collision name='c'><geometry><cylinder><radius>1</radius><length>1</length></cylinder></geometry>"
            "</collision></link></model>")
    said = []
    w = load_world(_sdf(tmp_path, body), warn=said.append)
    assert w.walls == () and [(c.name, c.radius) for c in w.circles] == [("L", 1.0)]
    assert len(said) == 1 and "model://shelf" in said[0]


def test_gazebo_floor_and_light_unresolved_are_noted_not_warned(tmp_path):
    body = ("<include><uri>model://ground_plane</uri></include><include><uri>model://sun/</uri></include>"
            "<model name='m'><link name='L'><collision name='c'><geometry><box><size>1 1 1</size></box></geometry>"
            "</collision></link></model>")
    said = []
    w = load_world(_sdf(tmp_path, body), warn=said.append, strict=True)
    assert said == [] and w.skipped == () and w.stock == ("model://ground_plane", "model://sun")
    assert len(w.walls) == 1


@pytest.mark.parametrize("body,needle", [
    ("<model name='m'><link name='L'><collision name='c'><geometry><box><size>1 x 1</size></box></geometry>"
     "</collision></link></model>", "<box><size>"),
    ("<model name='m'><pose>1 2 3</pose></model>", "expected 6"),
    ("<model><link name='L'/></model>", "no name"),
    ("<model name='m'><link name='L'><collision name='c'><geometry><box><size>1 0 1</size></box></geometry>"
     "</collision></link></model>", "must be positive"),
])
def test_malformed_world_names_file_and_element(tmp_path, body, needle):
    path = _sdf(tmp_path, body)
    with pytest.raises(WorldError) as err:
        load_world(path)
    assert path in str(err.value) and needle in str(err.value)


def test_missing_and_unparsable_world(tmp_path):
    with pytest.raises(WorldError, match="not found: /nope.world"):
        load_world("/nope.world")
    bad = tmp_path / "bad.world"
    bad.write_text("<sdf><world>")
    with pytest.raises(WorldError, match="malformed XML"):
        load_world(str(bad))


def test_box_contains_rotated_and_margin():
    b = Box("b", 0.0, 0.0, 2.0, 0.2, yaw=math.pi / 2)
    assert b.contains(0.0, 0.9) and not b.contains(0.9, 0.0)
    assert b.contains(0.0, 1.25, margin=0.3) and not b.contains(0.0, 1.35, margin=0.3)
    # corner rounding: the inflated corner is a quarter circle, not a square
    assert not b.contains(0.1 + 0.25, 1.0 + 0.25, margin=0.3)


def test_obstacle_sets(root, reference):
    cat = ObstacleCatalog.load(os.path.join(root, "params", "obstacles.yaml"))
    for name, o in reference["virtual_obstacles"].items():
        b = cat.obstacles[name]
        assert (b.cx, b.cy, b.size_x, b.size_y) == pytest.approx((o["cx"], o["cy"], o["w"], o["h"]))
    assert [b.name for b in cat.get("prueba3").boxes] == reference["prueba3_rrt"]
    for robot in ("r1", "r2"):
        s = cat.get(f"prueba3_prm_{robot}")
        ref = reference["prueba3_prm"][robot]
        assert [b.name for b in s.boxes] == ref["obstacles"]
        r = ref["region_thesis_text"]
        assert s.region == (r["x_min"], r["x_max"], r["y_min"], r["y_max"])
    p2 = cat.get("prueba2:4,1,7")
    assert [b.name for b in p2.boxes] == ["obst0", "obst5", "obst6"]
    assert [b.name for b in cat.prueba2([2, 3, 2]).boxes] == ["obst1", "obst3", "obst2"]
    with pytest.raises(WorldError, match="unknown obstacle set 'nope'"):
        cat.get("nope")
    with pytest.raises(WorldError, match="1-7"):
        cat.get("prueba2:4,x")
    with pytest.raises(WorldError, match=r"\[8\]"):
        cat.prueba2("8")


def test_build_world_adds_virtual_obstacles():
    world, oset = build_world(obstacles="prueba3")
    assert len(world.walls) == 13 and len(world.virtual) == len(oset.boxes) == 20
    assert isinstance(world, World) and world.bounds == (-6.0, 6.0, -6.0, 6.0)
