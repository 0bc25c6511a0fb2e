"""SimRate: the planner's loop rate in sim time, driven here by a fake /clock thread (no master)."""
import threading
import time

import pytest

rospy = pytest.importorskip("rospy")
import genpy  # noqa: E402
import rospy.rostime  # noqa: E402
from rospy.exceptions import ROSTimeMovedBackwardsException  # noqa: E402

from path_planning.ros.sim_rate import SimRate  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning")   # rospy's own


@pytest.fixture
def clock():
    """Set sim time as /clock does (rospy's own setter, which notifies the clock condition); back to
    wall time afterwards."""
    def at(t):
        rospy.rostime._set_rostime(genpy.Time(0, int(round(t * 1e9))))
    initialized = rospy.rostime._rostime_initialized
    rospy.rostime.set_rostime_initialized(True)
    at(10.0)
    yield at
    rospy.rostime._rostime_current = None
    rospy.rostime.set_rostime_initialized(initialized)


def ticking(at, times, pause=0.005):
    def run():
        for t in times:
            time.sleep(pause)
            at(t)
    th = threading.Thread(target=run, daemon=True)
    th.start()
    return th


def test_sleeps_to_each_deadline_on_the_grid(clock):
    rate = SimRate(20.0)
    th = ticking(clock, [10.0 + k * 0.01 for k in range(1, 40)])
    deadlines = []
    for _ in range(3):
        rate.sleep()
        deadlines.append(rate.last)
        assert rospy.get_time() >= rate.last * 1e-9 - 1e-9   # not before its deadline (later on a busy host)
    th.join()
    assert deadlines == [10_050_000_000, 10_100_000_000, 10_150_000_000]   # on the grid, no float drift


def test_a_late_loop_catches_up_then_resets_after_two_periods(clock):
    rate = SimRate(20.0)
    clock(10.07)            # one period late: the next deadline is still 10.05, then 10.10
    rate.sleep()
    assert rate.last == 10_050_000_000
    clock(10.40)            # far behind: the grid restarts from now
    rate.sleep()
    assert rate.last == 10_400_000_000


def test_time_moving_back_raises(clock):
    rate = SimRate(20.0)
    ticking(clock, [10.01, 3.0])
    with pytest.raises(ROSTimeMovedBackwardsException):
        rate.sleep()
    assert rate.last == 3_000_000_000


def test_wall_time_without_a_clock():
    """No /clock notifies the condition: the loop still runs at its rate (not at one tick per 0.5 s)."""
    initialized = rospy.rostime._rostime_initialized
    rospy.rostime.set_rostime_initialized(True)
    try:
        rate = SimRate(50.0)
        t0 = time.monotonic()
        for _ in range(5):
            rate.sleep()
        assert 0.08 <= time.monotonic() - t0 < 2.0
    finally:
        rospy.rostime.set_rostime_initialized(initialized)
