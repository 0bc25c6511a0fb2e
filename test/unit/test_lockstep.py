"""Lockstep at rtf 0: which driven robots hold the simulation, and what a timeout does."""
from path_planning.sim.lockstep import Lockstep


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
