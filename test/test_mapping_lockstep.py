#!/usr/bin/python3
"""rostest: at rtf 0 the mapper maps every scan. The simulator's first scans wait until the mapper
listens (mapping.launch passes ``await_mapper:=true`` to the fleet launch; a cold start, a fresh
clone compiling its modules, kept the mapper from its first scan for 22 s), then each scan waits until the mapper is done with
the robot's previous one. For ``~sim_time`` s of exploration every scan stamp the test sees on
/ROBOT/scan comes back on /ROBOT/scan_mapped, and the mapper's own counts (``/mapper/scans``) of
missed and skipped scans stay 0 from the simulator's first scan (0.2 s: 5 Hz), the mapper's first, on. With the simulator not waiting for the
mapper (``/sim/mapper_timeout`` 0) both fail: about a scan in three is missed. Every scan is turned by
the robot's gyro (``no_imu`` 0): the simulator's /ROBOT/imu sample at the scan's stamp reaches the
mapper in time."""
import json
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header, String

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
        t_end = rospy.get_time() + rospy.get_param("~sim_time")
        while not rospy.is_shutdown() and rospy.get_time() < t_end:
            rospy.sleep(1.0)
        for s in subs:
            s.unregister()
        counts = json.loads(rospy.wait_for_message("/mapper/scans", String, timeout=30).data)
        for r in robots:
            mapped = set(done[r])
            # from the first report this test heard: its two subscriptions connect at different times
            # (a clean-clone CI run heard the 0.2 s scan but not its report); the mapper's own counts
            # below cover the start
            heard = min(t for t in mapped if t > 0)
            seen = [t for t in sent[r] if heard <= t <= max(mapped)]
            self.assertGreater(len(seen), 0.9 * 5.0 * rospy.get_param("~sim_time"), f"{r}: scans seen")
            self.assertEqual([t * 1e-9 for t in seen if t not in mapped], [], f"{r}: scans the mapper never finished")
            self.assertLessEqual(counts[r]["first"], 1.0 / 5.0 + 1e-6, f"{r}: the mapper's first scan")  # the sim's first
            self.assertEqual((counts[r]["missed"], counts[r]["skipped"], counts[r]["no_imu"]), (0, 0, 0),
                             f"{r}: {counts[r]}")


if __name__ == "__main__":
    rospy.init_node("test_mapping_lockstep")
    rostest.rosrun("path_planning", "test_mapping_lockstep", MappingLockstepTest)
