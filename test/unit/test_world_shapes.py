"""Any Gazebo world: includes, nested models, cylinders, spheres, meshes, heights, bounds — the
package's own test world with known answers, and the stock TurtleBot3 worlds (skipped without shared/)."""
import math
import os

import numpy as np
import pytest

from path_planning.audit import audit_path, clearance_along
from path_planning.collision import BoxChecker, ShapeChecker, exact_checker
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan
from path_planning.planners.visibility import CIRCLE_SIDES, circle_excess_bound
from path_planning.world import Box, Circle, World, WorldError, load_world, robot_height


def _shared():
    for cand in (os.environ.get("PATH_PLANNING_SHARED"), "/work/shared",
                 os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared")):
        if cand and os.path.isdir(os.path.join(cand, "testdata", "turtlebot3")):
            return os.path.join(cand, "testdata", "turtlebot3")
    return None


TB3 = _shared()
needs_tb3 = pytest.mark.skipif(TB3 is None, reason="shared/testdata/turtlebot3 is absent")


@pytest.fixture
def tb3(monkeypatch):
    monkeypatch.setenv("GAZEBO_MODEL_PATH", os.path.join(TB3, "models"))
    return lambda name, **kw: load_world(os.path.join(TB3, "worlds", name + ".world"), warn=lambda m: None, **kw)


@pytest.fixture(scope="module")
def shapes(root):
    return load_world(os.path.join(root, "worlds", "shapes.world"))


def by_name(world, name):
    return next(s for s in world.shapes if s.name == name)


def test_robot_band_from_the_burger_urdf(shapes):
    assert robot_height() == pytest.approx(0.19125, abs=1e-4)
    assert shapes.band == pytest.approx((0.0, 0.24125), abs=1e-4)


def test_own_world_known_answers(shapes):
    crate = by_name(shapes, "crate_a::crate")                  # include of the package's model, renamed
    assert (crate.cx, crate.cy, crate.yaw, crate.size_x, crate.size_y) == pytest.approx((3, 0, 0.5, 0.6, 0.4))
    drawers = by_name(shapes, "drawer_block::drawers")         # nested model in a rotated model
    assert (drawers.cx, drawers.cy) == pytest.approx((-0.5, -2.0))
    assert drawers.aabb() == pytest.approx((-0.7, -0.3, -2.4, -1.6))
    assert by_name(shapes, "rotated_box").yaw == pytest.approx(0.7)
    drum = by_name(shapes, "drum")
    assert isinstance(drum, Circle) and (drum.cx, drum.cy, drum.radius) == pytest.approx((-3, -1, 0.3))
    assert by_name(shapes, "ball").radius == pytest.approx(0.4)             # centre inside the band
    top = shapes.band[1]
    assert by_name(shapes, "high_ball").radius == pytest.approx(math.sqrt(0.25 - (0.6 - top) ** 2))
    prism = by_name(shapes, "pp_prism::prism")                 # STL, scale 2 2 1, at (-4, -3)
    assert prism.geom.area == pytest.approx(0.5, abs=1e-9)
    assert prism.aabb() == pytest.approx((-4, -3, -3, -2))
    # the doorway: walls kept, lintel above the band; the table: top above, legs below
    assert {"wall_south", "wall_north"} <= {s.name for s in shapes.boxes}
    assert set(shapes.above_band) == {"lintel", "table::top"}
    assert sorted(c.name for c in shapes.circles if c.name.startswith("table")) == [f"table::leg_{i}" for i in range(1, 5)]
    assert len(shapes.boxes) == 6 and len(shapes.circles) == 7 and len(shapes.polygons) == 1
    assert shapes.skipped == ()
    # bounds: the extent (far wall at x = 9.1) plus the margin, beyond ±6 m
    assert shapes.bounds == pytest.approx((-4.5, 9.6, -3.5, 4.0)) and shapes.bounds_from.startswith("obstacle extent")


def test_doorway_under_lintel_and_table_legs(shapes):
    checker = exact_checker(shapes, 0.3)
    for alg in ("visibility", "rrt"):
        r = plan(shapes, (5.0, 0.0), (7.5, 0.0), PlannerParams(algorithm=alg, seed=3), checker=checker)
        assert r.status == Status.SUCCESS, r.reason
        assert audit_path(r.path, shapes.shapes, 0.3, shapes.bounds)[0]
    r = plan(shapes, (5.0, 0.0), (0.0, 3.0), PlannerParams(algorithm="rrt", seed=1), checker=checker)
    assert r.status == Status.SUCCESS, r.reason                 # under the table: its top is above the robot
    r = plan(shapes, (5.0, 0.0), (0.55, 3.35), PlannerParams(algorithm="rrt", seed=1), checker=checker)
    assert r.status == Status.GOAL_IN_COLLISION and "table::leg_1" in r.reason
    r = plan(shapes, (5.0, 0.0), (-3.0, -1.0), PlannerParams(algorithm="rrt", seed=1), checker=checker)
    assert r.status == Status.GOAL_IN_COLLISION and "drum" in r.reason


def test_box_checker_refuses_a_world_with_other_shapes(shapes):
    with pytest.raises(ValueError, match="circles or polygons"):
        BoxChecker(shapes, 0.3)
    assert type(exact_checker(World(boxes=(Box("b", 0, 0, 1, 1),), bounds=(-2, 2, -2, 2)))) is BoxChecker


def test_shape_checker_exact_against_the_audit(shapes):
    rng = np.random.default_rng(0)
    x0, x1, y0, y1 = shapes.bounds
    pts = rng.uniform((x0, y0), (x1, y1), size=(4000, 2))
    c = ShapeChecker(shapes, 0.3, lattice=None)
    d = c.distance(pts)
    assert np.allclose(np.maximum(d, 0.0), clearance_along(pts, shapes.shapes), atol=1e-9)
    fast = ShapeChecker(shapes, 0.3)
    assert np.array_equal(fast.points_free(pts), c.points_free(pts))
    assert [fast.point_free(*p) for p in pts[:500]] == list(c.points_free(pts[:500]))
    a, b = pts[:1500], pts[1500:3000]
    exact = c.segments_free(a, b)
    assert [fast.segment_free(p, q) for p, q in zip(a, b)] == list(exact)
    ends_free = c.points_free(a) & c.points_free(b)           # (the audit lets a path leave a start's margin)
    for p, q, ok in zip(a[ends_free][:300], b[ends_free][:300], exact[ends_free][:300]):   # dense, independent
        audit_ok = audit_path(np.array([p, q]), shapes.shapes, 0.3, shapes.bounds, step=0.002)[0]
        assert audit_ok == ok or abs(min(clearance_along(np.linspace(p, q, 4000), shapes.shapes)) - 0.3) < 1e-3


def test_visibility_around_a_circle_within_its_stated_bound():
    rad, r = 0.5, 0.3
    w = World(circles=(Circle("c", 0.0, 0.0, rad),), bounds=(-5, 5, -5, 5))
    res = plan(w, (-3.0, 0.0), (3.0, 0.0), PlannerParams(algorithm="visibility"))
    R, d = rad + r, 3.0
    exact = 2 * math.sqrt(d * d - R * R) + R * (math.pi - 2 * math.acos(R / d))
    assert res.status == Status.SUCCESS
    assert exact - 1e-9 <= res.length <= exact + circle_excess_bound(rad, r, CIRCLE_SIDES)
    assert circle_excess_bound(0.15, 0.3) < 0.007
    assert audit_path(res.path, w.shapes, r, w.bounds)[0]


def test_bounds_explicit_sidecar_and_errors(root, tmp_path):
    mundo = load_world(os.path.join(root, "worlds", "mundo.world"), warn=lambda m: None)
    assert mundo.bounds == (-6.0, 6.0, -6.0, 6.0) and mundo.bounds_from == "mundo.world.yaml"
    w = load_world(os.path.join(root, "worlds", "shapes.world"), bounds=(-10, 10, -10, 10))
    assert w.bounds == (-10, 10, -10, 10) and w.bounds_from == "explicit"
    with pytest.raises(WorldError, match="x_min < x_max"):
        load_world(os.path.join(root, "worlds", "shapes.world"), bounds=(1, 0, 0, 1))
    empty = tmp_path / "e.world"
    empty.write_text("<sdf version='1.6'><world name='w'></world></sdf>")
    with pytest.raises(WorldError, match="no obstacle to take the bounds from"):
        load_world(str(empty))


def test_nothing_dropped_silently(tmp_path, monkeypatch):
    monkeypatch.setenv("GAZEBO_MODEL_PATH", str(tmp_path / "nowhere"))
    p = tmp_path / "w.world"
    p.write_text("<sdf version='1.6'><world name='w'><include><uri>model://shelf</uri></include>"
                 "<model name='m'><link name='L'>"
                 "<collision name='hm'><geometry><heightmap><uri>x.png</uri></heightmap></geometry></collision>"
                 "<collision name='mesh'><geometry><mesh><uri>missing.stl</uri></mesh></geometry></collision>"
                 "<collision name='box'><geometry><box><size>1 1 1</size></box></geometry></collision>"
                 "</link></model></world></sdf>")
    said = []
    w = load_world(str(p), warn=said.append)
    assert len(said) == 1 and len(w.boxes) == 1
    msg = said[0]
    for needle in ("model://shelf", "m::L::hm", "<heightmap>", "m::L::mesh", "missing.stl", str(tmp_path / "nowhere")):
        assert needle in msg
    with pytest.raises(WorldError, match="model://shelf"):
        load_world(str(p), strict=True)


@needs_tb3
@pytest.mark.parametrize("name,boxes,circles,polygons,above", [
    ("turtlebot3_world", 0, 9, 6, 0),          # 9 pillars; 5 hexagon meshes + the outer wall mesh
    ("turtlebot3_house", 60, 4, 0, 40),        # 54 wall boxes + furniture; lintels above the band
    ("turtlebot3_stage_1", 4, 0, 0, 0),
    ("turtlebot3_stage_2", 4, 4, 0, 0),
    ("turtlebot3_stage_3", 4, 4, 0, 0),
    ("turtlebot3_stage_4", 12, 2, 0, 0),
])
def test_stock_worlds_load_with_counts(tb3, name, boxes, circles, polygons, above):
    w = tb3(name)
    assert (len(w.boxes), len(w.circles), len(w.polygons), len(w.above_band)) == (boxes, circles, polygons, above)
    skipped = " ".join(el + why for el, why in w.skipped)
    assert w.stock == ("model://sun", "model://ground_plane")
    assert not [el for el, _ in w.skipped if el.startswith(("include model://sun", "include model://ground_plane"))]
    if name == "turtlebot3_house":
        for missing in ("first_2015_trash_can", "mailbox.dae", "table_marble"):   # their collision meshes
            assert missing in skipped
        assert {"bookshelf", "cabinet", "table", "cafe_table"} <= {s.name.split("::")[0] for s in w.shapes}
        assert w.bounds[0] < -6 and w.bounds[1] > 6


@needs_tb3
def test_house_loads_fast(tb3):
    import time
    t = time.perf_counter()
    tb3("turtlebot3_house")
    assert time.perf_counter() - t < 5.0     # the figure (< 1 s) is in bench/; this only catches a blow-up


@needs_tb3
def test_turtlebot3_world_plans_around_pillars(tb3):
    w = tb3("turtlebot3_world")
    checker = exact_checker(w, 0.3)
    pillars = [c for c in w.circles]
    assert all(c.radius == pytest.approx(0.15) for c in pillars)
    for alg in ("rrt", "prm", "visibility"):
        ok = 0
        for seed in range(6):
            params = PlannerParams(algorithm=alg, seed=seed)
            r = plan(w, (-2.0, 0.0), (2.0, 0.0), params, checker=checker)
            if r.status != Status.SUCCESS:
                assert alg == "prm", r.reason               # the thesis's PRM can miss; the others not
                continue
            ok += 1
            good, why = audit_path(r.path, w.shapes, 0.3, w.bounds)
            assert good, (alg, seed, why)
            assert r.length > 4.0 + 1e-3                     # not the straight line through the pillars
        assert ok >= 2, alg
    r = plan(w, (-2.0, 0.0), (1.1, 0.0), PlannerParams(algorithm="rrt"), checker=checker)
    assert r.status == Status.GOAL_IN_COLLISION and "three_two" in r.reason
    # the hexagon wall mesh: its inside is free, its ring is not
    assert checker.point_free(-2.0, 0.0) and not checker.point_free(3.2, 0.0)


@needs_tb3
def test_house_doorway_under_a_lintel_and_furniture_refused(tb3):
    w = tb3("turtlebot3_house")
    checker = exact_checker(w, 0.3)
    lintel = "turtlebot3_house::Wall_91::Wall_91_Collision_2"    # x 2.22-2.37, y -0.05-0.85, z 2.0-2.5
    assert lintel in w.above_band
    r = plan(w, (1.2, 0.4), (3.5, 0.4), PlannerParams(algorithm="visibility"), checker=checker)
    assert r.status == Status.SUCCESS, r.reason
    assert audit_path(r.path, w.shapes, 0.3, w.bounds)[0]
    xs = r.path[:, 0]
    assert xs.min() < 2.2 and xs.max() > 2.4 and np.all(np.abs(r.path[:, 1] - 0.4) < 0.5)   # through the door
    r = plan(w, (1.2, 0.4), (6.36, -3.19), PlannerParams(algorithm="rrt"), checker=checker)
    assert r.status == Status.GOAL_IN_COLLISION and "cafe_table::" in r.reason


def test_world_info_prints_what_was_loaded(root, capsys, tmp_path):
    from path_planning.world_info import main
    assert main([os.path.join(root, "worlds", "shapes.world")]) == 0
    out = capsys.readouterr().out
    for needle in ("8 box, 5 cylinder, 1 mesh, 2 sphere", "6 boxes, 7 circles, 1 polygons", "z 0.000 .. 0.241 m",
                   "x -4.500 .. 9.600", "obstacle extent + 0.5 m", "lintel, table::top", "skipped: 0",
                   os.path.join(root, "models")):
        assert needle in out
    p = tmp_path / "w.world"
    p.write_text("<sdf version='1.6'><world name='w'><include><uri>model://nope</uri></include>"
                 "<model name='m'><link name='L'><collision name='c'><geometry><box><size>1 1 1</size></box>"
                 "</geometry></collision></link></model></world></sdf>")
    assert main([str(p)]) == 0 and "include model://nope: unresolved" in capsys.readouterr().out
    assert main([str(p), "--strict"]) == 2 and "model://nope" in capsys.readouterr().err


def test_plan_cli_bounds_and_strict(root, capsys, tmp_path):
    from path_planning.cli import main
    shapes = os.path.join(root, "worlds", "shapes.world")
    assert main(["--world", shapes, "--obstacles", "none", "--start", "5", "0", "--goal", "7.5", "0",
                 "--algorithm", "visibility", "--json"]) == 0
    assert main(["--world", shapes, "--obstacles", "none", "--start", "5", "0", "--goal", "7.5", "0",
                 "--bounds", "0", "7", "-3", "3"]) != 0             # the goal is outside the explicit bounds
    mundo = os.path.join(root, "worlds", "mundo.world")   # only Gazebo's floor and light unresolved: fine
    assert main(["--world", mundo, "--strict", "--start", "3", "-2", "--goal", "-2.5", "-0.5"]) == 0
    capsys.readouterr()
    shelf = tmp_path / "shelf.world"
    shelf.write_text(open(mundo).read().replace("model://sun", "model://shelf"))
    assert main(["--world", str(shelf), "--strict", "--start", "3", "-2", "--goal", "-2.5", "-0.5"]) == 2
    assert "model://shelf" in capsys.readouterr().err


def test_tilted_elements_get_the_footprint_of_the_tilted_shape(tmp_path):
    p = tmp_path / "tilted.world"
    p.write_text("<sdf version='1.6'><world name='w'><model name='m'>"
                 "<link name='log'><pose>0 0 0.1 1.5707963267948966 0 0</pose><collision name='c'><geometry>"
                 "<cylinder><radius>0.1</radius><length>1.0</length></cylinder></geometry></collision></link>"
                 "<link name='ramp'><pose>3 0 0.5 0 0.7853981633974483 0</pose><collision name='c'><geometry>"
                 "<box><size>2 1 0.1</size></box></geometry></collision></link>"
                 "</model></world></sdf>")
    w = load_world(str(p))
    log, ramp = by_name(w, "log"), by_name(w, "ramp")
    # the log lies along y: footprint 0.2 x 1.0 (its 64-gon circumscribes the cylinder: never smaller)
    x0, x1, y0, y1 = log.aabb()
    assert (y0, y1) == pytest.approx((-0.5, 0.5), abs=1e-9)
    assert 0.1 <= x1 <= 0.1 / math.cos(math.pi / 64) + 1e-9 and x0 == pytest.approx(-x1)
    # the ramp (pitched 45°, centre at z 0.5): only the part below the band's top, 0.241 m, counts
    top = w.band[1]
    x0, x1, y0, y1 = ramp.aabb()
    assert (y0, y1) == pytest.approx((-0.5, 0.5), abs=1e-9)
    h = 0.05 * math.sqrt(2)                        # half-thickness projected on x and z
    assert x0 == pytest.approx(3 + (0.5 - top) - h, abs=1e-6)   # lowest corner of the slab at z = top
    assert x1 == pytest.approx(3 + 0.5 + h, abs=1e-6)           # highest corner of the slab at z = 0


def test_include_uris_file_relative_and_package(root, tmp_path):
    crate = os.path.join(root, "models", "pp_crate")
    body = (f"<include><uri>file://{crate}</uri><name>a</name><pose>1 0 0 0 0 0</pose></include>"
            f"<include><uri>{os.path.relpath(crate, str(tmp_path))}</uri><name>b</name><pose>2 0 0 0 0 0</pose></include>")
    try:
        import rospkg
        rospkg.RosPack().get_path("path_planning")
        body += "<include><uri>package://path_planning/models/pp_crate</uri><name>c</name><pose>3 0 0 0 0 0</pose></include>"
        n = 3
    except Exception:          # no ROS package path here: file:// and relative only
        n = 2
    p = tmp_path / "uris.world"
    p.write_text(f"<sdf version='1.6'><world name='w'>{body}</world></sdf>")
    w = load_world(str(p))
    assert sorted((b.name, b.cx) for b in w.boxes) == [("a::crate", 1.0), ("b::crate", 2.0), ("c::crate", 3.0)][:n]
    assert w.skipped == ()
