#!/usr/bin/python3
"""rostest: at rtf 0 the mapper maps every scan. For ``~sim_time`` s of exploration, every scan
stamp the test sees on /ROBOT/scan after the start-up comes back on /ROBOT/scan_mapped, and the
mapper's own counts (``/mapper/scans``) of missed and skipped scans do not grow after it. With the
simulator not waiting for the mapper (``/sim/mapper_timeout`` 0) both fail: about a scan in three is
missed.

The start-up ends ``SETTLE`` s of sim time after the mapper has mapped a scan of every robot.
Before, scans may be missed or skipped: the simulator follows a robot from the mapper's first
report on and does not hold for the scans published before that report reached it; the mapper's tf
may begin after its first scans; and a cold start (a fresh clone compiling its modules) can keep
the mapper busy past the simulator's 30 s wait. CI runs missed the scan at 0.4 s, skipped the one
at 0.8 s for want of tf, and once mapped nothing before 22 s."""
import json
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header, String

SETTLE = 1.0   # s of sim time after the mapper's first mapped scan of every robot: the start-up ends


class MappingLockstepTest(unittest.TestCase):
    def test_the_mapper_maps_every_scan(self):
        robots = rospy.get_param("~robots")
        sent = {r: [] for r in robots}
        done = {r: [] for r in robots}
        subs = [rospy.Subscriber(f"/{r}/scan", LaserScan, lambda m, r=r: sent[r].append(m.header.stamp.to_nsec()),
                                 queue_size=100) for r in robots]
        subs += [rospy.Subscriber(f"/{r}/scan_mapped", Header, lambda m, r=r: done[r].append(m.stamp.to_nsec()),
                                  queue_size=100) for r in robots]
        deadline = time.monotonic() + 120.0   # wall: a cold start imports for long
        while not rospy.is_shutdown() and not all(any(t > 0 for t in done[r]) for r in robots):
            self.assertLess(time.monotonic(), deadline, f"no scan mapped: {done}")
            rospy.sleep(0.1)
        start = max(min(t for t in done[r] if t > 0) for r in robots) * 1e-9 + SETTLE
        while not rospy.is_shutdown() and rospy.get_time() < start:
            rospy.sleep(0.1)
        at_start = json.loads(rospy.wait_for_message("/mapper/scans", String, timeout=30).data)
        t_end = rospy.get_time() + rospy.get_param("~sim_time")
        while not rospy.is_shutdown() and rospy.get_time() < t_end:
            rospy.sleep(1.0)
        for s in subs:
            s.unregister()
        counts = json.loads(rospy.wait_for_message("/mapper/scans", String, timeout=30).data)
        for r in robots:
            mapped = set(done[r])
            seen = [t for t in sent[r] if start * 1e9 <= t <= max(mapped)]
            self.assertGreater(len(seen), 0.9 * 5.0 * rospy.get_param("~sim_time"), f"{r}: scans seen")
            self.assertEqual([t * 1e-9 for t in seen if t not in mapped], [], f"{r}: scans the mapper never finished")
            for kind in ("missed", "skipped"):   # none since the start-up
                self.assertEqual(counts[r][kind], at_start[r][kind], f"{r}: {counts[r]}, at {start:.1f} s: {at_start[r]}")


if __name__ == "__main__":
    rospy.init_node("test_mapping_lockstep")
    rostest.rosrun("path_planning", "test_mapping_lockstep", MappingLockstepTest)
