"""Peer liveness: a peer that has not announced its path for ``timeout`` s of sim time *and*
``wall_timeout`` s of wall time is silent (its planner died or hangs); its reservation no longer
holds, and the robots waiting on it treat it as parked where it stands. Both clocks, because at
rtf 0 the simulator runs 20-50x real time: a live planner on a loaded host can miss 2 s of sim time
between two announcements, but not a second of wall time. :meth:`changes` reports each transition
once, for the log. ``ClockWatch`` does the same for sim time itself. ROS-free (the caller passes both times).
"""
from __future__ import annotations

import math
from typing import Dict, List, Optional, Tuple

DEFAULT_TIMEOUT = 2.0        # s of sim time; peers announce every 0.5 s of sim time (fleet_peers.HEARTBEAT)
DEFAULT_WALL_TIMEOUT = 1.0   # s of wall time


class Liveness:
    def __init__(self, timeout: float = DEFAULT_TIMEOUT, wall_timeout: float = DEFAULT_WALL_TIMEOUT):
        for name, v in (("timeout", timeout), ("wall_timeout", wall_timeout)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"peer {name}={v!r} must be a positive number of s")
        self.timeout, self.wall_timeout = float(timeout), float(wall_timeout)
        self._last: Dict[str, Tuple[float, float]] = {}
        self._silent: Dict[str, bool] = {}

    def heard(self, name: str, t: float, wall: float) -> None:
        self._last[name] = (float(t), float(wall))

    def reset(self, t: float, wall: float) -> None:
        """Time restarted (the simulator came back): every peer gets a fresh timeout from now."""
        for name in self._last:
            self._last[name] = (float(t), float(wall))

    def silent(self, name: str, t: float, wall: float) -> bool:
        """True when ``name`` was heard once and not since for both timeouts (never heard: not
        silent, it may still be starting; its pose alone then says where it is)."""
        last = self._last.get(name)
        return last is not None and t - last[0] > self.timeout and wall - last[1] > self.wall_timeout

    def changes(self, t: float, wall: float) -> List[Tuple[str, bool, float]]:
        """(peer, now silent?, sim seconds since heard) for every peer whose state changed."""
        out = []
        for name, last in self._last.items():
            now = self.silent(name, t, wall)
            if now != self._silent.get(name, False):
                self._silent[name] = now
                out.append((name, now, t - last[0]))
        return out


class ClockWatch:
    """Whether sim time runs, is *held* by a live simulator (it waits for a slow node at rtf 0 and
    says so: :meth:`held`) or has *stopped* (no /clock and no word from the simulator for ``timeout``
    s of wall time: it died or hangs). :meth:`check`, called with the current sim and wall times,
    returns the transition to report, once: ``"held"``, ``"stopped"``, ``"still stopped"`` (every
    ``remind`` s while it stays stopped) or ``"back"``; None otherwise. Only ``"stopped"`` should
    stop a robot: a robot stopped while the simulator holds would change the run it holds for."""

    def __init__(self, timeout: float, t: float, wall: float, remind: float = 30.0):
        self.timeout, self.remind = timeout, remind
        self.state = "running"
        self.seen, self.since = t, wall      # the last sim time seen, and when (wall) it changed
        self.why = ""                        # what the simulator said it waits for
        self._heard: Optional[float] = None  # wall time of its last word
        self._told = 0.0
        self._stopped = False                # reported stopped since sim time last moved

    def held(self, wall: float, why: str) -> None:
        """The simulator said it holds sim time (``why``: whom it waits for)."""
        self._heard, self.why = wall, why

    def check(self, t: float, wall: float) -> Optional[str]:
        if t != self.seen:
            stopped, self.state, self._stopped = self._stopped, "running", False
            self.seen, self.since = t, wall
            return "back" if stopped else None
        if wall - self.since < self.timeout:
            return None
        if self._heard is not None and wall - self._heard < self.timeout:
            if self.state == "held":
                return None
            self.state = "held"
            return "held"
        if self.state != "stopped":
            self.state, self._told, self._stopped = "stopped", wall, True
            return "stopped"
        if wall - self._told >= self.remind:
            self._told = wall
            return "still stopped"
        return None
