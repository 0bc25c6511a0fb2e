"""Message helpers over :mod:`path_planning.geometry`: quaternion fields ↔ yaw, planar poses of
Pose/Transform messages, point arrays ↔ nav_msgs/Path, and sim time → stamps. The only place these
conversions live."""
from __future__ import annotations

import genpy
import numpy as np
from geometry_msgs.msg import PoseStamped, Quaternion
from nav_msgs.msg import Path

from path_planning.geometry import Pose, quaternion_to_yaw, yaw_to_quaternion


def stamp_of(t: float) -> genpy.Time:
    """The stamp of sim time ``t`` s to the nearest nanosecond. ``Time.from_sec`` truncates, and the
    simulator's k/120 s fall one ns short of the control grid (0.05 s → 49999999 ns): a Rate deadline
    on the grid then missed its /clock and the next tick came twice at one time (dt 0)."""
    return genpy.Time(0, int(round(t * 1e9)))


def yaw_of(q) -> float:
    """Yaw of a geometry_msgs/Quaternion (or anything with x, y, z, w)."""
    return quaternion_to_yaw(q.x, q.y, q.z, q.w)


def set_yaw(q, yaw: float) -> None:
    """Fill the quaternion message ``q`` in place with a rotation by ``yaw`` about z."""
    q.x, q.y, q.z, q.w = yaw_to_quaternion(yaw)


def quaternion_msg(yaw: float) -> Quaternion:
    x, y, z, w = yaw_to_quaternion(yaw)
    return Quaternion(x=x, y=y, z=z, w=w)


def pose2d_of(msg) -> Pose:
    """(x, y, yaw) of a geometry_msgs/Pose or Transform (or of a message holding one: ``pose`` or
    ``transform``, as PoseStamped, TransformStamped, PoseWithCovariance)."""
    for attr in ("pose", "transform"):
        while hasattr(msg, attr):
            msg = getattr(msg, attr)
    p = msg.position if hasattr(msg, "position") else msg.translation
    q = msg.orientation if hasattr(msg, "orientation") else msg.rotation
    return float(p.x), float(p.y), yaw_of(q)


def path_msg(points, frame_id: str, stamp=None) -> Path:
    """A nav_msgs/Path through ``points`` (K, 2), every pose with identity orientation."""
    path = Path()
    path.header.frame_id = frame_id
    if stamp is not None:
        path.header.stamp = stamp
    for x, y in np.asarray(points, dtype=float).reshape(-1, 2):
        ps = PoseStamped()
        ps.header.frame_id = frame_id
        ps.pose.position.x, ps.pose.position.y = float(x), float(y)
        ps.pose.orientation.w = 1.0
        path.poses.append(ps)
    return path


def path_points(msg: Path) -> np.ndarray:
    """The (K, 2) points of a nav_msgs/Path."""
    return np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses], dtype=float).reshape(-1, 2)
