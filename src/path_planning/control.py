"""Path following with the thesis's point-offset kinematic controller (eq. 1.1-1.4).

The controlled point is P = (x + l cos(theta), y + l sin(theta)), a distance ``l`` ahead of the
wheel axis. Its kinematics (eq. 1.4) are invertible for l > 0, so a desired point P_d with velocity
dP_d is tracked by

    [u, w]^T = J(theta)^-1 (dP_d + k (P_d - P)),   J = [[cos, -l sin], [sin, l cos]]

saturated to the Burger's limits (0.22 m/s, 2.84 rad/s), the wheel speeds' limits.

P_d is a carrot that moves along the path at the reference speed, ``l`` ahead (in arc length) of
where the wheel axis should be, so the robot's centre, not P, follows the path and stops on the
goal. The carrot waits while P lags more than ``waypoint_tolerance`` behind it (the thesis's "next
waypoint at 0.1 m", in continuous form): at a corner the robot turns before it moves on. Near the
end the carrot brakes at ``decel`` (down to ``FINAL_SPEED``), so that the robot reaches the goal
slowly instead of at full speed and does not overrun it once it is told to stop.

The thesis used l = 0.5 m. That is long for a 0.14 m robot: at a corner the wheel axis cuts the
corner by up to l, into the 0.3 m clearance. ``params/controller.yaml`` therefore defaults to
l = 0.1 m (see ``bench``-style figures in test_control.py: the centre then stays within a few cm
of the path). ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import ParamError
from path_planning.geometry import point_to_polyline, wrap_angle
V_MAX = 0.22   # m/s, TurtleBot3 Burger (thesis Table 1.1)
W_MAX = 2.84   # rad/s
FINAL_SPEED = 0.03   # m/s: the carrot's speed floor as it brakes to the goal (it must get there)


@dataclass(frozen=True)
class ControllerParams:
    """Gains and limits of the point-offset controller; defaults in params/controller.yaml."""

    offset_l: float = 0.1            # m, thesis 0.5 (see module docstring)
    kp: float = 0.5                  # 1/s, thesis 0.5
    v_max: float = V_MAX             # m/s
    w_max: float = W_MAX             # rad/s
    v_ref: float = 0.2               # m/s, carrot speed along the path
    waypoint_tolerance: float = 0.1  # m, the carrot waits while P lags this far behind it
    goal_tolerance: float = 0.05     # m, arrived when the wheel axis is this close to the goal
    decel: float = 0.25              # m/s^2, the carrot's braking to the goal
    turn_in_place: float = 1.2       # rad, heading error beyond which the robot turns on the spot
    rate: float = 20.0               # Hz, control rate (sim time)

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParamError(f"controller param {f.name}={v!r} must be a positive number")
        if self.v_ref > self.v_max:
            raise ParamError(f"controller param v_ref={self.v_ref} must not exceed v_max={self.v_max}")

    @classmethod
    def from_dict(cls, d: dict) -> "ControllerParams":
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParamError(f"unknown controller params {unknown}; known: {sorted(known)}")
        return cls(**{k: float(v) for k, v in d.items()})


def saturate(u: float, w: float, v_max: float, w_max: float) -> Tuple[float, float]:
    """Scale (u, w) down together so that both respect their limits (keeps the curvature)."""
    s = max(abs(u) / v_max, abs(w) / w_max, 1.0)
    return u / s, w / s


class Polyline:
    """A path as a polyline with arc-length lookup."""

    def __init__(self, points: Sequence[Sequence[float]]):
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) == 0:
            raise ValueError("a path needs at least one point")
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-9
        self.points = pts[keep]
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = float(self.cum[-1])

    def at(self, s: float) -> Tuple[np.ndarray, np.ndarray]:
        """(point, unit tangent) at arc length s; beyond the end the last segment is extended."""
        p = self.points
        if len(p) == 1:
            return p[0].copy(), np.zeros(2)
        i = min(max(int(np.searchsorted(self.cum, s, side="right")) - 1, 0), len(p) - 2)
        d = p[i + 1] - p[i]
        t = d / np.linalg.norm(d)
        return p[i] + t * (s - self.cum[i]), t


@dataclass
class Command:
    u: float
    w: float
    done: bool


class PathFollower:
    """Follows one path with the point-offset controller; call ``step(pose, dt)`` at the control rate."""

    def __init__(self, path: Sequence[Sequence[float]], params: Optional[ControllerParams] = None):
        self.params = params or ControllerParams()
        self.path = Polyline(path)
        self.s = 0.0        # arc length of the wheel axis' reference point
        self.done = False

    @property
    def goal(self) -> np.ndarray:
        return self.path.points[-1]

    def goal_error(self, pose: Sequence[float]) -> float:
        return float(math.hypot(pose[0] - self.goal[0], pose[1] - self.goal[1]))

    def step(self, pose: Sequence[float], dt: float, speed_scale: float = 1.0) -> Command:
        """The command for the robot at ``pose`` (x, y, theta); ``speed_scale`` in [0, 1] slows or
        holds the carrot (0 = stop and wait, used when yielding to another robot)."""
        p = self.params
        x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
        if self.done:
            return Command(0.0, 0.0, True)
        at_end = self.s >= self.path.length
        if at_end and self.goal_error(pose) <= p.goal_tolerance:
            self.done = True
            return Command(0.0, 0.0, True)
        c, s_ = math.cos(th), math.sin(th)
        P = np.array([x + p.offset_l * c, y + p.offset_l * s_])
        carrot, tangent = self.path.at(self.s + p.offset_l)
        lag = float(np.linalg.norm(carrot - P))
        speed = p.v_ref * min(max(float(speed_scale), 0.0), 1.0)
        speed = min(speed, max(math.sqrt(2.0 * p.decel * max(self.path.length - self.s, 0.0)), FINAL_SPEED))
        vel = np.zeros(2)
        if speed > 0.0 and not at_end and lag < p.waypoint_tolerance:
            self.s = min(self.s + speed * dt, self.path.length)
            carrot, tangent = self.path.at(self.s + p.offset_l)
            vel = tangent * speed
        if speed_scale <= 0.0:
            return Command(0.0, 0.0, False)
        if at_end:
            # Final approach: put P on the goal's lead point along the robot's heading, so that the
            # wheel axis (not P) settles on the goal.
            carrot = self.goal + p.offset_l * np.array([c, s_])
        to_carrot = carrot - np.array([x, y])
        heading_err = math.atan2(to_carrot[1], to_carrot[0]) - th
        heading_err = wrap_angle(heading_err)
        if np.linalg.norm(to_carrot) > 0.5 * p.offset_l and abs(heading_err) > p.turn_in_place:
            # Facing away from the path (a fresh start, a sharp corner): turn on the spot, so that
            # the wheel axis stays where it is instead of sweeping an arc towards a wall.
            return Command(0.0, math.copysign(min(p.w_max, 2.0 * abs(heading_err)), heading_err), False)
        ref = vel + p.kp * (carrot - P)
        u = c * ref[0] + s_ * ref[1]
        w = (-s_ * ref[0] + c * ref[1]) / p.offset_l
        u, w = saturate(u, w, p.v_max, p.w_max)
        return Command(u, w, False)


def unicycle_step(pose: Sequence[float], u: float, w: float, dt: float) -> np.ndarray:
    """Exact integration of the differential-drive kinematics over dt (constant u, w)."""
    x, y, th = pose
    if abs(w) < 1e-9:
        return np.array([x + u * dt * math.cos(th), y + u * dt * math.sin(th), th])
    th2 = th + w * dt
    r = u / w
    return np.array([x + r * (math.sin(th2) - math.sin(th)), y - r * (math.cos(th2) - math.cos(th)),
                     wrap_angle(th2)])


def simulate(path: Sequence[Sequence[float]], start_pose: Sequence[float],
             params: Optional[ControllerParams] = None, t_max: float = 300.0) -> dict:
    """Run a PathFollower on the kinematic model; returns the trajectory and summary figures."""
    follower = PathFollower(path, params)
    dt = 1.0 / follower.params.rate
    pose = np.asarray(start_pose, dtype=float)
    traj = [pose.copy()]
    t = 0.0
    while t < t_max:
        cmd = follower.step(pose, dt)
        if cmd.done:
            break
        assert abs(cmd.u) <= follower.params.v_max + 1e-9 and abs(cmd.w) <= follower.params.w_max + 1e-9
        pose = unicycle_step(pose, cmd.u, cmd.w, dt)
        traj.append(pose.copy())
        t += dt
    traj = np.array(traj)
    driven = float(np.sum(np.linalg.norm(np.diff(traj[:, :2], axis=0), axis=1)))
    return {"trajectory": traj, "arrived": follower.done, "time": t, "driven": driven,
            "goal_error": follower.goal_error(pose),
            "max_deviation": max_deviation(traj[:, :2], follower.path.points)}


def max_deviation(points: np.ndarray, path: np.ndarray) -> float:
    """Largest distance from any of ``points`` to the polyline ``path``."""
    return float(np.max(point_to_polyline(points, path)))
