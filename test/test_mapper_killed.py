#!/usr/bin/python3
"""rostest: the mapper dies (SIGKILL) while two robots explore mundo at rtf 0 (``mapping.launch``,
started by the test). Without a new map the exploration cannot go on: the explorer must say so
within its ``~map_timeout`` (30 s of sim time), stop, save no map and exit 1, which ends that
launch; it must not report the exploration finished. On the way, no tf listener may warn
TF_REPEATED_DATA (the mapper once sent map -> odom twice with one stamp, thousands of lines a run)."""
import os
import re
import signal
import subprocess
import tempfile
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from rosgraph_msgs.msg import Log


def pid_of(node):
    """The process id of a running node (its XML-RPC getPid)."""
    uri = rosgraph.Master("/test_mapper_killed").lookupNode(node)
    return xmlrpc.client.ServerProxy(uri).getPid("/test_mapper_killed")[2]


class MapperKilledTest(unittest.TestCase):
    def test_exploration_ends_unfinished_when_the_mapper_dies(self):
        logs = []
        rospy.Subscriber("/rosout", Log, lambda m: logs.append((m.name, m.level, m.msg)))
        folder = tempfile.mkdtemp()
        map_file = os.path.join(folder, "map")
        output = open(os.path.join(folder, "launch.log"), "w+")   # a pipe would fill and block the nodes
        launch = subprocess.Popen(["roslaunch", "path_planning", "mapping.launch", "rtf:=0", f"map_file:={map_file}"],
                                  stdout=output, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            deadline = time.time() + 150
            while not any(name == "/explorer" and "-> frontier" in msg for name, _, msg in logs):
                self.assertLess(time.time(), deadline, "the explorer sent no goal")
                self.assertIsNone(launch.poll(), "mapping.launch ended before exploring")
                time.sleep(0.1)
            os.kill(pid_of("/mapper"), signal.SIGKILL)
            launch.wait(120)
        finally:
            if launch.poll() is None:
                os.killpg(launch.pid, signal.SIGINT)
                launch.wait(60)
        output.seek(0)
        out = output.read()
        said = [msg for name, level, msg in logs if name == "/explorer"]
        self.assertTrue([m for m in said if "no new map" in m and "the mapper stopped or died" in m], said[-5:])
        self.assertFalse([m for m in said if "exploration finished" in m], said[-5:])
        died = re.search(r"REQUIRED process \[explorer-\d+\] has died!\s*process has died \[pid \d+, exit code (-?\d+)", out)
        self.assertIsNotNone(died, out[-3000:])
        self.assertEqual(died.group(1), "1")
        self.assertNotIn("TF_REPEATED_DATA", out)   # the mapper's map -> odom, sent twice with one stamp
        self.assertFalse(os.path.exists(map_file + ".yaml"), "a map was saved")


if __name__ == "__main__":
    rospy.init_node("test_mapper_killed")
    rostest.rosrun("path_planning", "test_mapper_killed", MapperKilledTest)
