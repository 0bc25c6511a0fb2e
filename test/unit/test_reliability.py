"""Runs that always end (issue 13): progress watchdog, peer liveness, the laser obstacle layer, and a
mission that meets a wall its world file lacks (in the pybullet simulator)."""
import math
import os

import numpy as np
import pytest

from path_planning.liveness import ClockWatch, Liveness
from path_planning.mission import Mission, State
from path_planning.obstacle_layer import ObstacleLayer, ObstacleLayerParams
from path_planning.params import load_params
from path_planning.watchdog import ProgressWatchdog, Verdict, WatchdogParams
from path_planning.world import Box, World, build_world, load_world

WORLDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "worlds")


# -- watchdog --------------------------------------------------------------------------------------
def test_watchdog_recovers_then_aborts_without_progress_and_waiting_does_not_count():
    w = ProgressWatchdog(WatchdogParams(patience=2.0, progress_distance=0.1, recoveries=1))
    w.start(5.0)
    assert all(w.update(5.0 - 0.01 * k, 0.1) == Verdict.OK for k in range(100))  # 1 cm/tick: progress
    assert all(w.update(4.0, 0.1, waiting=True) == Verdict.OK for _ in range(100))  # yielding: patient
    verdicts = [w.update(4.0, 0.1) for _ in range(22)]
    assert Verdict.RECOVER in verdicts and set(verdicts[:10]) == {Verdict.OK}  # after 1-2 s of no progress
    w.start(4.0, recovery=True)
    verdicts = [w.update(4.0, 0.1) for _ in range(22)]
    assert Verdict.ABORT in verdicts and "no progress for 2.0 s" in w.reason and "after 1 replan" in w.reason


def test_a_long_tick_counts_for_little_so_a_loaded_host_does_not_abort_a_robot():
    """At rtf 0 on a loaded host one control tick can span seconds of sim time in which the robot
    was not steered; the watchdog counts at most COUNTED_TICK of it, so patience is steered time."""
    from path_planning.mission import COUNTED_TICK
    world, _ = build_world(obstacles="prueba1")
    m = Mission("r1", world, load_params().with_overrides(algorithm="visibility"),
                watchdog=WatchdogParams(patience=10.0, recoveries=0))
    pose = (3.0, -2.0, 0.0)
    assert m.plan_to((-2.5, -0.5), pose)
    ticks = 0
    while m.state == State.DRIVING and ticks < 100:
        m.tick(pose, {}, 5.0)     # the robot does not move; each tick is 5 s of sim time
        ticks += 1
    assert m.state == State.ABORTED and "no progress" in m.record.reason
    assert ticks == pytest.approx(10.0 / COUNTED_TICK, abs=2)   # not 2 ticks of 5 s
    assert m.record.drive_time_s == pytest.approx(5.0 * ticks)   # driving time is all of it


def test_watchdog_and_layer_params_are_checked():
    with pytest.raises(ValueError, match="patience"):
        WatchdogParams(patience=0)
    with pytest.raises(ValueError, match="recoveries"):
        WatchdogParams(recoveries=-1)
    with pytest.raises(ValueError, match="did you mean 'watchdog.patience'"):
        WatchdogParams.from_mapping({"patiance": 5})
    with pytest.raises(ValueError, match="did you mean 'obstacle_layer.margin'"):
        ObstacleLayerParams.from_mapping({"margn": 0.2})
    assert ObstacleLayerParams.from_mapping({"hits": 3}).hits == 3


# -- liveness --------------------------------------------------------------------------------------
def test_a_peer_goes_silent_after_both_timeouts_and_back_when_heard():
    live = Liveness(timeout=2.0, wall_timeout=1.0)
    assert not live.silent("r1", 100.0, 100.0)           # never heard: still starting
    live.heard("r1", 10.0, 0.0)
    assert not live.silent("r1", 11.9, 5.0) and live.changes(11.9, 5.0) == []
    assert not live.silent("r1", 30.0, 0.5)               # sim far ahead of a live, slow planner
    assert live.silent("r1", 12.5, 1.5)
    assert live.changes(12.5, 1.5) == [("r1", True, 2.5)] and live.changes(13.0, 2.0) == []
    live.heard("r1", 13.0, 2.0)
    assert live.changes(13.0, 2.0) == [("r1", False, 0.0)]
    live.reset(0.5, 3.0)                                  # the clock restarted
    assert not live.silent("r1", 1.0, 3.5)


