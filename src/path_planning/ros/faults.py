"""Time faults of a node on /clock: the simulator stopping (no /clock) or restarting (time jumps back).

``TimeGuard`` watches /clock from a wall-clock thread (sim time cannot tell that sim time stopped) and
says so in the log, once when /clock stops for ``timeout`` s of wall time, every 30 s while it stays
stopped, and once when it comes back; ``on_stop`` runs when it stops (the planner holds its robot).
A simulator that holds sim time at rtf 0 (waiting for a slow mapper or controller) says so on its
``~holding`` topic: that is logged once and stops nothing (``liveness.ClockWatch``).
A jump back is reported by :meth:`jumped_back`, called from the node's loop with each tick's time.
``init_node`` makes sure a node that was told to shut down does exit.
"""
from __future__ import annotations

import faulthandler
import os
import sys
import threading
import time
from typing import Callable

import rospy
from std_msgs.msg import String

from path_planning.liveness import ClockWatch


class TimeGuard:
    def __init__(self, name: str, on_stop: Callable[[], None], holding_topic: str, timeout: float = 2.0):
        self.name = name
        self.on_stop = on_stop
        self._last = rospy.Time.now().to_sec()
        self._watch_state = ClockWatch(timeout, self._last, time.monotonic())
        self._sub = rospy.Subscriber(holding_topic, String, self._on_holding, queue_size=1)
        self._thread = threading.Thread(target=self._watch, name=f"{name}-clock-guard", daemon=True)
        self._thread.start()

    def _on_holding(self, msg: String) -> None:
        self._watch_state.held(time.monotonic(), msg.data)

    def _watch(self) -> None:
        w = self._watch_state
        while not rospy.is_shutdown():
            time.sleep(0.25)
            wall = time.monotonic()
            stuck = wall - w.since
            change = w.check(rospy.Time.now().to_sec(), wall)
            if change == "back":
                rospy.logwarn("%s: /clock is back at t=%.2f s after %.1f s (wall) without it", self.name, w.seen,
                              stuck)
            elif change == "held":
                rospy.loginfo("%s: the simulator holds sim time (%s)", self.name, w.why)
            elif change in ("stopped", "still stopped"):
                rospy.logerr("%s: no /clock for %.1f s (wall), sim time stuck at %.2f s, and no word from the "
                             "simulator: it stopped or died; robot held until it returns", self.name, stuck, w.seen)
                if change == "stopped":
                    self.on_stop()

    def jumped_back(self, now: float) -> bool:
        """True (and logged) when ``now`` is earlier than the last tick's time: the simulator restarted."""
        last, self._last = self._last, now
        if now < last - 1e-6:
            rospy.logerr("%s: /clock jumped back from %.2f s to %.2f s: the simulator restarted", self.name, last, now)
            return True
        return False


EXIT_GRACE = 10.0   # s of wall time; roslaunch escalates to SIGTERM after 15


def init_node(name: str, **kw) -> None:
    """``rospy.init_node``, and a node that still runs ``EXIT_GRACE`` s after its shutdown began
    writes every thread's stack to stderr (its log) and exits with status 1. rospy's subscriber
    threads are not daemons: one blocked on the socket of a peer that hangs likewise keeps the
    process alive for ever, holding its launcher's pipes and a core if it is the simulator."""
    rospy.init_node(name, **kw)
    rospy.on_shutdown(lambda: threading.Thread(target=_exit_later, name="exit-guard", daemon=True).start())


def _exit_later() -> None:
    time.sleep(EXIT_GRACE)
    sys.stderr.write(f"{rospy.get_name()}: still running {EXIT_GRACE:g} s after shutdown began; its threads:\n")
    faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
    sys.stderr.flush()
    os._exit(1)
