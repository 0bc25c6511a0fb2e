"""The ROS-free pybullet simulator: motion, lidar, walls, contacts, determinism, bad input."""
import math
import os

import numpy as np
import pytest

pytest.importorskip("pybullet", reason="pybullet is not importable (it comes with the venv: make setup)")

from path_planning.errors import SimError  # noqa: E402
from path_planning.sim import RobotSpec, SimParams, SpawnError, resolve_paths  # noqa: E402
from path_planning.sim.robot import Pose2D  # noqa: E402
from path_planning.sim.simulator import Simulator  # noqa: E402
from path_planning.world import WorldError  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ONE_WALL = os.path.join(HERE, "..", "worlds", "one_wall.world")  # wall face at x = 2.0, y in [-2, 2]
FRONT = 0.038  # m from base_footprint to the Burger's front (body and LDS-01)
SCAN_X = -0.032  # m, base_scan behind base_footprint


def make(robots, world=ONE_WALL, **kw):
    return Simulator(resolve_paths(SimParams(world=world, robots=tuple(robots), rtf=0.0, **kw)))


def dist(a, b):
    return math.hypot(a.x - b.x, a.y - b.y)


def test_straight_line_odometry_and_truth():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as sim:
        sim.run(5.0, {"r1": (0.2, 0.0)})
        sim.run(0.5, {"r1": (0.0, 0.0)})
        start = Pose2D(-1.0, 0.0, 0.0)
        assert dist(sim.truth("r1").pose, start) == pytest.approx(1.0, rel=0.03)
        assert dist(sim.odometry("r1").pose, start) == pytest.approx(1.0, rel=0.03)
        assert abs(sim.truth("r1").pose.y) < 0.01


@pytest.mark.parametrize("w", [0.5, 1.0, 2.84, -1.0])
def test_rotation_in_place(w):
    """Half a turn in place at the Burger's rates: the heading within 3 %, the centre within 2 cm of
    where it was (the tyres' line contacts scrub: pybullet's friction cone drifts 0.3-1.9 cm over
    these rates, the friction pyramid 0.6-1.8 cm)."""
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as sim:
        sim.run(math.pi / abs(w), {"r1": (0.0, w)})
        sim.run(0.5, {"r1": (0.0, 0.0)})
        for pose in (sim.truth("r1").pose, sim.odometry("r1").pose):
            assert abs(pose.yaw) == pytest.approx(math.pi, rel=0.03)
            assert dist(pose, Pose2D(-1.0, 0.0, 0.0)) < 0.02  # turned about its centre


def test_commands_are_saturated_to_the_burger_limits():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as sim:
        state = sim.run(2.0, {"r1": (1.0, 0.0)})
        assert state.robot("r1").command == (0.22, 0.0)
        assert sim.truth("r1").v == pytest.approx(0.22, rel=0.03)
        assert sim.odometry("r1").v == pytest.approx(0.22, rel=0.03)
        sim.run(1.0, {"r1": (0.0, -9.0)})
        assert sim.truth("r1").w == pytest.approx(-2.84, rel=0.03)


def test_robot_stops_without_commands():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)], cmd_timeout=0.5) as sim:
        sim.step({"r1": (0.2, 0.0)})
        sim.run(0.4)
        assert sim.truth("r1").v > 0.15  # still executing within the timeout
        sim.run(0.6)
        x = sim.truth("r1").pose.x
        sim.run(2.0)
        assert abs(sim.truth("r1").v) < 1e-3
        assert abs(sim.truth("r1").pose.x - x) < 2e-3


def test_idle_robot_does_not_creep():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as sim:
        sim.run(30.0)
        assert dist(sim.truth("r1").pose, Pose2D(-1.0, 0.0, 0.0)) < 2e-3


def test_forward_beam_reads_distance_to_wall_face():
    # base_footprint 1.0 m from the face; the scanner sits 0.032 m behind it
    with make([RobotSpec("r1", 1.0, 0.0, 0.0), RobotSpec("r2", 1.0, -1.0, math.pi / 2)]) as sim:
        state = sim.run(0.5)
        scan = sim.last_scan("r1")
        assert scan.shape == (360,)
        assert scan[0] == pytest.approx(1.0 - SCAN_X, abs=0.02)
        assert np.isinf(scan[180])  # behind: nothing within 3.5 m
        # beam i at i degrees: r2 faces +y, so the wall (+x) is at -90 degrees = beam 270
        scan2 = sim.last_scan("r2")
        assert scan2[270] == pytest.approx(1.0, abs=0.02)  # scanner x = base x when facing +y
        assert np.isinf(scan2[90])
        finite = scan[np.isfinite(scan)]
        assert finite.min() >= 0.12 and finite.max() <= 3.5
        assert state.time > 0


