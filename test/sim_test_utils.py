"""Helpers shared by the rostest nodes: sim-time waits that never rospy.sleep before /clock
(ROS_NOTES §4), a wall-time wait for a condition, a node's process id, latest-message caches and a
cmd_vel driver."""
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from path_planning.ros.conversions import pose2d_of


def wait_until(cond, timeout: float, what: str, poll: float = 0.05) -> None:
    """Poll ``cond`` for ``timeout`` s of wall time; AssertionError naming ``what`` if it stays false."""
    deadline = time.time() + timeout
    while time.time() < deadline and not cond():
        time.sleep(poll)
    if not cond():
        raise AssertionError(f"timed out waiting for {what}")


def pid_of(node: str) -> int:
    """The process id of a running node (its XML-RPC getPid), asked as this test node."""
    me = rospy.get_name()
    uri = rosgraph.Master(me).lookupNode(node)
    return xmlrpc.client.ServerProxy(uri).getPid(me)[2]


def wait_for_clock(timeout=30.0):
    """Poll on wall time until sim time is running."""
    deadline = time.time() + timeout
    while rospy.Time.now().is_zero():
        if time.time() > deadline:
            raise AssertionError(f"no /clock within {timeout} s")
        time.sleep(0.01)


def sim_sleep(duration, wall_timeout=60.0):
    """Wait ``duration`` s of sim time, polling on wall time."""
    end = rospy.get_time() + duration
    deadline = time.time() + wall_timeout
    while rospy.get_time() < end:
        if time.time() > deadline:
            raise AssertionError("sim time stopped advancing")
        time.sleep(0.002)


class Latest:
    """The latest message of a topic."""

    def __init__(self, topic, typ):
        self.msg = None
        self.count = 0
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, typ, self._cb, queue_size=1)

    def _cb(self, msg):
        with self._lock:
            self.msg = msg
            self.count += 1

    def wait(self, timeout=30.0):
        deadline = time.time() + timeout
        while self.msg is None:
            if time.time() > deadline:
                raise AssertionError(f"no message on {self.sub.resolved_name} within {timeout} s")
            time.sleep(0.01)
        return self.msg


def xy_yaw(odom: Odometry):
    return pose2d_of(odom)


class Driver:
    """Publishes a (v, w) command every ``period`` s of sim time for a while, then zero."""

    def __init__(self, robot, period=0.05):
        self.pub = rospy.Publisher(f"/{robot}/cmd_vel", Twist, queue_size=1)
        self.period = period
        deadline = time.time() + 10
        while self.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.01)

    def send(self, v, w):
        t = Twist()
        t.linear.x, t.angular.z = v, w
        self.pub.publish(t)

    def drive(self, v, w, duration):
        end = rospy.get_time() + duration
        while True:
            now = rospy.get_time()
            if now >= end:
                break
            self.send(v, w)
            sim_sleep(min(self.period, end - now))
        self.send(0.0, 0.0)
