"""The simulator on worlds of any shape: the stock turtlebot3_world (pillars are cylinders, walls are
COLLADA meshes; skipped without shared/) and the package's shapes.world (spheres, an STL mesh, a lintel)."""
import math
import os

import numpy as np
import pytest

pytest.importorskip("pybullet", reason="pybullet is not importable (it comes with the venv: make setup)")

import shapely  # noqa: E402

from path_planning.sim import RobotSpec, SimParams, resolve_paths  # noqa: E402
from path_planning.sim.simulator import Simulator  # noqa: E402
from path_planning.world import load_world  # noqa: E402
from test_world_shapes import TB3, needs_tb3  # noqa: E402

SCAN = (-0.032, 0.182)   # base_scan behind base_footprint (x) and its height above the floor (z)


def expected_ranges(world, x, y, yaw, beams=360, rmin=0.12, rmax=3.5):
    """Ranges by ray casting against the footprints with shapely (the band holds the scanner's height)."""
    geoms = [shapely.Point(c.cx, c.cy).buffer(c.radius, quad_segs=256) for c in world.circles]
    geoms += [p.geom for p in world.polygons]
    geoms += [shapely.Polygon(b.corners()) for b in world.boxes]
    solid = shapely.union_all(geoms)
    ox, oy = x + SCAN[0] * math.cos(yaw), y + SCAN[0] * math.sin(yaw)
    out = np.full(beams, np.inf)
    for k in range(beams):
        a = yaw + 2 * math.pi * k / beams
        ray = shapely.LineString([(ox + rmin * math.cos(a), oy + rmin * math.sin(a)),
                                  (ox + rmax * math.cos(a), oy + rmax * math.sin(a))])
        hit = ray.intersection(solid.boundary)
        if not hit.is_empty:
            out[k] = min(math.hypot(px - ox, py - oy) for px, py in shapely.get_coordinates(hit))
    return out


@pytest.fixture
def tb3_world(monkeypatch):
    monkeypatch.setenv("GAZEBO_MODEL_PATH", os.path.join(TB3, "models"))
    return os.path.join(TB3, "worlds", "turtlebot3_world.world")


def make(world_path, robots):
    world = load_world(world_path, warn=lambda m: None)
    return world, Simulator(resolve_paths(SimParams(world=world_path, robots=tuple(robots), rtf=0.0)), world=world)


@needs_tb3
def test_robot_driven_at_a_pillar_stops_with_a_contact_naming_it(tb3_world):
    world, sim = make(tb3_world, [RobotSpec("r1", -2.0, 0.0, 0.0)])   # pillar one_two at (-1.1, 0), r 0.15
    with sim:
        events, max_x = [], -9.0
        for _ in range(int(6.0 / sim.period)):
            s = sim.step({"r1": (0.22, 0.0)})
            events.extend(s.robot("r1").new_contacts)
            max_x = max(max_x, sim.truth("r1").pose.x)
            if events:
                break                                      # what a mission does on a contact: stop
        assert events and events[0].name == "ros_symbol::symbol::one_two" and events[0].kind == "wall"
        assert -1.1 - 0.15 - 0.038 - 0.02 < max_x < -1.1 - 0.15 - 0.038 + 0.005   # at the face, not through
        for _ in range(int(1.0 / sim.period)):
            sim.step({"r1": (0.0, 0.0)})
        assert abs(sim.truth("r1").v) < 0.01


@needs_tb3
def test_laser_sees_pillars_and_hexagon_walls(tb3_world):
    world, sim = make(tb3_world, [RobotSpec("r1", -2.0, 0.55, 0.3)])
    with sim:
        for _ in range(int(0.5 / sim.period)):
            sim.step()
        scan = sim.last_scan("r1").astype(float)
    exp = expected_ranges(world, -2.0, 0.55, 0.3)
    both = np.isfinite(scan) & np.isfinite(exp)
    assert np.array_equal(np.isfinite(scan), np.isfinite(exp)) or np.count_nonzero(np.isfinite(scan) != np.isfinite(exp)) <= 4
    assert both.sum() > 300
    err = np.abs(scan[both] - exp[both])
    assert np.median(err) < 0.01 and np.percentile(err, 95) < 0.03
    # beams that end on a pillar and on the hexagon wall mesh
    pillar_beams = wall_beams = 0
    yaw, ox, oy = 0.3, -2.0 + SCAN[0] * math.cos(0.3), 0.55 + SCAN[0] * math.sin(0.3)
    for k in np.flatnonzero(both):
        a = yaw + 2 * math.pi * k / 360
        px, py = ox + scan[k] * math.cos(a), oy + scan[k] * math.sin(a)
        if min(math.hypot(px - c.cx, py - c.cy) - c.radius for c in world.circles) < 0.03:
            pillar_beams += 1
        elif any(shapely.distance(p.geom, shapely.Point(px, py)) < 0.03 for p in world.polygons):
            wall_beams += 1
    assert pillar_beams >= 10 and wall_beams >= 100


def test_lintel_does_not_block_and_the_mesh_does(root):
    path = os.path.join(root, "worlds", "shapes.world")
    world, sim = make(path, [RobotSpec("r1", 5.0, 0.0, 0.0), RobotSpec("r2", -2.8, -2.2, -0.75 * math.pi)])
    with sim:
        for _ in range(int(8.0 / sim.period)):
            s = sim.step({"r1": (0.22, 0.0), "r2": (0.0, 0.0)})
        assert sim.truth("r1").pose.x > 6.5                      # through the doorway, under the lintel
        assert s.robot("r1").contact_count == 0
        scan = sim.last_scan("r2")                              # facing the STL prism's slanted face
    exp = expected_ranges(world, -2.8, -2.2, -0.75 * math.pi)
    both = np.isfinite(scan) & np.isfinite(exp)
    assert both.sum() > 50 and np.percentile(np.abs(scan[both] - exp[both]), 95) < 0.03


def test_body_orientation_from_a_pose_matrix():
    import pybullet as pb
    from path_planning.sdf import pose_matrix
    from path_planning.sim.simulator import _quaternion
    rng = np.random.default_rng(1)
    for _ in range(500):
        e = rng.uniform(-math.pi, math.pi, 3)
        q = np.array(_quaternion(pose_matrix((0, 0, 0, *e))))
        r = np.array(pb.getMatrixFromQuaternion(q.tolist())).reshape(3, 3)
        assert np.allclose(r, pose_matrix((0, 0, 0, *e))[:3, :3], atol=1e-9)
    for d in ([1, -1, -1], [-1, 1, -1], [-1, -1, 1]):       # half turns: each branch of the method
        m = np.diag(d + [1.0])
        assert np.allclose(np.array(pb.getMatrixFromQuaternion(_quaternion(m))).reshape(3, 3), m[:3, :3])
