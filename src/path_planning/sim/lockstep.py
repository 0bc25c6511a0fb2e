"""Lockstep at rtf 0: the simulator runs as fast as its robots' controllers, not faster.

Unthrottled, the simulator outruns a controller that ticks at 20 Hz of sim time: on an idle host
its commands land a few tenths of a simulated second late, the robot overshoots its stops, and the
run depends on how fast the host is. So a robot that is being driven (its last ``cmd_vel`` was not
zero) holds the simulation once ``lag`` s of sim time have passed since that command, until the
next one arrives. A robot at rest, or whose controller went away, holds nothing.

No controller rate is configured here: a controller slower than ``lag`` makes the wait time out
(``timeout`` s of wall time), which doubles that robot's lag (up to ``max_lag``, then it holds nothing)
and says so; the lag is back to ``lag`` once the robot is told to stop. ``MapperLockstep`` does the
same for a mapper's scans (one scan period at most), ``MapperStart`` for a mapper that is
still starting, and ``ControllersStart`` for planners that are still starting. ROS-free: the simulator node calls ``command``
/ ``mapped`` from its callbacks (under a lock) and ``late`` / ``hold`` from its loop.
"""
from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional

_EPS = 1e-6   # s: stamps compared as sent (stamp_of rounds to ns)


@dataclass
class _Robot:
    last: float = 0.0       # sim time of the last command
    moving: bool = False    # the last command was not zero
    lag: float = 0.0


class Lockstep:
    def __init__(self, names, lag: float, max_lag: float = 1.0):
        self.base_lag, self.max_lag = lag, max(max_lag, lag)
        self._robots: Dict[str, _Robot] = {n: _Robot(lag=lag) for n in names}

    def command(self, name: str, t: float, v: float, w: float) -> None:
        """``name``'s controller sent (v, w) when the simulation was at ``t``."""
        r = self._robots[name]
        r.last, r.moving = t, (v != 0.0 or w != 0.0)
        if not r.moving:
            r.lag = self.base_lag

    def release(self, name: str) -> None:
        """Hold nothing for ``name`` until its next command (its controller disconnected)."""
        self._robots[name].moving = False

    def late(self, t: float) -> List[str]:
        """The driven robots whose next command is due at sim time ``t``."""
        return [n for n, r in self._robots.items() if r.moving and t - r.last >= r.lag - 1e-9]

    def timed_out(self, name: str) -> str:
        """The wait for ``name`` timed out: lengthen its lag, or stop holding for it; what happened."""
        r = self._robots[name]
        if r.lag < self.max_lag:
            r.lag = min(2.0 * r.lag, self.max_lag)
            return f"{name}: no cmd_vel within {r.lag / 2:.3f} s of sim time: its lockstep lag is now {r.lag:.3f} s"
        r.moving = False
        return (f"{name}: no cmd_vel within {r.lag:.3f} s of sim time while driving: the simulator runs on "
                f"without it until its next command")

    def lag(self, name: str) -> float:
        return self._robots[name].lag

    def waiting_for(self, name: str) -> str:
        return f"{name}'s next cmd_vel"


class MapperLockstep:
    """Lockstep with a mapper: at a scan tick the simulator holds until the mapper is done with
    each robot's previous scan, so it never runs more than one scan period ahead of the mapping and
    no scan is dropped because the mapper was busy (a relocalization takes seconds).

    The mapper tells which scan it is done with (``mapped``: the stamp of the last scan it
    integrated or skipped, per robot); the simulator tells which it published (``published``). A
    robot is followed from the mapper's first report on: a mapper that is absent, does not map that
    robot or went away (``release``) holds nothing. A wait that times out lets the simulation run on
    for that robot (warned) until the mapper reports the scan that was due, then holds again.
    """

    def __init__(self, names, period: float):
        self.period = period                                   # s of sim time between scans
        self._sent: Dict[str, Optional[float]] = {n: None for n in names}    # last scan published
        self._done: Dict[str, Optional[float]] = {n: None for n in names}    # None: not followed
        self._waived: Dict[str, Optional[float]] = {n: None for n in names}  # timed out: until this scan

    def published(self, name: str, t: float) -> None:
        """The simulator published ``name``'s scan stamped ``t``."""
        self._sent[name] = t

    def mapped(self, name: str, t: float) -> None:
        """The mapper is done with ``name``'s scan stamped ``t`` (call under the wait's condition and
        notify it)."""
        done = self._done[name]
        if done is None and t <= _EPS:   # "done with none": it listens from now on; a scan sent before may
            self._sent[name] = None      # not have reached it, so the next is the first one awaited
        self._done[name] = t if done is None else max(done, t)
        waived = self._waived[name]
        if waived is not None and t >= waived - _EPS:
            self._waived[name] = None

    def release(self, name: str) -> None:
        """The mapper left: hold nothing for ``name`` until its next report."""
        self._done[name] = None
        self._waived[name] = None

    def late(self, t: float) -> List[str]:
        """The followed robots whose mapper has not finished their last scan when the next is due
        at sim time ``t``."""
        return [n for n, done in self._done.items()
                if done is not None and self._waived[n] is None and self._sent[n] is not None
                and done < self._sent[n] - _EPS and t >= self._sent[n] + self.period - _EPS]

    def waiting_for(self, name: str) -> str:
        return f"the mapper to finish {name}'s scan at t={self._sent[name]:.2f} s"

    def started(self) -> bool:
        """The mapper has reported on some robot."""
        return any(done is not None for done in self._done.values())

    def timed_out(self, name: str) -> str:
        """The wait for ``name``'s mapper timed out: run on without it until it is done with the scan
        it was due to finish; what happened."""
        self._waived[name] = self._sent[name]
        return (f"{name}: the mapper is not done with its scan at t={self._sent[name]:.2f} s (last done "
                f"{self._done[name]:.2f} s): the simulator runs on without it until it catches up; "
                f"scans it misses meanwhile are not mapped")


