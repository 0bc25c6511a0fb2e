"""Marker conversions: the world's walls and virtual obstacles as ``visualization_msgs`` markers.

Walls are white CUBEs and virtual obstacles yellow CUBEs, as the thesis drew them in Rviz (one
CUBE each: a CUBE_LIST cannot rotate its cubes one by one, and rotated walls exist).
"""
from __future__ import annotations

import math
from typing import Iterable, List, Tuple

from geometry_msgs.msg import Point, Quaternion
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from path_planning.world import Box, World

WHITE = (1.0, 1.0, 1.0, 1.0)
YELLOW = (1.0, 0.85, 0.0, 1.0)


def yaw_quaternion(yaw: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def color(rgba: Tuple[float, float, float, float]) -> ColorRGBA:
    return ColorRGBA(*rgba)


def delete_all(frame_id: str = "map") -> Marker:
    """A DELETEALL marker; put it first in the same array to clear a display without flicker."""
    m = Marker(action=Marker.DELETEALL)
    m.header.frame_id = frame_id
    return m


def box_marker(box: Box, marker_id: int, ns: str, rgba, frame_id: str = "map", height: float = 0.5) -> Marker:
    """One CUBE for a box obstacle, standing on the ground (stamp 0: drawn with the latest tf)."""
    m = Marker(type=Marker.CUBE, action=Marker.ADD, ns=ns, id=marker_id)
    m.header.frame_id = frame_id
    m.pose.position = Point(box.cx, box.cy, height / 2.0)
    m.pose.orientation = yaw_quaternion(box.yaw)
    m.scale.x, m.scale.y, m.scale.z = box.size_x, box.size_y, height
    m.color = color(rgba)
    return m


def world_markers(world: World, frame_id: str = "map", prefix: str = "") -> List[Marker]:
    """Walls (ns ``<prefix>walls``, white) and virtual obstacles (ns ``<prefix>obstacles``, yellow)."""
    out: List[Marker] = []
    for i, b in enumerate(world.walls):
        out.append(box_marker(b, i, prefix + "walls", WHITE, frame_id))
    for i, b in enumerate(world.virtual):
        out.append(box_marker(b, i, prefix + "obstacles", YELLOW, frame_id))
    return out


def marker_array(markers: Iterable[Marker], frame_id: str = "map", clear: bool = True) -> MarkerArray:
    """A MarkerArray, with a DELETEALL first when ``clear``."""
    arr = MarkerArray()
    if clear:
        arr.markers.append(delete_all(frame_id))
    arr.markers.extend(markers)
    return arr
