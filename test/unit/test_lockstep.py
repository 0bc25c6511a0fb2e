"""Lockstep at rtf 0: which driven robots and which mapper hold the simulation, and what a timeout does."""
import threading
import time

from path_planning.sim.lockstep import ControllersStart, Lockstep, MapperLockstep, MapperStart, hold


def test_a_driven_robot_holds_the_sim_its_lag_after_its_last_command():
    ls = Lockstep(["r1", "r2"], lag=0.06)
    assert ls.late(10.0) == []                      # nobody driven yet
    ls.command("r1", 1.00, 0.2, 0.0)
    assert ls.late(1.05) == []
    assert ls.late(1.06) == ["r1"]
    ls.command("r1", 1.06, 0.2, 0.1)
    assert ls.late(1.07) == []


def test_a_robot_told_to_stop_or_released_holds_nothing():
    ls = Lockstep(["r1", "r2"], lag=0.06)
    ls.command("r1", 1.0, 0.0, 0.0)
    ls.command("r2", 1.0, 0.1, 0.0)
    assert ls.late(5.0) == ["r2"]
    ls.release("r2")
    assert ls.late(5.0) == []


def test_a_timeout_doubles_the_lag_up_to_the_cap_then_lets_go_and_a_stop_resets_it():
    ls = Lockstep(["r1"], lag=0.06, max_lag=0.2)
    ls.command("r1", 0.0, 0.1, 0.0)
    assert "0.120 s" in ls.timed_out("r1")
    assert ls.late(0.1) == [] and ls.late(0.12) == ["r1"]
    assert "0.200 s" in ls.timed_out("r1")
    assert "runs on without it" in ls.timed_out("r1")
    assert ls.late(9.0) == []
    ls.command("r1", 9.0, 0.0, 0.0)
    assert ls.lag("r1") == 0.06


def _waiter(ls, t, cond, timeout=2.0, connected=lambda n: True, stop=lambda: False):
    warned = []
    t0 = time.monotonic()
    hold(ls, t, cond, timeout, connected, stop, warned.append)
    return time.monotonic() - t0, warned


def test_wait_does_not_wait_for_a_command_that_already_came():
    """The command arrives between the caller's lateness check and the wait (while it published
    /clock): its notify found nobody waiting, and the wait must not sleep a slice for it."""
    cond = threading.Condition()
    ls = Lockstep(["r1"], lag=0.06)
    ls.command("r1", 1.0, 0.2, 0.0)
    assert ls.late(1.06) == ["r1"]
    with cond:
        ls.command("r1", 1.06, 0.2, 0.0)   # no one waits yet: this notify is lost
        cond.notify()
    took, warned = _waiter(ls, 1.06, cond)
    assert took < 0.01 and not warned


def test_wait_ends_on_the_next_command_from_another_thread_and_on_a_timeout():
    cond = threading.Condition()
    ls = Lockstep(["r1"], lag=0.06)
    ls.command("r1", 1.0, 0.2, 0.0)

    def later():
        time.sleep(0.2)
        with cond:
            ls.command("r1", 1.06, 0.2, 0.0)
            cond.notify()
    threading.Thread(target=later).start()
    took, warned = _waiter(ls, 1.06, cond)
    assert 0.05 < took < 0.5 and not warned   # it waited (the thread slept from before t0)
    took, warned = _waiter(ls, 1.12, cond, timeout=0.1)   # no command comes: the lag doubles once
    assert 0.09 < took < 0.5 and warned == ["r1: no cmd_vel within 0.060 s of sim time: its lockstep lag is now 0.120 s"]


def test_wait_lets_go_of_a_robot_whose_controller_left_and_stops_on_request():
    cond = threading.Condition()
    ls = Lockstep(["r1"], lag=0.06)
    ls.command("r1", 1.0, 0.2, 0.0)
    took, warned = _waiter(ls, 1.1, cond, connected=lambda n: False)
    assert took < 0.01 and ls.late(5.0) == []
    ls.command("r1", 1.0, 0.2, 0.0)
    took, _ = _waiter(ls, 1.1, cond, stop=lambda: True)
    assert took < 0.01 and ls.late(1.1) == ["r1"]