# -- obstacle layer ---------------------------------------------------------------------------------
def scan_of(boxes, sensor, beams=360, max_range=3.5):
    """Ranges from ``sensor`` (x, y, yaw) to ``boxes``, by ray marching (1 mm)."""
    world = World(boxes=tuple(boxes))
    from path_planning.collision import BoxChecker
    chk = BoxChecker(world, 0.0)
    ang = sensor[2] + 2 * math.pi * np.arange(beams) / beams
    r = np.full(beams, np.inf)
    for k, a in enumerate(ang):
        s = np.arange(0.12, max_range, 0.002)
        pts = np.column_stack([sensor[0] + s * math.cos(a), sensor[1] + s * math.sin(a)])
        hit = np.flatnonzero(chk.distance(pts) <= 0.0)
        if len(hit):
            r[k] = s[hit[0]]
    return r


WALL = Box("known", 2.075, 0.0, 0.15, 4.0)
UNKNOWN = Box("unknown", 1.0, 0.0, 0.15, 1.0)


def test_sim_time_that_stands_still_is_held_while_the_simulator_says_so_and_stopped_when_it_does_not():
    w = ClockWatch(timeout=2.0, t=5.0, wall=100.0, remind=30.0)
    assert w.check(5.0, 101.9) is None                      # not yet
    w.held(101.5, "the mapper to finish r1's scan at t=4.80 s")
    assert w.check(5.0, 102.0) == "held" and w.state == "held"
    assert w.check(5.0, 103.0) is None                      # told once
    w.held(103.4, "the mapper to finish r1's scan at t=4.80 s")
    assert w.check(5.0, 105.0) is None                      # still its word within the timeout
    assert w.check(5.0, 105.5) == "stopped"                 # word stopped too: it died while holding
    assert w.check(5.0, 120.0) is None
    assert w.check(5.0, 135.5) == "still stopped"
    assert w.check(5.2, 136.0) == "back" and w.state == "running"
    assert w.check(5.2, 137.0) is None
    assert w.check(5.2, 138.0) == "stopped"                 # no word for 2 s: stopped, not held
    w.held(138.1, "r1's next cmd_vel")
    assert w.check(5.2, 138.2) == "held"                    # alive after all: held (the robot was stopped)
    assert w.check(5.3, 139.0) == "back"                    # it had been reported stopped
    w.held(139.5, "r1's next cmd_vel")
    assert w.check(5.3, 141.2) == "held"
    assert w.check(5.4, 141.5) is None                      # held -> running is not news


def test_layer_marks_what_the_world_lacks_and_forgets_it_when_seen_free():
    layer = ObstacleLayer(World(boxes=(WALL,)), ObstacleLayerParams(hits=2, clear_after=2))
    inc = 2 * math.pi / 360
    known_only = scan_of([WALL], (0.0, 0.0, 0.0))
    with_unknown = scan_of([WALL, UNKNOWN], (0.0, 0.0, 0.0))
    layer.add_scan((0.0, 0.0, 0.0), known_only, 0.0, inc)
    assert layer.boxes() == []                                  # the known wall is not news
    layer.add_scan((0.0, 0.0, 0.0), with_unknown, 0.0, inc)
    assert layer.boxes() == []                                  # one scan is not enough (noise)
    layer.add_scan((0.0, 0.0, 0.0), with_unknown, 0.0, inc)
    boxes = layer.boxes()
    assert boxes and all(0.85 < b.cx < 1.05 and -0.6 < b.cy < 0.6 for b in boxes)
    path = np.array([[0.0, 0.0], [1.8 - 0.3, 0.0]])
    assert layer.blocking(path, 0.3) is not None
    assert layer.blocking(np.array([[0.0, -1.0], [1.5, -1.0]]), 0.3) is None
    for _ in range(2):                                          # the obstacle was taken away
        layer.add_scan((0.0, 0.0, 0.0), known_only, 0.0, inc)
    assert layer.boxes() == []


