"""LatestTree: the planner's latest poses without tf2 lookups, checked against tf2's own answer."""
import math

import pytest

from path_planning.geometry import compose
from path_planning.latest_tree import LatestTree


def close(a, b, tol=1e-9):
    return all(abs(x - y) < tol for x, y in zip(a[:2], b[:2])) and abs(math.remainder(a[2] - b[2], 2 * math.pi)) < tol


def test_chain_composes_and_reports_oldest_stamp():
    t = LatestTree()
    t.set("map", "r1/odom", 5.0, (1.0, 2.0, math.pi / 2))
    t.set("r1/odom", "r1/base_footprint", 7.0, (0.5, 0.0, 0.1))
    t.set("r1/base_footprint", "r1/base_scan", None, (-0.03, 0.0, 0.0))
    pose, stamp = t.pose("map", "r1/base_footprint")
    assert close(pose, (1.0, 2.5, math.pi / 2 + 0.1)) and stamp == 5.0
    pose, stamp = t.pose("map", "r1/base_scan")
    assert close(pose, compose((1.0, 2.5, math.pi / 2 + 0.1), (-0.03, 0.0, 0.0))) and stamp == 5.0
    assert t.pose("map", "map") == ((0.0, 0.0, 0.0), None)
    assert t.stamp("r1/base_footprint") == 7.0 and t.stamp("r1/base_scan") is None


def test_unknown_other_tree_and_loops_give_none():
    t = LatestTree()
    assert t.pose("map", "r1/base_footprint") is None
    t.set("r1/odom", "r1/base_footprint", 1.0, (0.0, 0.0, 0.0))
    assert t.pose("map", "r1/base_footprint") is None   # odom has no parent: another tree
    t.set("r1/base_footprint", "r1/odom", 1.0, (0.0, 0.0, 0.0))
    assert t.pose("map", "r1/base_footprint") is None   # a loop ends, it does not spin


def test_older_stamps_ignored_newer_replace_and_reparent():
    t = LatestTree()
    t.set("/map", "/r1/odom", 2.0, (1.0, 0.0, 0.0))
    t.set("map", "r1/odom", 1.0, (9.0, 0.0, 0.0))     # late message: ignored
    assert t.pose("map", "r1/odom") == ((1.0, 0.0, 0.0), 2.0)
    t.set("world", "r1/odom", 3.0, (2.0, 0.0, 0.0))   # a new parent wins
    assert t.pose("map", "r1/odom") is None and t.pose("world", "r1/odom")[0] == (2.0, 0.0, 0.0)


def test_clear_keeps_static_links():
    t = LatestTree()
    t.set("map", "r1/odom", 4.0, (1.0, 0.0, 0.0))
    t.set("r1/base_footprint", "r1/base_scan", None, (0.1, 0.0, 0.0))
    t.clear()
    assert t.stamp("r1/odom") is None and t.pose("map", "r1/odom") is None
    assert t.pose("r1/base_footprint", "r1/base_scan")[0] == (0.1, 0.0, 0.0)
    t.clear(keep_static=False)
    assert t.pose("r1/base_footprint", "r1/base_scan") is None


def test_agrees_with_tf2_when_links_come_together():
    tf2_py = pytest.importorskip("tf2_py")
    rospy = pytest.importorskip("rospy")
    from geometry_msgs.msg import TransformStamped

    from path_planning.geometry import quaternion_to_yaw, yaw_to_quaternion
    buf, tree = tf2_py.BufferCore(rospy.Duration(10.0)), LatestTree()
    links = [("map", "r1/odom"), ("r1/odom", "r1/base_footprint")]
    for k in range(30):
        t = 10.0 + k / 30.0
        for i, (parent, child) in enumerate(links):
            pose = (0.1 * k + i, -0.05 * k, 0.03 * k * (i + 1))
            m = TransformStamped()
            m.header.frame_id, m.child_frame_id, m.header.stamp = parent, child, rospy.Time.from_sec(t)
            m.transform.translation.x, m.transform.translation.y = pose[:2]
            (m.transform.rotation.x, m.transform.rotation.y, m.transform.rotation.z,
             m.transform.rotation.w) = yaw_to_quaternion(pose[2])
            buf.set_transform(m, "test")
            tree.set(parent, child, t, pose)
    ref = buf.lookup_transform_core("map", "r1/base_footprint", rospy.Time(0))
    r = ref.transform
    want = (r.translation.x, r.translation.y, quaternion_to_yaw(r.rotation.x, r.rotation.y, r.rotation.z, r.rotation.w))
    pose, stamp = tree.pose("map", "r1/base_footprint")
    assert close(pose, want, 1e-6) and stamp == pytest.approx(ref.header.stamp.to_sec())