class MapperStart:
    """A mapper is on its way (it may take seconds to start): the first scans wait until it reports
    on some robot (it says "done with none" once it listens to the scans), then until every robot
    is ``ready`` (the node's test: the mapper does not map it, or it has reported on it and that
    robot's scans reach it), so that none goes out unheard: a mapper reporting on r1 may not yet
    have said so on r2, and a ROS publisher sends to a new subscriber only a moment after that
    subscriber counts the connection. A timeout lets the simulation run on without it (the mapper
    is followed from whenever it reports)."""

    MAPPER = "<mapper>"   # who is late while no mapper reports: not a ROS name, so no robot's

    def __init__(self, mapper: MapperLockstep, names, ready: Callable[[str], bool]):
        self.mapper = mapper
        self.names = list(names)
        self.ready = ready
        self.gave_up = False

    def late(self, t: float) -> List[str]:
        if self.gave_up:
            return []
        if not self.mapper.started():
            return [self.MAPPER]
        return [n for n in self.names if not self.ready(n)]

    def release(self, name: str) -> None:
        self.gave_up = True

    def waiting_for(self, name: str) -> str:
        return "the mapper to start" if name == self.MAPPER else f"the mapper to listen to {name}'s scans"

    def timed_out(self, name: str) -> str:
        self.gave_up = True
        if name == self.MAPPER:
            return "no mapper started: the simulator runs on; scans it misses before it starts are not mapped"
        return (f"the mapper does not listen to {name}'s scans yet: the simulator runs on; {name}'s scans it "
                f"misses are not mapped")


class ControllersStart:
    """A fleet's planners take seconds of wall time to start and to plan their first path; at rtf 0
    sim time would run on meanwhile (tens of seconds), and each robot would set off at a sim time
    that the host's speed decides. So the simulation waits before its first step until each of
    ``names`` has a controller that is ``ready`` (the node's test: it publishes the robot's cmd_vel
    and listens to /tf, so the first pose reaches it), and after its first odometry until each has
    sent its first command (a planner with nothing to drive to sends a stop): every robot sets off at
    the same sim time on a fast or a loaded host. A timeout lets it run on without the controllers
    that did not come."""

    def __init__(self, names, ready: Callable[[str], bool]):
        self.names = list(names)
        self.ready = ready
        self.stepped = False   # False: before the first step (controllers connect); True: first commands
        self._waiting = set(self.names)
        self.gave_up = False

    def command(self, name: str) -> None:
        """``name``'s controller sent a command."""
        self._waiting.discard(name)

    def late(self, t: float) -> List[str]:
        if self.gave_up:
            return []
        if not self.stepped:
            return [n for n in self.names if n in self._waiting and not self.ready(n)]
        return [n for n in self.names if n in self._waiting]

    def release(self, name: str) -> None:
        self._waiting.discard(name)

    def waiting_for(self, name: str) -> str:
        return f"{name}'s first cmd_vel" if self.stepped else f"{name}'s controller to connect"

    def timed_out(self, name: str) -> str:
        self.gave_up = True
        what = "no cmd_vel from its controller" if self.stepped else "no controller publishes its cmd_vel and listens to /tf"
        return (f"{name}: {what} since the start: the simulator runs on without waiting for it (it sets off at "
                f"whatever sim time its first command comes)")


BEAT_EVERY = 0.5   # s of wall time between two "still holding" calls of a long hold


def hold(who, t: float, cond: threading.Condition, timeout: float, connected: Callable[[str], bool],
         stop: Callable[[], bool], warn: Callable[[str], None],
         beat: Optional[Callable[[str], None]] = None) -> None:
    """Block until ``who`` (a Lockstep or MapperLockstep) has no one late at sim time ``t``: the
    awaited message came (recorded under ``cond``, which is notified), its sender left (``connected``
    false: ``release``), or ``timeout`` s of wall time passed (``timed_out``, told to ``warn``);
    ``stop`` true ends the wait. Lateness is checked under ``cond`` before every wait, so a message
    that came while the caller published /clock is not waited for (a lost wake-up: one hold in a
    hundred took a whole 50 ms slice, and holds were most of a two-robot run's wall time).
    A hold longer than ``BEAT_EVERY`` s tells ``beat`` whom it waits for, and again every
    ``BEAT_EVERY`` s: the nodes on /clock can tell a simulator that holds sim time from one that
    died."""
    start = time.monotonic()
    deadline, next_beat = start + timeout, start + BEAT_EVERY if beat is not None else math.inf
    while not stop():
        with cond:
            late = who.late(t)
        if not late:
            return
        gone = [n for n in late if not connected(n)]
        with cond:
            for n in gone:
                who.release(n)
            late = who.late(t)
            if not late:
                return
            wall = time.monotonic()
            if wall >= next_beat:
                beat(", ".join(who.waiting_for(n) for n in late))
                next_beat = wall + BEAT_EVERY
            left = deadline - wall
            if left <= 0:
                for n in late:
                    warn(who.timed_out(n))
                deadline = time.monotonic() + timeout
                continue
            cond.wait(min(left, next_beat - wall, 0.05))
