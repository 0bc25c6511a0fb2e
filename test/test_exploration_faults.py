#!/usr/bin/python3
"""rostest: exploration faults (mapping.launch at rtf 0, started by the test for each case).

The mapper dies (SIGKILL) while two robots explore mundo: without a new map the exploration cannot
go on, so the explorer must say so within its ``~map_timeout`` (30 s of sim time), stop, save no
map and exit 1, which ends that launch; it must not report the exploration finished. On the way, no
tf listener may warn TF_REPEATED_DATA (the mapper once sent map -> odom twice with one stamp,
thousands of lines a run). A map that cannot be saved (its folder does not exist) is exit status 1
as well: the map the run was for is lost."""
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

from sim_test_utils import pid_of


def explorer_exit(out: str):
    """The explorer's exit status as its (required) launch reported it, or None."""
    died = re.search(r"REQUIRED process \[explorer-\d+\] has died!\s*process has died \[pid \d+, exit code (-?\d+)", out)
    return None if died is None else int(died.group(1))


class ExplorationFaultsTest(unittest.TestCase):
    def setUp(self):
        self.logs = []
        self.sub = rospy.Subscriber("/rosout", Log, lambda m: self.logs.append((m.name, m.level, m.msg)))
        self.folder = tempfile.mkdtemp()

    def tearDown(self):
        self.sub.unregister()
        shutil.rmtree(self.folder, ignore_errors=True)

    def start(self, *args):
        self.output = open(os.path.join(self.folder, "launch.log"), "w+")   # a pipe would fill and block the nodes
        return subprocess.Popen(["roslaunch", "path_planning", "mapping.launch", "rtf:=0", *args],
                                stdout=self.output, stderr=subprocess.STDOUT, start_new_session=True)

    def finish(self, launch, timeout):
        """Wait for ``launch`` to end (interrupted after ``timeout`` s); its output."""
        try:
            launch.wait(timeout)
        except subprocess.TimeoutExpired:
            pass   # the checks on its output say what is missing
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            launch.wait(60)
        self.output.seek(0)
        return self.output.read()

    def test_a_map_that_cannot_be_saved_is_exit_status_1(self):
        out = self.finish(self.start("max_time:=5", "map_file:=/nonexistent/folder/map"), 150)
        said = [msg for name, _, msg in self.logs if name == "/explorer"]
        # the node's own output (output="screen"): its last /rosout message may not get out before it exits
        self.assertIn("cannot save the map to /nonexistent/folder/map", out, said[-5:])
        self.assertEqual(explorer_exit(out), 1, out[-3000:])

    def test_exploration_ends_unfinished_when_the_mapper_dies(self):
        logs = self.logs
        map_file = os.path.join(self.folder, "map")
        launch = self.start(f"map_file:={map_file}")
        try:
            deadline = time.time() + 150
            while not any(name == "/explorer" and "-> frontier" in msg for name, _, msg in logs):
                self.assertLess(time.time(), deadline, "the explorer sent no goal")
                self.assertIsNone(launch.poll(), "mapping.launch ended before exploring")
                time.sleep(0.1)
            os.kill(pid_of("/mapper"), signal.SIGKILL)
        except BaseException:
            self.finish(launch, 0)
            raise
        out = self.finish(launch, 120)
        said = [msg for name, level, msg in logs if name == "/explorer"]
        self.assertTrue([m for m in said if "no new map" in m and "the mapper stopped or died" in m], said[-5:])
        self.assertFalse([m for m in said if "exploration finished" in m], said[-5:])
        self.assertEqual(explorer_exit(out), 1, out[-3000:])
        self.assertNotIn("TF_REPEATED_DATA", out)   # the mapper's map -> odom, sent twice with one stamp
        self.assertFalse(os.path.exists(map_file + ".yaml"), "a map was saved")

    def test_a_robot_the_mapper_never_relocalizes_is_named_until_the_map_is_saved(self):
        """A mapper told to trust no match and to refuse every relocalization (mapper_params:=, the
        user's file) has the robots lost from their first half metre: it says so every 0.3 m lost with
        the reason; after 1 m lost (return_when_lost:=1) the explorer sends each back to its first
        scan's pose, once, then lets it explore on; saving the map at max_time, it names the lost
        robots (exit 0: the map is there, the warning says what to doubt)."""
        params = os.path.join(self.folder, "mapper.yaml")
        with open(params, "w") as f:
            f.write("trusted_points: 100000\nlost_warning_every: 0.3\nmatcher: {reloc_min_points: 100000}\n")
        map_file = os.path.join(self.folder, "map")
        out = self.finish(self.start("max_time:=40", f"map_file:={map_file}", f"mapper_params:={params}",
                                     "return_when_lost:=1.0"), 240)
        still = [msg for name, _, msg in self.logs if name == "/mapper" and "still lost after" in msg]
        self.assertTrue(still, out[-3000:])
        self.assertIn("refused, the last because", still[-1])
        self.assertIn("usable end points (< 100000)", still[-1])
        self.assertRegex(out, r"the map is saved while the mapper has lost r\d \(\d+\.\d m\)")
        said = [msg for name, _, msg in self.logs if name == "/explorer"]
        back = [m for m in said if "lost by the mapper for" in m and "to relocalize there" in m]
        self.assertTrue(back, said[-10:])
        self.assertLessEqual(len(back), 2, back)   # once per robot and loss: it never relocalizes here
        self.assertTrue([m for m in said if "way back to" in m and "still lost: exploring again" in m], said[-10:])
        self.assertTrue(os.path.exists(map_file + ".yaml"), out[-3000:])
        self.assertNotEqual(explorer_exit(out), 1, out[-3000:])


if __name__ == "__main__":
    rospy.init_node("test_exploration_faults")
    rostest.rosrun("path_planning", "test_exploration_faults", ExplorationFaultsTest)
