"""Small geometry (core) and its message helpers: round trips and known values."""
import math

import numpy as np
import pytest

from path_planning.geometry import (compose, inverse, nearest_on_polyline, point_to_polyline, quaternion_to_yaw,
                                    wrap_angle, yaw_to_quaternion)

YAWS = np.linspace(-3 * math.pi, 3 * math.pi, 37)


def test_wrap_angle_lands_in_minus_pi_pi():
    for a in YAWS:
        w = wrap_angle(a)
        assert -math.pi <= w <= math.pi and math.isclose(math.cos(w), math.cos(a), abs_tol=1e-12)
        assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-12)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)


def test_yaw_quaternion_round_trip():
    for a in YAWS:
        q = yaw_to_quaternion(a)
        assert math.isclose(sum(c * c for c in q), 1.0) and q[:2] == (0.0, 0.0)
        assert quaternion_to_yaw(*q) == pytest.approx(wrap_angle(a), abs=1e-12)
    # a roll/pitch-free quaternion from elsewhere: 90° about z
    assert quaternion_to_yaw(0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)) == pytest.approx(math.pi / 2)


def test_compose_inverse_round_trip():
    rng = np.random.default_rng(4)
    for _ in range(50):
        a, b = rng.uniform(-5, 5, 3), rng.uniform(-5, 5, 3)
        assert np.allclose(compose(compose(a, b), inverse(b)), (*a[:2], wrap_angle(a[2])))
        assert np.allclose(compose(a, inverse(a)), (0, 0, 0), atol=1e-12)
    assert np.allclose(compose((1, 2, math.pi / 2), (1, 0, 0)), (1, 3, math.pi / 2))


def test_point_to_polyline():
    poly = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]])
    pts = np.array([[2.0, 1.0], [5.0, 1.5], [-3.0, -4.0], [4.0, 3.0]])
    assert np.allclose(point_to_polyline(pts, poly), [1.0, 1.0, 5.0, 0.0])
    assert np.allclose(point_to_polyline(pts[:1], poly[:1]), [math.sqrt(5)])
    assert nearest_on_polyline(pts[1], poly) == (1, 4.0, 1.5)
    assert nearest_on_polyline(pts[0], poly) == (0, 2.0, 0.0)
    assert nearest_on_polyline([4.0, 0.0], poly)[0] == 0   # a shared vertex: the first segment


def test_message_round_trips():
    conv = pytest.importorskip("path_planning.ros.conversions")
    from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
    for a in YAWS:
        q = conv.quaternion_msg(a)
        assert conv.yaw_of(q) == pytest.approx(wrap_angle(a), abs=1e-12)
        t = TransformStamped()
        t.transform.translation.x, t.transform.translation.y = 1.5, -2.0
        conv.set_yaw(t.transform.rotation, a)
        assert conv.pose2d_of(t) == pytest.approx((1.5, -2.0, wrap_angle(a)), abs=1e-12)
    p = PoseWithCovarianceStamped()
    p.pose.pose.position.x = 3.0
    p.pose.pose.orientation = conv.quaternion_msg(0.5)
    assert conv.pose2d_of(p) == pytest.approx((3.0, 0.0, 0.5))
    pts = np.array([[0.0, 1.0], [2.5, -3.25], [4.0, 4.0]])
    msg = conv.path_msg(pts, "map")
    assert msg.header.frame_id == "map" and all(ps.header.frame_id == "map" for ps in msg.poses)
    assert np.array_equal(conv.path_points(msg), pts)
    assert conv.path_points(conv.path_msg([], "map")).shape == (0, 2)