def test_scans_arrive_at_lidar_rate():
    with make([RobotSpec("r1", 1.0, 0.0, 0.0)]) as sim:
        ticks = [s.time for s in (sim.step() for _ in range(int(2.0 / sim.period))) if s.scan_tick]
        assert len(ticks) == 10
        assert np.diff(ticks) == pytest.approx(0.2)


def test_wall_stops_robot_and_contact_is_reported():
    with make([RobotSpec("r1", 1.5, 1.0, 0.0)]) as sim:
        max_x, events = -1.0, []
        for _ in range(int(5.0 / sim.period)):
            s = sim.step({"r1": (0.22, 0.0)})
            max_x = max(max_x, sim.truth("r1").pose.x)
            events.extend(s.robot("r1").new_contacts)
        assert max_x < 2.0 - FRONT + 0.005  # never through the face
        assert max_x > 2.0 - FRONT - 0.01   # but it did reach it
        assert abs(sim.truth("r1").v) < 0.01
        assert [(c.kind, c.name) for c in events] == [("wall", "Wall_face_x2")]
        assert s.robot("r1").contact_count == 1
        assert {c.name for c in s.robot("r1").contacts} == {"Wall_face_x2"}


def test_contacts_updated_flags_the_steps_a_contact_begins_or_ends():
    with make([RobotSpec("r1", 1.5, 1.0, 0.0)]) as sim:
        flags = []
        for _ in range(int(3.0 / sim.period)):
            s = sim.step({"r1": (0.22, 0.0)})
            flags.append((s.contacts_updated, bool(s.robot("r1").contacts)))
        sim.teleport("r1", Pose2D(0.0, 0.0, 0.0))  # away from the wall: the contact ends
        s = sim.step()
        flags.append((s.contacts_updated, bool(s.robot("r1").contacts)))
        updated = [k for k, (u, _) in enumerate(flags) if u]
        assert len(updated) == 2  # began at the wall, ended after the teleport
        assert flags[updated[0]][1] and not flags[updated[1]][1]
        assert all(now == flags[k - 1][1] for k, (u, now) in enumerate(flags) if k and not u)


