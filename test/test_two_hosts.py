#!/usr/bin/python3
"""rostest: two "hosts" on loopback. This launch (ROS_IP=127.0.0.2) runs the simulator and r1's
planner; the test copies the package to a second folder and starts r2's planner from that copy with
ROS_IP=127.0.0.3 and a ROS_HOME of its own (`fleet FLEET sim:=false planners:=r2`, as on a robot's
own computer). r2 finds its peers through the master alone, and both robots arrive."""
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
import xmlrpc.client

import rosgraph
import rospkg
import rospy
import rostest
from std_msgs.msg import String

PACKAGE_PARTS = ("package.xml", "CMakeLists.txt", "src", "scripts", "launch", "params", "worlds", "urdf", "maps", "rviz")


def node_host_and_cmdline(name):
    uri = rosgraph.Master("/test_two_hosts").lookupNode(name)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/test_two_hosts")
    with open(f"/proc/{pid}/cmdline") as f:
        return uri, f.read().replace("\0", " ")


class TwoHostsTest(unittest.TestCase):
    def setUp(self):
        self.results = {}
        for r in ("r1", "r2"):
            rospy.Subscriber(f"/{r}/planner/result", String, self._on_result, callback_args=r)
        self.tmp = tempfile.mkdtemp(prefix="host2-")
        src = rospkg.RosPack().get_path("path_planning")
        self.copy = os.path.join(self.tmp, "ws", "path_planning")
        os.makedirs(self.copy)
        for part in PACKAGE_PARTS:
            (shutil.copytree if os.path.isdir(os.path.join(src, part)) else shutil.copy2)(
                os.path.join(src, part), os.path.join(self.copy, part))
        def without_first_copy(var):   # the first copy's source folder and catkin workspace are not on host 2
            return [p for p in os.environ.get(var, "").split(os.pathsep)
                    if p and not (p == src or p.startswith(os.path.join(src, "build")) or p.startswith(os.path.join(src, "src")))]

        env = dict(os.environ, ROS_IP="127.0.0.3", ROS_HOME=os.path.join(self.tmp, "ros_home"),
                   ROS_PACKAGE_PATH=os.pathsep.join([os.path.join(self.tmp, "ws")] + without_first_copy("ROS_PACKAGE_PATH")),
                   CMAKE_PREFIX_PATH=os.pathsep.join(without_first_copy("CMAKE_PREFIX_PATH")),
                   PYTHONPATH=os.pathsep.join([os.path.join(self.copy, "src")] + without_first_copy("PYTHONPATH")))
        env.pop("ROS_HOSTNAME", None)
        env.pop("ROS_LOG_DIR", None)   # the first host's log folder (make test sets one) is not on host 2
        self.log = open(os.path.join(self.tmp, "host2.log"), "w")
        self.host2 = subprocess.Popen(
            ["rosrun", "path_planning", "fleet", os.path.join(self.copy, "params", "fleet.yaml"), "sim:=false",
             "planners:=r2", f"results_dir:={os.path.join(self.tmp, 'results')}", "run_id:=rostest-two-hosts"],
            env=env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def tearDown(self):
        if self.host2.poll() is None:
            os.killpg(self.host2.pid, signal.SIGINT)
            try:
                self.host2.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.host2.pid, signal.SIGKILL)
        self.log.close()
        shutil.rmtree(self.tmp, ignore_errors=True)

    def _on_result(self, msg, robot):
        data = json.loads(msg.data)
        if data.get("final"):
            self.results[robot] = data

    def test_r2_planner_on_the_second_host_arrives(self):
        deadline = time.time() + 300.0
        while time.time() < deadline and rospy.Time.now().to_sec() < 300.0 and self.host2.poll() is None and \
                not all(self.results.get(r, {}).get("arrived") for r in ("r1", "r2")):
            time.sleep(0.5)
        with open(self.log.name) as f:
            log = f.read()
        self.assertIsNone(self.host2.poll(), f"the second host's launch ended early:\n{log[-3000:]}")
        for r in ("r1", "r2"):
            self.assertTrue(self.results.get(r, {}).get("arrived"), f"{r}: {self.results.get(r)}\n{log[-3000:]}")
            self.assertEqual(self.results[r]["contacts"], 0, f"{r}: {self.results[r]}")
        uri1, _ = node_host_and_cmdline("/r1/planner")
        uri2, cmd2 = node_host_and_cmdline("/r2/planner")
        self.assertIn("//127.0.0.2:", uri1)
        self.assertIn("//127.0.0.3:", uri2)
        self.assertIn(self.copy, cmd2, "r2's planner does not run from the second copy")
        self.assertTrue(os.path.isdir(os.path.join(self.tmp, "ros_home", "log")), "no logs in the second ROS_HOME")


if __name__ == "__main__":
    rospy.init_node("test_two_hosts")
    rostest.rosrun("path_planning", "test_two_hosts", TwoHostsTest)