def test_the_mapper_holds_the_next_scan_until_it_is_done_with_the_last():
    ml = MapperLockstep(["r1", "r2"], period=0.2)
    ml.published("r1", 1.0)
    assert ml.late(1.2) == []                       # no report yet: an absent mapper holds nothing
    ml.mapped("r1", 0.8)
    assert ml.late(1.19) == [] and ml.late(1.2) == ["r1"]
    ml.mapped("r1", 1.0)
    assert ml.late(1.2) == []
    ml.published("r1", 1.2)
    ml.release("r1")                                # the mapper left
    assert ml.late(1.4) == []


def test_a_mapper_timeout_runs_on_until_it_catches_up_with_the_scan_that_was_due():
    ml = MapperLockstep(["r1"], period=0.2)
    ml.mapped("r1", 0.8)
    ml.published("r1", 1.0)
    msg = ml.timed_out("r1")
    assert msg.startswith("r1: the mapper is not done with its scan at t=1.00 s (last done 0.80 s)")
    ml.published("r1", 1.2)
    assert ml.late(1.4) == []                       # waived
    ml.mapped("r1", 1.0)                            # caught up with the scan that was due: held again
    assert ml.late(1.4) == ["r1"]


def test_hold_waits_for_the_mapper_from_another_thread_and_lets_go_when_it_leaves():
    cond = threading.Condition()
    ml = MapperLockstep(["r1"], period=0.2)
    ml.mapped("r1", 0.8)
    ml.published("r1", 1.0)

    def later():
        time.sleep(0.2)
        with cond:
            ml.mapped("r1", 1.0)
            cond.notify()
    threading.Thread(target=later).start()
    took, warned = _waiter(ml, 1.2, cond)
    assert 0.05 < took < 0.5 and not warned   # it waited (the thread slept from before t0)
    ml.published("r1", 1.2)
    took, warned = _waiter(ml, 1.4, cond, timeout=0.1)
    assert 0.09 < took < 0.5 and len(warned) == 1 and "runs on without it" in warned[0]
    ml.mapped("r1", 1.2)
    ml.published("r1", 1.4)
    took, warned = _waiter(ml, 1.6, cond, connected=lambda n: False)
    assert took < 0.01 and not warned and ml.late(1.6) == []


def test_a_long_hold_says_whom_it_waits_for_every_half_second_and_a_short_one_says_nothing():
    cond = threading.Condition()
    ml = MapperLockstep(["r1"], period=0.2)
    ml.mapped("r1", 0.8)
    ml.published("r1", 1.0)
    beats = []
    hold(ml, 1.2, cond, 1.3, lambda n: True, lambda: False, lambda s: None, beat=beats.append)
    assert beats == ["the mapper to finish r1's scan at t=1.00 s"] * 2   # at 0.5 and 1.0 s, timeout at 1.3
    ls = Lockstep(["r1"], lag=0.06)
    ls.command("r1", 1.0, 0.2, 0.0)
    beats.clear()
    hold(ls, 1.06, cond, 0.3, lambda n: True, lambda: False, lambda s: None, beat=beats.append)
    assert beats == []
    hold(ls, 1.2, cond, 0.6, lambda n: True, lambda: False, lambda s: None, beat=beats.append)
    assert beats == ["r1's next cmd_vel"]


def test_a_mapper_on_its_way_holds_the_first_scans_until_it_listens_then_each_scan_from_the_next():
    cond = threading.Condition()
    ml = MapperLockstep(["r1", "r2"], period=0.2)
    start = MapperStart(ml, ["r1", "r2"], lambda n: True)
    assert start.late(0.2) == [MapperStart.MAPPER] and start.waiting_for(MapperStart.MAPPER) == "the mapper to start"

    def later():
        time.sleep(0.2)
        with cond:
            ml.mapped("r1", 0.0)          # "done with none": it listens
            cond.notify()
    threading.Thread(target=later).start()
    took, warned = _waiter(start, 0.2, cond)
    assert 0.05 < took < 0.5 and not warned and start.late(0.2) == []
    ml.published("r1", 0.2)
    assert ml.late(0.4) == ["r1"]         # the first scan it heard is awaited
    ml.published("r1", 0.4)
    ml.release("r1")
    ml.mapped("r1", 0.0)                  # a mapper that starts mid-run: the scan sent before is not awaited
    assert ml.late(0.6) == []
    ml.published("r1", 0.6)
    assert ml.late(0.8) == ["r1"]
    gone = MapperStart(MapperLockstep(["r1"], period=0.2), ["r1"], lambda n: True)
    took, warned = _waiter(gone, 0.2, cond, timeout=0.1)
    assert len(warned) == 1 and "no mapper started" in warned[0] and gone.late(0.4) == []


