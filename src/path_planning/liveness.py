"""Peer liveness: a peer that has not announced its path for ``timeout`` s of sim time is silent
(its planner died or hangs); its reservation no longer holds, and the robots waiting on it treat
it as parked where it stands. :meth:`changes` reports each transition once, for the log. ROS-free.
"""
from __future__ import annotations

import math
from typing import Dict, List, Tuple

DEFAULT_TIMEOUT = 2.0   # s of sim time; peers announce at least every 0.2 s


class Liveness:
    def __init__(self, timeout: float = DEFAULT_TIMEOUT):
        if not (math.isfinite(timeout) and timeout > 0):
            raise ValueError(f"peer timeout={timeout!r} must be a positive number of s")
        self.timeout = float(timeout)
        self._last: Dict[str, float] = {}
        self._silent: Dict[str, bool] = {}

    def heard(self, name: str, t: float) -> None:
        self._last[name] = float(t)

    def reset(self, t: float) -> None:
        """Time restarted (the simulator came back): every peer gets a fresh timeout from ``t``."""
        for name in self._last:
            self._last[name] = float(t)

    def silent(self, name: str, t: float) -> bool:
        """True when ``name`` was heard once and not for ``timeout`` s since (never heard: not silent,
        it may still be starting; its pose alone then says where it is)."""
        last = self._last.get(name)
        return last is not None and t - last > self.timeout

    def changes(self, t: float) -> List[Tuple[str, bool, float]]:
        """(peer, now silent?, seconds since heard) for every peer whose state changed."""
        out = []
        for name, last in self._last.items():
            now = t - last > self.timeout
            if now != self._silent.get(name, False):
                self._silent[name] = now
                out.append((name, now, t - last))
        return out
