"""Progress watchdog of one robot's drive, as move_base's controller patience and oscillation
timeout: the robot must get ``progress_distance`` closer to its goal (along its path) at least
every ``patience`` s of sim time, time spent waiting for another robot aside. When it does not,
the caller recovers (replans from where the robot is, with what its laser sees); after
``recoveries`` recoveries without progress it aborts the goal. ROS-free.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from path_planning.paramspec import ParamSet, param


@dataclass(frozen=True)
class WatchdogParams(ParamSet):
    """The planner node's ``~watchdog`` dict (unknown keys rejected)."""

    PREFIX = "watchdog"
    patience: float = param(10.0, "sim time without progress before a recovery", "s", 0.0, lo_open=True)
    progress_distance: float = param(0.1, "closer to the goal that counts as progress", "m", 0.0, lo_open=True)
    recoveries: int = param(1, "replans without progress before ABORTED", "", 0, integer=True)


class Verdict(enum.Enum):
    OK = "ok"
    RECOVER = "recover"
    ABORT = "abort"


class ProgressWatchdog:
    """Call :meth:`start` with each new plan's remaining length, then :meth:`update` every tick."""

    def __init__(self, params: WatchdogParams = WatchdogParams()):
        self.params = params
        self.recoveries = 0
        self.best = math.inf
        self.stalled = 0.0
        self.reason = ""

    def start(self, remaining: float, recovery: bool = False) -> None:
        """A new goal (``recovery`` False) or a recovery's new path: the patience starts again."""
        if not recovery:
            self.recoveries = 0
        self.best = float(remaining)
        self.stalled = 0.0

    def update(self, remaining: float, dt: float, waiting: bool = False) -> Verdict:
        """``remaining`` m to the goal along the path; ``waiting``: held by another robot."""
        p = self.params
        if remaining <= self.best - p.progress_distance:
            self.best = remaining
            self.stalled = 0.0
            self.recoveries = 0
            return Verdict.OK
        if waiting:
            return Verdict.OK
        self.stalled += dt
        if self.stalled < p.patience:
            return Verdict.OK
        self.stalled = 0.0
        self.reason = (f"no progress for {p.patience:.1f} s (sim), still {remaining:.2f} m from the goal"
                       + (f" after {self.recoveries} replan(s)" if self.recoveries else ""))
        if self.recoveries >= p.recoveries:
            return Verdict.ABORT
        self.recoveries += 1
        return Verdict.RECOVER