def test_batched_rays_match_one_scanner_at_a_time():
    with make([RobotSpec("r1", 1.0, 0.0, 0.3), RobotSpec("r2", -1.0, 1.0, 2.0)]) as sim:
        rots, origins = [], []
        for yaw, x, y in ((0.3, 1.0, 0.0), (2.0, -1.0, 1.0)):
            c, s = math.cos(yaw), math.sin(yaw)
            rots.append(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
            origins.append(np.array([x, y, 0.2]))
        starts, ends = sim.lidar.rays_batch(np.array(origins), np.array(rots))
        for k in range(2):
            s1, e1 = sim.lidar.rays(origins[k], rots[k])
            np.testing.assert_array_equal(starts[k * 360:(k + 1) * 360], s1)
            np.testing.assert_array_equal(ends[k * 360:(k + 1) * 360], e1)


def test_robots_collide_with_each_other():
    with make([RobotSpec("a", -1.0, -1.0, 0.0), RobotSpec("b", -0.5, -1.0, math.pi)]) as sim:
        s = sim.run(3.0, {"a": (0.2, 0.0), "b": (0.2, 0.0)})
        a, b = s.robot("a"), s.robot("b")
        assert a.contact_count >= 1 and b.contact_count >= 1
        assert ("robot", "b") in {(c.kind, c.name) for c in a.contacts}
        assert dist(sim.truth("a").pose, sim.truth("b").pose) > 2 * FRONT - 0.01


def _trace(seed, noise):
    with make([RobotSpec("r1", -1.0, 0.0, 0.0), RobotSpec("r2", 1.0, 1.0, 0.0)], seed=seed,
              odom_noise=noise, lidar_noise=noise) as sim:
        out = []
        for k in range(int(3.0 / sim.period)):
            s = sim.step({"r1": (0.2, 0.5 * math.sin(k / 20)), "r2": (0.22, 0.0)})
            if s.scan_tick:
                out.append((sim.odometry("r1").pose, sim.truth("r1").pose, sim.last_scan("r2").copy(),
                            s.robot("r2").contact_count))
        return out


def test_deterministic_under_seed():
    a, b, c = _trace(1, 0.01), _trace(1, 0.01), _trace(2, 0.01)
    for (oa, ta, sa, na), (ob, tb, sb, nb) in zip(a, b):
        assert oa == ob and ta == tb and na == nb
        np.testing.assert_array_equal(sa, sb)
    assert a[-1][0] != c[-1][0]  # other seed, other odometry noise
    assert not np.array_equal(a[-1][2], c[-1][2])


def test_odometry_noise_drifts_from_truth():
    """Over five seeds (one seed's noise may cancel out over a 3 s trace): exact wheel odometry
    drifts a few mm from the truth (slip), noisy odometry several times as much."""
    exact = _trace(1, 0.0)[-1]
    noisy = [_trace(seed, 0.05)[-1] for seed in range(1, 6)]
    assert np.mean([dist(o, t) for o, t, _, _ in noisy]) > 2.0 * dist(exact[0], exact[1])


def test_teleport_and_reset():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as sim:
        sim.run(1.0, {"r1": (0.2, 0.0)})
        sim.teleport("r1", Pose2D(0.5, -1.0, 1.0))
        sim.run(0.5)
        t, o = sim.truth("r1").pose, sim.odometry("r1").pose
        assert dist(t, Pose2D(0.5, -1.0, 0)) < 0.005 and t.yaw == pytest.approx(1.0, abs=0.01)
        assert dist(o, t) < 0.005
        with pytest.raises(SpawnError, match="r1.*teleported.*Wall_face_x2"):
            sim.teleport("r1", Pose2D(2.05, 0.0, 0.0))
        assert dist(sim.truth("r1").pose, t) < 0.005  # stayed
        sim.reset()
        sim.run(0.2)
        assert dist(sim.truth("r1").pose, Pose2D(-1.0, 0.0, 0.0)) < 0.005
        assert dist(sim.odometry("r1").pose, Pose2D(-1.0, 0.0, 0.0)) < 0.005


def test_spawn_inside_wall_names_robot_wall_and_pose():
    with pytest.raises(SpawnError) as e:
        make([RobotSpec("r1", 0.0, 0.0, 0.0), RobotSpec("r7", 2.0, 0.5, 0.0)])
    msg = str(e.value)
    assert "r7" in msg and "Wall_face_x2" in msg and "x=2.000" in msg and "one_wall.world" in msg


def test_spawn_on_another_robot():
    with pytest.raises(SpawnError, match="robot 'r2'.*overlaps robot 'r1'"):
        make([RobotSpec("r1", 0.0, 0.0, 0.0), RobotSpec("r2", 0.05, 0.0, 0.0)])


def test_missing_and_malformed_world(tmp_path):
    with pytest.raises(WorldError, match="not found"):
        make([RobotSpec("r1")], world=str(tmp_path / "nope.world"))
    bad = tmp_path / "bad.world"
    bad.write_text("<sdf><world><model name='m'>")
    with pytest.raises(WorldError, match="bad.world"):
        make([RobotSpec("r1")], world=str(bad))


def test_thesis_world_spawns_default_robots(root):
    with Simulator(resolve_paths(SimParams(rtf=0.0))) as sim:
        assert len(sim.world.walls) == 13
        sim.run(0.4)
        assert dist(sim.truth("r2").pose, Pose2D(2.11, 2.44, 0.0)) < 0.005


def test_simulators_are_independent_clients():
    with make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as a, make([RobotSpec("r1", -1.0, 0.0, 0.0)]) as b:
        assert a.client_id != b.client_id
        a.run(1.0, {"r1": (0.2, 0.0)})
        b.run(1.0)
        assert sim_x(a) > -0.85 and sim_x(b) == pytest.approx(-1.0, abs=0.002)


def sim_x(sim):
    return sim.truth("r1").pose.x


def _rotation(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def test_urdf_frames_are_what_robot_state_publisher_gives(root):
    """The Burger's fixed joints (for /tf_static) and its wheels at an angle (for /tf), as
    robot_state_publisher computes them: origin, then the rotation about the joint axis."""
    from path_planning.sim.robot import read_frames
    frames = read_frames(os.path.join(root, "urdf", "turtlebot3_burger.urdf"))
    fixed = {(f.parent, f.child): f for f in frames.fixed}
    assert set(fixed) == {("base_footprint", "base_link"), ("base_link", "caster_back_link"),
                          ("base_link", "imu_link"), ("base_link", "base_scan")}
    scan = np.add(fixed[("base_footprint", "base_link")].xyz, fixed[("base_link", "base_scan")].xyz)
    assert scan == pytest.approx([SCAN_X, 0.0, 0.182])
    assert fixed[("base_link", "base_scan")].rotation == pytest.approx((0, 0, 0, 1))
    left = frames.wheel("wheel_left_joint", 0.7)
    assert (left.parent, left.child, left.xyz) == ("base_link", "wheel_left_link", (0.0, 0.08, 0.023))
    rx = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]])           # rpy (-pi/2, 0, 0)
    rz = np.array([[math.cos(0.7), -math.sin(0.7), 0], [math.sin(0.7), math.cos(0.7), 0], [0, 0, 1]])
    assert _rotation(left.rotation) == pytest.approx(rx @ rz, abs=1e-9)
    assert np.linalg.norm(left.rotation) == pytest.approx(1.0)


