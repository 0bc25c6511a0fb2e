"""Marker conversions: the world's obstacles and virtual obstacles as ``visualization_msgs`` markers.

Walls are white CUBEs and virtual obstacles yellow CUBEs, as the thesis drew them in Rviz (one
CUBE each: a CUBE_LIST cannot rotate its cubes one by one, and rotated walls exist). Round
footprints (cylinders, spheres) are white CYLINDERs, other footprints (meshes, tilted elements) a
white LINE_STRIP outline per ring, all in the walls' namespace. What the markers show is what the
planners avoid: the footprints in the robot's height band.
"""
from __future__ import annotations

from typing import Iterable, List, Tuple

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from path_planning.ros.conversions import quaternion_msg
from path_planning.world import Box, Circle, Polygon, World

WHITE = (1.0, 1.0, 1.0, 1.0)
YELLOW = (1.0, 0.85, 0.0, 1.0)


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
    m.pose.orientation = quaternion_msg(box.yaw)
    m.scale.x, m.scale.y, m.scale.z = box.size_x, box.size_y, height
    m.color = color(rgba)
    return m


def circle_marker(c: Circle, marker_id: int, ns: str, rgba, frame_id: str = "map", height: float = 0.5) -> Marker:
    """One CYLINDER for a round footprint, standing on the ground."""
    m = Marker(type=Marker.CYLINDER, action=Marker.ADD, ns=ns, id=marker_id)
    m.header.frame_id = frame_id
    m.pose.position = Point(c.cx, c.cy, height / 2.0)
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = 2.0 * c.radius
    m.scale.z = height
    m.color = color(rgba)
    return m


def outline_markers(p: Polygon, first_id: int, ns: str, rgba, frame_id: str = "map", z: float = 0.25,
                    width: float = 0.05) -> List[Marker]:
    """A closed LINE_STRIP per ring (outer and holes) of a polygon footprint."""
    out = []
    for k, ring in enumerate(p.rings()):
        m = Marker(type=Marker.LINE_STRIP, action=Marker.ADD, ns=ns, id=first_id + k)
        m.header.frame_id = frame_id
        m.pose.orientation.w = 1.0
        m.scale.x = width
        m.color = color(rgba)
        m.points = [Point(float(x), float(y), z) for x, y in list(ring) + [ring[0]]]
        out.append(m)
    return out


def world_markers(world: World, frame_id: str = "map", prefix: str = "") -> List[Marker]:
    """Walls and other footprints (ns ``<prefix>walls``, white) and virtual obstacles (ns
    ``<prefix>obstacles``, yellow)."""
    out: List[Marker] = []
    for i, b in enumerate(world.walls):
        out.append(box_marker(b, i, prefix + "walls", WHITE, frame_id))
    for c in world.circles:
        out.append(circle_marker(c, len(out), prefix + "walls", WHITE, frame_id))
    for p in world.polygons:
        out.extend(outline_markers(p, len(out), prefix + "walls", WHITE, frame_id))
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


# --- plans: samples, tree/roadmap, start/goal, path ------------------------------------------------

# Colours of Figure 3.1 and the thesis's code: r1's nodes and path red, r2's nodes green, path black.
ROBOT_STYLE = {
    "r1": {"nodes": (1.0, 0.0, 0.0, 1.0), "path": (1.0, 0.0, 0.0, 1.0)},
    "r2": {"nodes": (0.0, 0.8, 0.0, 1.0), "path": (0.0, 0.0, 0.0, 1.0)},
}
OTHER_STYLE = {"nodes": (0.2, 0.4, 1.0, 1.0), "path": (0.1, 0.1, 0.6, 1.0)}
EDGE_COLOR = (0.55, 0.55, 0.55, 1.0)
START_COLOR = (0.0, 1.0, 0.0, 1.0)
GOAL_COLOR = (1.0, 0.0, 0.0, 1.0)


def robot_style(robot: str) -> dict:
    return ROBOT_STYLE.get(robot, OTHER_STYLE)


def set_robot_colour(robot: str, rgb) -> None:
    """The fleet file's colour for ``robot``'s path (and its samples, unless it is r1/r2 of the thesis)."""
    style = dict(robot_style(robot))
    style["path"] = (*map(float, rgb), 1.0)
    if robot not in ROBOT_STYLE:
        style["nodes"] = style["path"]
    ROBOT_STYLE[robot] = style


def _points(xy) -> List[Point]:
    return [Point(float(x), float(y), 0.02) for x, y in xy]


def _list_marker(kind: int, ns: str, marker_id: int, rgba, frame_id: str, scale: float, z: float = 0.0) -> Marker:
    m = Marker(type=kind, action=Marker.ADD, ns=ns, id=marker_id)
    m.header.frame_id = frame_id
    m.pose.orientation.w = 1.0
    m.pose.position.z = z
    m.scale.x = m.scale.y = m.scale.z = scale
    m.color = color(rgba)
    return m


def tree_markers(robot: str, nodes, edges, frame_id: str = "map") -> List[Marker]:
    """Sampled nodes (one SPHERE_LIST) and tree/roadmap edges (one LINE_LIST)."""
    style = robot_style(robot)
    m_nodes = _list_marker(Marker.SPHERE_LIST, f"{robot}/nodes", 0, style["nodes"], frame_id, 0.06)
    m_nodes.points = _points(nodes)
    m_edges = _list_marker(Marker.LINE_LIST, f"{robot}/edges", 0, EDGE_COLOR, frame_id, 0.015)
    pts = []
    for a, b in edges:
        pts.append(Point(float(nodes[a][0]), float(nodes[a][1]), 0.01))
        pts.append(Point(float(nodes[b][0]), float(nodes[b][1]), 0.01))
    m_edges.points = pts
    return [m_nodes, m_edges]


def endpoint_markers(robot: str, start, goal, frame_id: str = "map") -> List[Marker]:
    """Start (green) and goal (red) squares as POINTS, as the thesis drew them."""
    out = []
    for name, xy, rgba in (("start", start, START_COLOR), ("goal", goal, GOAL_COLOR)):
        m = _list_marker(Marker.POINTS, f"{robot}/{name}", 0, rgba, frame_id, 0.2)
        m.points = _points([xy])
        out.append(m)
    return out


def path_marker(robot: str, path, frame_id: str = "map") -> Marker:
    """The chosen path as one LINE_STRIP (red for r1, black for r2)."""
    m = _list_marker(Marker.LINE_STRIP, f"{robot}/path", 0, robot_style(robot)["path"], frame_id, 0.05)
    m.points = [Point(float(x), float(y), 0.05) for x, y in path]
    return m
