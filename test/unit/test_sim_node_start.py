"""The simulator node's test of whether a mapper hears a robot's first scan (``SimNode._mapper_listens``,
used by lockstep.MapperStart): the node that reports on the robot's scans must be among the
connections of both the scan's publisher and /tf's, as rospy lists them after the handshake."""
import pkgutil
import threading
from types import SimpleNamespace

import pytest

import path_planning

pytest.importorskip("rospy")
# conftest puts src/ first: the services catkin generated live in the devel space's path_planning
path_planning.__path__ = pkgutil.extend_path(path_planning.__path__, "path_planning")
sim_node = pytest.importorskip("path_planning.ros.sim_node")
from std_msgs.msg import Header  # noqa: E402

from path_planning.sim.lockstep import MapperLockstep  # noqa: E402

SimNode = sim_node.SimNode


def _pub(*callers):
    return SimpleNamespace(impl=SimpleNamespace(connections=[SimpleNamespace(endpoint_id=c) for c in callers]))


def _node(reporters: int, scan_to=(), tf_to=()):
    """What _mapper_listens and _on_scan_mapped read of the node, for one robot r1."""
    return SimpleNamespace(_mapped_subs={"r1": SimpleNamespace(get_num_connections=lambda: reporters)},
                           _mapper_ids={}, io={"r1": SimpleNamespace(scan_pub=_pub(*scan_to))}, tf_pub=_pub(*tf_to),
                           _lock=threading.Condition(), mapper_lock=MapperLockstep(["r1"], period=0.2))


def _report(node, caller="/mapper"):
    msg = Header()
    msg._connection_header = {"callerid": caller}
    SimNode._on_scan_mapped(node, msg, "r1")


def test_a_robot_nobody_maps_is_heard():
    assert SimNode._mapper_listens(_node(reporters=0), "r1")


def test_the_mapper_must_have_reported_and_be_connected_to_the_scans_and_tf():
    node = _node(reporters=1, scan_to=["/rviz", "/mapper"], tf_to=["/rviz"])
    assert not SimNode._mapper_listens(node, "r1")          # connected to its reports, not reported yet
    _report(node)
    assert node._mapper_ids == {"r1": "/mapper"}
    assert not SimNode._mapper_listens(node, "r1")          # /tf's publisher has not added it yet
    node.tf_pub.impl.connections.append(SimpleNamespace(endpoint_id="/mapper"))
    assert SimNode._mapper_listens(node, "r1")
    node.io["r1"].scan_pub.impl.connections.pop()           # the scan's publisher lost it
    assert not SimNode._mapper_listens(node, "r1")


def test_the_first_reporter_is_the_one_waited_for():
    node = _node(reporters=2, scan_to=["/other"], tf_to=["/other"])
    _report(node, "/mapper")
    _report(node, "/other")
    assert node._mapper_ids == {"r1": "/mapper"} and not SimNode._mapper_listens(node, "r1")