def test_urdf_with_another_moving_joint_is_refused(root, tmp_path):
    from path_planning.sim.robot import read_frames
    text = open(os.path.join(root, "urdf", "turtlebot3_burger.urdf")).read()
    bad = tmp_path / "bad.urdf"
    bad.write_text(text.replace('<joint name="scan_joint" type="fixed">', '<joint name="scan_joint" type="revolute">'))
    with pytest.raises(SimError, match="scan_joint.*base_scan"):
        read_frames(str(bad))


def test_the_gyro_heading_follows_the_turn_with_gazebo_noise_and_a_bias_drift_when_asked():
    """Noise-free, the gyro's heading is the true yaw unwrapped (it does not jump at ±π); with the
    TurtleBot3 model's noise it stays within a few hundredths of a degree over a turn; a bias makes
    it drift by bias·t, whose sign the seed draws."""
    def turn(**kw):
        with make([RobotSpec("r1", -1.0, 0.0, 3.0)], **kw) as sim:
            heading, yaws = None, []
            for _ in range(int(round(2 * math.pi / sim.period))):
                state = sim.step({"r1": (0.0, 1.0)})
                if state.odom_tick:
                    heading = state.robot("r1").imu.heading
                    yaws.append(sim.truth("r1").pose.yaw)
            return heading, np.unwrap([3.0] + yaws)[-1], sim.time

    exact, true, _ = turn(gyro_noise=0.0, gyro_bias=0.0, gyro_bias_std=0.0)
    assert true > 3.0 + 5.0 and exact == pytest.approx(true, abs=1e-9)   # past +π and on: unwrapped
    noisy, true_n, _ = turn()
    assert noisy == pytest.approx(true_n, abs=math.radians(0.05))
    drifts = {round((turn(gyro_noise=0.0, gyro_bias=0.01, gyro_bias_std=0.0, seed=s)[0] - true) / 0.01)
              for s in range(4)}
    t = turn(gyro_noise=0.0, gyro_bias=0.0, gyro_bias_std=0.0)[2]
    assert drifts == {round(t), -round(t)}   # ±bias·t, both signs among the seeds


def test_no_temp_file_outlives_the_start(tmp_path, monkeypatch):
    """The URDF copy made for pybullet is gone once the robots are loaded, so a simulator killed
    mid-run (roslaunch's SIGKILL, a crash) leaves nothing behind in the temp folder."""
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    with make([RobotSpec("r1", -1.0, 0.0, 0.0), RobotSpec("r2", 1.0, 0.0, 0.0)]) as sim:
        assert os.listdir(tmp_path) == []
        sim.run(0.1, {"r1": (0.1, 0.0)})
