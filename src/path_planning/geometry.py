"""Small planar geometry shared by the package: angle wrapping, yaw ↔ quaternion, planar pose
composition and inverse (poses are (x, y, yaw), m and rad), and point-to-polyline distances. ROS-free;
``ros/conversions.py`` wraps these for messages.
"""
from __future__ import annotations

import math
from typing import Sequence, Tuple

import numpy as np

Pose = Tuple[float, float, float]


def wrap_angle(a: float) -> float:
    """``a`` wrapped to (-π, π]."""
    return math.atan2(math.sin(a), math.cos(a))


def yaw_to_quaternion(yaw: float) -> Tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def quaternion_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """The rotation about z of the quaternion (x, y, z, w) (its yaw, ZYX convention)."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def compose(a: Sequence[float], b: Sequence[float]) -> Pose:
    """a ⊕ b: the pose ``b`` (given in ``a``'s frame) in the frame ``a`` is given in."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap_angle(a[2] + b[2]))


def inverse(a: Sequence[float]) -> Pose:
    """⊖a, so that compose(a, inverse(a)) is the identity."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], wrap_angle(-a[2]))


def _on_segments(points, poly):
    """x, y of the closest point of every segment of ``poly`` to each of ``points``, and its distance,
    each (N, K-1). Coordinates apart, with no np.clip, einsum, norm or stack: each control step calls
    this for every peer, on a few points, where numpy's per-call cost is all there is."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    poly = np.asarray(poly, dtype=float).reshape(-1, 2)
    ax, ay = poly[:-1, 0], poly[:-1, 1]
    bx, by = poly[1:, 0] - ax, poly[1:, 1] - ay
    denom = np.maximum(bx * bx + by * by, 1e-12)
    px, py = pts[:, 0:1], pts[:, 1:2]
    t = np.minimum(np.maximum(((px - ax) * bx + (py - ay) * by) / denom, 0.0), 1.0)
    cx, cy = ax + t * bx, ay + t * by
    return cx, cy, np.hypot(px - cx, py - cy)


def nearest_on_polyline(point, poly) -> Tuple[int, float, float]:
    """(i, x, y): the point of the polyline ``poly`` (K ≥ 2 points) closest to ``point``, on its
    segment i (the first of equally close ones)."""
    cx, cy, dist = _on_segments(point, poly)
    i = int(dist[0].argmin())
    return i, float(cx[0, i]), float(cy[0, i])


def point_to_polyline(points, poly) -> np.ndarray:
    """Distance from each of ``points`` (N, 2) to the polyline ``poly`` (K ≥ 1 points), shape (N,)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    poly = np.asarray(poly, dtype=float).reshape(-1, 2)
    if len(poly) == 1:
        return np.linalg.norm(pts - poly[0], axis=1)
    return _on_segments(pts, poly)[2].min(axis=1)