def test_layer_ignores_other_robots_and_keeps_boxes_dropped_by_hand():
    layer = ObstacleLayer(World(boxes=(WALL,)), ObstacleLayerParams(hits=1))
    robot = Box("r2", 1.0, 0.5, 0.14, 0.14)
    ranges = scan_of([WALL, robot], (0.0, 0.0, 0.0))
    layer.add_scan((0.0, 0.0, 0.0), ranges, 0.0, 2 * math.pi / 360, others=[(1.0, 0.5)])
    assert layer.boxes() == []
    box = layer.add_box(0.5, -0.5)
    layer.add_scan((0.0, 0.0, 0.0), scan_of([WALL], (0.0, 0.0, 0.0)), 0.0, 2 * math.pi / 360)
    assert layer.boxes() == [box] and box.size_x == pytest.approx(0.3)
    with pytest.raises(ValueError):
        layer.add_box(float("nan"), 0.0)


# -- a mission in the simulator, a wall the planner does not know ---------------------------------------
PATIENCE = 8.0   # s (sim): the watchdog's


def run_in_sim(sim_world, goal=(1.5, 0.0), t_max=120.0):
    pytest.importorskip("pybullet", reason="pybullet is not importable (it comes with the venv: make setup)")
    from path_planning.sim import RobotSpec, SimParams, resolve_paths
    from path_planning.sim.simulator import Simulator

    world = load_world(os.path.join(WORLDS, "one_wall.world"), bounds=(-4.0, 4.0, -4.0, 4.0))  # no unknown wall
    params = load_params().with_overrides(algorithm="rrt", seed=3, iterations=3000)
    log, when, clock = [], [], [0.0]     # the log lines and their sim times

    def note(line):
        log.append(line)
        when.append(clock[0])
    # retries: the planner node's default (~retries 2): a replan that runs out of budget tries the next seed
    m = Mission("r1", world, params, retries=2, watchdog=WatchdogParams(patience=PATIENCE), log=note)
    sp = resolve_paths(SimParams(world=os.path.join(WORLDS, sim_world), robots=(RobotSpec("r1", -1.0, 0.0, 0.0),),
                                 rtf=0.0))
    with Simulator(sp) as sim:
        g = sim.truth("r1").pose
        assert m.plan_to(goal, (g.x, g.y, g.yaw))
        dt, t, ox = 0.05, 0.0, sim.geometry.scan_offset[0]
        steps = max(1, int(round(dt / sim.period)))
        while t < t_max and not m.take_outcome():
            g = sim.truth("r1").pose
            u, w = m.tick((g.x, g.y, g.yaw), {}, dt).command
            for _ in range(steps):
                state = sim.step({"r1": (u, w)})
                if state.scan_tick:   # each scan once, at the pose it was taken from (the node's tf at its stamp)
                    s = sim.truth("r1").pose
                    m.layer.add_scan((s.x + ox * math.cos(s.yaw), s.y + ox * math.sin(s.yaw), s.yaw),
                                     sim.last_scan("r1"), sim.lidar.angle_min, sim.lidar.increment)
            t += dt
            clock[0] = t
        contacts = state.robot("r1").contact_count
    return m, log, contacts, t, when


def test_unknown_wall_is_seen_by_the_laser_and_driven_round_without_contact():
    m, log, contacts, _, _ = run_in_sim("one_wall_unknown_wall.world")
    assert m.state == State.ARRIVED, (m.record.reason, log)
    assert contacts == 0
    assert m.record.replans >= 1 and any("not in the world file" in s for s in log)
    assert m.record.goal_error < 0.08


def test_no_way_round_unknown_walls_aborts_with_a_reason():
    """The goal is in a room closed by walls the planner does not know: the robot looks for a way in
    (it cannot know there is none before its laser has seen the walls), then gives up with a reason."""
    m, log, contacts, t, when = run_in_sim("one_wall_closed.world", t_max=200.0)
    assert m.state == State.ABORTED and m.record.status == "ABORTED", (t, log)
    assert "no way round" in m.record.reason or "no progress" in m.record.reason, m.record.reason
    assert contacts == 0
    # it drives round the walls' seen ends (about 22 s here) and gives up at most a patience after
    # its laser last showed it something new
    last_seen = max(w for line, w in zip(log, when) if "not in the world file" in line)
    assert t - last_seen <= PATIENCE, (last_seen, t, log)