def test_the_first_scans_wait_until_the_mapper_listens_to_every_robot_it_maps():
    """A mapper that said "done with none" on r1 only, or whose r2 subscription the simulator's
    publisher has not added yet, would miss r2's first scans (a bench run under load lost r2's first
    two and then held 30 s for one of them): the start waits for every robot the node calls ready."""
    ml = MapperLockstep(["r1", "r2"], period=0.2)
    listening = {"r1": True, "r2": False}
    start = MapperStart(ml, ["r1", "r2"], lambda n: listening[n])
    assert start.late(0.2) == [MapperStart.MAPPER]
    ml.mapped("r1", 0.0)
    assert start.late(0.2) == ["r2"] and start.waiting_for("r2") == "the mapper to listen to r2's scans"
    listening["r2"] = True
    assert start.late(0.2) == []
    listening["r2"] = False
    _, warned = _waiter(start, 0.2, threading.Condition(), timeout=0.1)
    assert len(warned) == 1 and "does not listen to r2's scans" in warned[0] and start.late(0.2) == []


def test_a_robot_named_mapper_is_waited_for_as_a_robot():
    """The start's "no mapper yet" is not a ROS name: a robot called mapper is told apart from it."""
    ml = MapperLockstep(["mapper"], period=0.2)
    start = MapperStart(ml, ["mapper"], lambda n: False)
    assert start.late(0.2) == [MapperStart.MAPPER] != ["mapper"]
    ml.mapped("mapper", 0.0)
    assert start.late(0.2) == ["mapper"] and start.waiting_for("mapper") == "the mapper to listen to mapper's scans"
    assert "does not listen to mapper's scans" in start.timed_out("mapper")


def test_the_start_waits_for_every_controller_to_connect_then_for_its_first_command():
    """Before the first step: until each awaited robot's controller is ready (it would get the first
    pose); after the first odometry: until each has sent a command, a stop included."""
    ready = {"r1": False, "r2": False}
    start = ControllersStart(["r1", "r2"], lambda n: ready[n])
    assert start.late(0.0) == ["r1", "r2"] and start.waiting_for("r1") == "r1's controller to connect"
    ready["r1"] = True
    assert start.late(0.0) == ["r2"]
    ready["r2"] = True
    assert start.late(0.0) == []
    start.stepped = True
    assert start.late(0.033) == ["r1", "r2"] and start.waiting_for("r2") == "r2's first cmd_vel"
    cond = threading.Condition()

    def commands():
        time.sleep(0.05)
        with cond:
            start.command("r2")   # r2's planner found no path: a stop
            cond.notify()
        time.sleep(0.05)
        with cond:
            start.command("r1")
            cond.notify()

    threading.Thread(target=commands).start()
    took, warned = _waiter(start, 0.033, cond)
    assert warned == [] and 0.08 < took < 1.0 and start.late(0.033) == []


def test_a_controller_that_never_comes_is_named_and_the_start_runs_on():
    start = ControllersStart(["r1", "r2"], lambda n: n == "r1")
    _, warned = _waiter(start, 0.0, threading.Condition(), timeout=0.1)
    assert len(warned) == 1 and warned[0].startswith("r2: no controller publishes its cmd_vel and listens to /tf")
    assert start.late(0.0) == [] and start.late(1.0) == []
    start = ControllersStart(["r1"], lambda n: True)
    start.stepped = True
    _, warned = _waiter(start, 0.033, threading.Condition(), timeout=0.1)
    assert len(warned) == 1 and warned[0].startswith("r1: no cmd_vel from its controller since the start")
