"""A gyro's headings by stamp, for the mapper: kept unwrapped, read at a scan's stamp. ROS-free."""
from __future__ import annotations

import bisect
import collections
from typing import Optional

from path_planning.geometry import wrap_angle

SPAN = 10.0   # s of headings kept
GAP = 0.2     # s: a stamp between samples farther apart than this has no heading


class Headings:
    """One robot's gyro headings (an IMU's orientation yaw), unwrapped, by stamp."""

    def __init__(self):
        self.stamps = collections.deque()
        self.yaws = collections.deque()
        self.count = 0

    def add(self, stamp: float, yaw: float) -> None:
        if self.stamps and stamp < self.stamps[-1] - GAP:   # time went back (a restarted simulator)
            self.stamps.clear()
            self.yaws.clear()
        if self.stamps and stamp <= self.stamps[-1]:
            return   # a repeated or out-of-order sample: kept out of the interpolation
        if self.yaws:
            yaw = self.yaws[-1] + wrap_angle(yaw - self.yaws[-1])
        self.stamps.append(stamp)
        self.yaws.append(yaw)
        self.count += 1
        while self.stamps[0] < stamp - SPAN:
            self.stamps.popleft()
            self.yaws.popleft()

    def at(self, stamp: float) -> Optional[float]:
        """The heading at ``stamp``, interpolated; None outside the samples or in a gap of more than ``GAP``."""
        st = self.stamps
        k = bisect.bisect_left(st, stamp)
        if k < len(st) and st[k] == stamp:
            return self.yaws[k]
        if k == 0 or k == len(st) or st[k] - st[k - 1] > GAP:
            return None
        f = (stamp - st[k - 1]) / (st[k] - st[k - 1])
        return self.yaws[k - 1] + f * (self.yaws[k] - self.yaws[k - 1])

    def covers(self, stamp: float) -> bool:
        """A sample at or after ``stamp`` is in."""
        return bool(self.stamps) and self.stamps[-1] >= stamp
