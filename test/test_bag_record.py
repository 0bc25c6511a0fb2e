#!/usr/bin/python3
"""rostest: the bag of a run holds markers, paths, tf, tf_static, odom, scan and results."""
import json
import os
import subprocess
import time
import unittest

import rosbag
import rospy
import rostest

EXPECTED = {  # topic: minimum message count for a run of several sim seconds
    "/tf": 100, "/tf_static": 1, "/r1/planner/markers": 1, "/r2/planner/markers": 1,
    "/r1/plan": 1, "/r2/plan": 1, "/r1/odom": 100, "/r2/odom": 100, "/r1/scan": 10, "/r2/scan": 10,
    "/r1/planner/result": 1, "/r2/planner/result": 1, "/sim/contacts": 1,
}


class BagRecordTest(unittest.TestCase):
    def test_bag_topics_and_counts(self):
        output, bag = rospy.get_param("~output"), rospy.get_param("~bag")
        t0 = time.time() - 60   # files of an earlier run are older than this launch

        def fresh(path):
            return os.path.isfile(path) and os.path.getmtime(path) > t0

        deadline = time.time() + 150
        while time.time() < deadline and not fresh(output):
            time.sleep(0.2)
        self.assertTrue(fresh(output), "the monitor wrote no results")
        with open(output) as f:
            run = json.load(f)
        self.assertEqual(len(run["records"]), 2, run)
        time.sleep(1.0)   # the last result messages reach the recorder
        nodes = subprocess.run(["rosnode", "list"], stdout=subprocess.PIPE, text=True, timeout=30).stdout.split()
        self.assertIn("/record", nodes, f"the recorder is not running (can it write {bag}?)")
        subprocess.run(["rosnode", "kill", "/record"], check=True, timeout=30,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 30
        while time.time() < deadline and (os.path.exists(bag + ".active") or not fresh(bag)):
            time.sleep(0.2)
        self.assertTrue(fresh(bag), f"no closed bag of this run at {bag}")
        info = rosbag.Bag(bag).get_type_and_topic_info().topics
        for topic, minimum in EXPECTED.items():
            self.assertIn(topic, info, f"{topic} missing from the bag; has {sorted(info)}")
            self.assertGreaterEqual(info[topic].message_count, minimum, f"{topic}: {info[topic].message_count} messages")
        self.assertEqual(info["/tf_static"].connections, 1, "the simulator's tf_static (both robots' fixed links)")
        with rosbag.Bag(bag) as b:
            static = {t.child_frame_id for _, m, _ in b.read_messages(topics=["/tf_static"]) for t in m.transforms}
        self.assertTrue({"r1/base_link", "r1/base_scan", "r2/base_link", "r2/base_scan"} <= static, static)
        self.assertNotIn("/clock", info, "rosbag play --clock makes the clock; a recorded one would fight it")
        # results in the bag are the final ones the monitor wrote
        with rosbag.Bag(bag) as b:
            finals = [json.loads(m.data) for _, m, _ in b.read_messages(topics=["/r1/planner/result"])]
        self.assertTrue(finals[-1]["final"] and finals[-1]["arrived"])


if __name__ == "__main__":
    rospy.init_node("test_bag_record")
    rostest.rosrun("path_planning", "test_bag_record", BagRecordTest)
