#!/usr/bin/python3
"""A stand-in for a real TurtleBot3 Burger, for the real-robot rostest: it publishes only what the
robot's drivers publish (``odom``, ``scan``, ``joint_states``, tf ``odom → base_footprint``, all
under the robot's name, on wall time) and obeys ``cmd_vel``. No /clock, no ground truth, no /sim
topics; odometry starts at zero where the robot stands, as on a robot that was just switched on.
The scan is cast against the world's walls (sphere tracing on the exact box distance)."""
import math
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState, LaserScan

from path_planning.collision import BoxChecker
from path_planning.world import load_world


def main():
    rospy.init_node("turtlebot3_standin")
    robot = rospy.get_param("~robot", "r1")
    x0, y0, yaw0 = (float(rospy.get_param(f"~{k}", 0.0)) for k in ("x", "y", "yaw"))
    world = load_world(rospy.get_param("~world"))
    dist = BoxChecker(world, 0.0, bounds=(-1e9, 1e9, -1e9, 1e9), lattice=None).distance
    lock = threading.Lock()
    cmd = [0.0, 0.0]
    pose = [0.0, 0.0, 0.0]          # in odom

    def on_cmd(msg):
        with lock:
            cmd[:] = [max(-0.22, min(0.22, msg.linear.x)), max(-2.84, min(2.84, msg.angular.z))]

    rospy.Subscriber(f"/{robot}/cmd_vel", Twist, on_cmd, queue_size=1)
    odom_pub = rospy.Publisher(f"/{robot}/odom", Odometry, queue_size=5)
    scan_pub = rospy.Publisher(f"/{robot}/scan", LaserScan, queue_size=2)
    joints_pub = rospy.Publisher(f"/{robot}/joint_states", JointState, queue_size=5)
    tfb = tf2_ros.TransformBroadcaster()
    angles = np.arange(360) * (2 * math.pi / 360)
    rate, k, last = rospy.Rate(30.0), 0, rospy.get_time()
    while not rospy.is_shutdown():
        now = rospy.get_time()
        dt, last = now - last, now
        with lock:
            v, w = cmd
        pose[0] += v * math.cos(pose[2]) * dt
        pose[1] += v * math.sin(pose[2]) * dt
        pose[2] += w * dt
        stamp = rospy.Time.now()
        q = (math.sin(pose[2] / 2), math.cos(pose[2] / 2))
        o = Odometry()
        o.header.stamp, o.header.frame_id, o.child_frame_id = stamp, f"{robot}/odom", f"{robot}/base_footprint"
        o.pose.pose.position.x, o.pose.pose.position.y = pose[0], pose[1]
        o.pose.pose.orientation.z, o.pose.pose.orientation.w = q
        o.twist.twist.linear.x, o.twist.twist.angular.z = v, w
        odom_pub.publish(o)
        t = TransformStamped()
        t.header = o.header
        t.child_frame_id = o.child_frame_id
        t.transform.translation.x, t.transform.translation.y = pose[0], pose[1]
        t.transform.rotation.z, t.transform.rotation.w = q
        tfb.sendTransform(t)
        js = JointState()
        js.header.stamp, js.name, js.position = stamp, ["wheel_left_joint", "wheel_right_joint"], [0.0, 0.0]
        joints_pub.publish(js)
        if k % 6 == 0:   # 5 Hz, as the LDS-01
            c, s = math.cos(yaw0), math.sin(yaw0)
            wx, wy = x0 + c * pose[0] - s * pose[1], y0 + s * pose[0] + c * pose[1]
            a = yaw0 + pose[2] + angles
            r = np.full(angles.shape, 0.12)
            for _ in range(40):     # sphere tracing: step by the distance to the nearest wall
                d = dist(np.column_stack([wx + r * np.cos(a), wy + r * np.sin(a)]))
                r = np.where((d > 1e-3) & (r < 3.5), r + d, r)
            scan = LaserScan()
            scan.header.stamp, scan.header.frame_id = stamp, f"{robot}/base_scan"
            scan.angle_min, scan.angle_increment = 0.0, 2 * math.pi / 360
            scan.angle_max = scan.angle_increment * 359
            scan.range_min, scan.range_max, scan.scan_time = 0.12, 3.5, 0.2
            scan.ranges = np.where(r < 3.5, r, np.inf).tolist()
            scan_pub.publish(scan)
        k += 1
        rate.sleep()


if __name__ == "__main__":
    main()
