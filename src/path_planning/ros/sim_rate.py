"""A control loop's rate in ROS time, as rospy.Rate, without its costs and its lost wake-up.

rospy.Rate.sleep builds genpy Time and Duration objects at each check (a sixth of a parked planner's
main thread with eight robots), and tests the clock outside rospy's clock condition before waiting
on it: a /clock that comes in between is missed until the next one, or for 0.5 s of wall time. Here
the time is read under that condition, which the /clock callback notifies while holding it.
"""
from __future__ import annotations

import rospy
import rospy.core
import rospy.rostime
from rospy.exceptions import ROSInterruptException, ROSTimeMovedBackwardsException


def _now_ns() -> int:
    t = rospy.rostime.get_rostime()
    return t.secs * 1_000_000_000 + t.nsecs


class SimRate:
    """Deadlines in integer nanoseconds, as ROS time is: float sums of 0.05 s drift off the grid
    of /clock stamps, and a deadline 1e-15 s past a stamp waits for the next one."""

    def __init__(self, hz: float):
        self.period = int(round(1e9 / hz))
        self.last = _now_ns()

    def sleep(self) -> None:
        """Sleep until one period after the last deadline (or after now, when the loop fell more
        than two periods behind, as rospy.Rate does). ROSTimeMovedBackwardsException when time
        jumps back, ROSInterruptException on shutdown."""
        cond = rospy.rostime.get_rostime_cond()
        deadline = self.last + self.period
        with cond:
            start = now = _now_ns()
            while now < deadline and now >= start and not rospy.core.is_shutdown():
                if rospy.rostime.is_wallclock():   # no /clock (a real robot): nothing notifies
                    cond.wait((deadline - now) * 1e-9)
                else:
                    cond.wait(0.5)
                now = _now_ns()
        if now < start:
            self.last = now
            raise ROSTimeMovedBackwardsException((start - now) * 1e-9)
        if rospy.core.is_shutdown():
            raise ROSInterruptException("ROS shutdown request")
        self.last = now if now - deadline > 2 * self.period else deadline
