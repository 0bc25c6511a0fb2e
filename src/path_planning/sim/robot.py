"""The differential-drive robot as the simulator needs it: geometry read from the URDF, wheel
kinematics, wheel odometry integrated from the wheel joint angles, and the URDF's link frames (what
robot_state_publisher would publish: its fixed joints, and the wheels at their joint angles).

Odometry follows the usual encoder model (Siegwart & Nourbakhsh, Introduction to Autonomous Mobile
Robots, §5.2.4): each wheel's increment r·Δφ, optionally scaled by (1 + ε) with ε ~ N(0, σ) to model
slip, integrated along the arc it describes.
"""
from __future__ import annotations

import math
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from typing import Dict, Optional, Tuple

import numpy as np

from path_planning.geometry import compose, inverse, wrap_angle
from path_planning.errors import SimError

LEFT_JOINT = "wheel_left_joint"
RIGHT_JOINT = "wheel_right_joint"
SCAN_LINK = "base_scan"
ROOT_LINK = "base_footprint"


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: x, y in m, yaw in rad (wrapped to (-π, π])."""

    x: float
    y: float
    yaw: float

    def compose(self, other: "Pose2D") -> "Pose2D":
        return Pose2D(*compose(self, other))

    def inverse(self) -> "Pose2D":
        return Pose2D(*inverse(self))

    def __getitem__(self, i: int) -> float:
        return (self.x, self.y, self.yaw)[i]


@dataclass(frozen=True)
class RobotGeometry:
    """What the simulator reads from the URDF."""

    wheel_radius: float       # m
    wheel_separation: float   # m, between the wheel contact centres
    scan_offset: Tuple[float, float, float]  # base_scan origin in base_footprint, m

    def wheel_speeds(self, v: float, w: float) -> Tuple[float, float]:
        """(left, right) wheel angular speeds, rad/s, for body speeds v (m/s) and w (rad/s)."""
        half = self.wheel_separation / 2.0
        return (v - w * half) / self.wheel_radius, (v + w * half) / self.wheel_radius

    def body_speeds(self, wl: float, wr: float) -> Tuple[float, float]:
        """(v, w) from wheel angular speeds."""
        r = self.wheel_radius
        return r * (wl + wr) / 2.0, r * (wr - wl) / self.wheel_separation


def _origin(el: ET.Element, where: str) -> Tuple[np.ndarray, np.ndarray]:
    o = el.find("origin")
    if o is None:
        return np.zeros(3), np.zeros(3)
    try:
        xyz = np.array([float(v) for v in o.get("xyz", "0 0 0").split()])
        rpy = np.array([float(v) for v in o.get("rpy", "0 0 0").split()])
    except ValueError:
        raise SimError(f"{where}: <origin> is not numeric") from None
    return xyz, rpy


def read_geometry(urdf_path: str) -> RobotGeometry:
    """Wheel radius and separation and the scanner offset, from the URDF's joints and links."""
    if not os.path.isfile(urdf_path):
        raise SimError(f"robot URDF not found: {urdf_path}")
    try:
        root = ET.parse(urdf_path).getroot()
    except ET.ParseError as exc:
        raise SimError(f"{urdf_path}: malformed XML: {exc}") from None
    joints = {j.get("name"): j for j in root.findall("joint")}
    links = {ln.get("name"): ln for ln in root.findall("link")}
    for name in (LEFT_JOINT, RIGHT_JOINT):
        if name not in joints or joints[name].get("type") != "continuous":
            raise SimError(f"{urdf_path}: needs a continuous joint '{name}'")
    wl = links.get(joints[LEFT_JOINT].find("child").get("link"))
    cyl = wl.find("collision/geometry/cylinder") if wl is not None else None
    if cyl is None:
        raise SimError(f"{urdf_path}: the left wheel link needs a cylinder collision")
    radius = float(cyl.get("radius"))
    yl = _origin(joints[LEFT_JOINT], urdf_path)[0][1]
    yr = _origin(joints[RIGHT_JOINT], urdf_path)[0][1]

    # Chain of fixed joints from base_footprint to base_scan (translations only; rpy must be zero).
    parent_of = {j.find("child").get("link"): j for j in joints.values()}
    offset = np.zeros(3)
    link = SCAN_LINK
    while link != ROOT_LINK:
        j = parent_of.get(link)
        if j is None:
            raise SimError(f"{urdf_path}: no joint chain from '{ROOT_LINK}' to '{SCAN_LINK}'")
        xyz, rpy = _origin(j, urdf_path)
        if np.any(np.abs(rpy) > 1e-9):
            raise SimError(f"{urdf_path}: joint '{j.get('name')}' on the scanner chain must not rotate")
        offset += xyz
        link = j.find("parent").get("link")
    return RobotGeometry(wheel_radius=radius, wheel_separation=abs(yl - yr),
                         scan_offset=(float(offset[0]), float(offset[1]), float(offset[2])))


Quaternion = Tuple[float, float, float, float]   # (x, y, z, w)


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> Quaternion:
    """URDF's rpy (fixed axes: roll about x, then pitch about y, then yaw about z) as a quaternion."""
    cr, sr = math.cos(roll / 2.0), math.sin(roll / 2.0)
    cp, sp = math.cos(pitch / 2.0), math.sin(pitch / 2.0)
    cy, sy = math.cos(yaw / 2.0), math.sin(yaw / 2.0)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def quaternion_multiply(a: Quaternion, b: Quaternion) -> Quaternion:
    """The rotation ``a`` then ``b`` in a's frame (Hamilton product a·b)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


@dataclass(frozen=True)
class LinkFrame:
    """A joint's transform: ``child``'s frame in ``parent``'s (URDF link names, no tf prefix)."""

    parent: str
    child: str
    xyz: Tuple[float, float, float]
    rotation: Quaternion


@dataclass(frozen=True)
class _Wheel:
    origin: LinkFrame                  # the joint at angle 0
    axis: Tuple[float, float, float]   # unit, in the joint frame


@dataclass(frozen=True)
class RobotFrames:
    """The URDF's link tree as tf needs it: every fixed joint once (for /tf_static), and the wheel
    joints' transforms at given angles (for /tf, with the odometry)."""

    fixed: Tuple[LinkFrame, ...]
    wheels: Dict[str, _Wheel]

    def wheel(self, joint: str, angle: float) -> LinkFrame:
        """The wheel link's frame in its parent with joint ``joint`` at ``angle`` rad."""
        w = self.wheels[joint]
        s = math.sin(angle / 2.0)
        turn = (w.axis[0] * s, w.axis[1] * s, w.axis[2] * s, math.cos(angle / 2.0))
        return replace(w.origin, rotation=quaternion_multiply(w.origin.rotation, turn))


def read_frames(urdf_path: str) -> RobotFrames:
    """The fixed joints and the two wheel joints of the URDF. SimError for any other moving joint:
    the simulator moves only the wheels, so nothing would publish that link's frame."""
    root = ET.parse(urdf_path).getroot()
    fixed, wheels = [], {}
    for j in root.findall("joint"):
        name, kind = j.get("name"), j.get("type")
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        xyz, rpy = _origin(j, urdf_path)
        xyz = tuple(float(v) for v in xyz)
        origin = LinkFrame(parent, child, xyz, quaternion_from_rpy(*rpy))
        if kind == "fixed":
            fixed.append(origin)
        elif name in (LEFT_JOINT, RIGHT_JOINT):
            axis_el = j.find("axis")
            axis = np.array([float(v) for v in (axis_el.get("xyz") if axis_el is not None else "1 0 0").split()])
            axis = tuple(float(v) for v in axis / np.linalg.norm(axis))
            wheels[name] = _Wheel(origin, axis)
        else:
            raise SimError(f"{urdf_path}: joint '{name}' ({kind}) moves, but the simulator moves only "
                           f"{LEFT_JOINT} and {RIGHT_JOINT}: nothing would publish link '{child}'")
    return RobotFrames(tuple(fixed), wheels)


def urdf_for_pybullet(urdf_path: str) -> str:
    """A copy of the URDF prepared for pybullet's URDF_MERGE_FIXED_LINKS; returns its temp path.

    * Links without ``<inertial>`` (frames such as base_footprint) get a negligible mass: pybullet
      would give each 1 kg.
    * pybullet 3.2.7's merge keeps each merged link's frame offset but drops its inertial origin,
      which would put base_link's mass 3 cm forward, over the axle. So an offset inertial moves to a
      new child link fixed at that origin, with the inertial at the child's own origin.
    """
    tree = ET.parse(urdf_path)
    robot = tree.getroot()
    for link in list(robot.findall("link")):
        inertial = link.find("inertial")
        if inertial is None:
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "mass", value="1e-5")
            ET.SubElement(inertial, "inertia", ixx="1e-9", ixy="0", ixz="0", iyy="1e-9", iyz="0", izz="1e-9")
            continue
        origin = inertial.find("origin")
        if origin is None:
            continue
        xyz, rpy = origin.get("xyz", "0 0 0"), origin.get("rpy", "0 0 0")
        if all(float(v) == 0.0 for v in (xyz + " " + rpy).split()):
            continue
        name = link.get("name")
        link.remove(inertial)
        inertial.remove(origin)
        mass_link = ET.SubElement(robot, "link", name=f"{name}__inertia")
        mass_link.append(inertial)
        joint = ET.SubElement(robot, "joint", name=f"{name}__inertia_joint", type="fixed")
        ET.SubElement(joint, "parent", link=name)
        ET.SubElement(joint, "child", link=f"{name}__inertia")
        ET.SubElement(joint, "origin", xyz=xyz, rpy=rpy)
        placeholder = ET.SubElement(link, "inertial")
        ET.SubElement(placeholder, "mass", value="1e-5")
        ET.SubElement(placeholder, "inertia", ixx="1e-9", ixy="0", ixz="0", iyy="1e-9", iyz="0", izz="1e-9")
    fd, path = tempfile.mkstemp(prefix="burger_", suffix=".urdf")
    with os.fdopen(fd, "wb") as f:
        tree.write(f)
    return path


class WheelOdometry:
    """Dead reckoning from wheel joint angles, with optional multiplicative slip noise."""

    def __init__(self, geometry: RobotGeometry, pose: Pose2D, wheel_angles: Tuple[float, float],
                 noise: float = 0.0, rng: Optional[np.random.Generator] = None):
        self.geometry = geometry
        self.noise = noise
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.reset(pose, wheel_angles)

    def reset(self, pose: Pose2D, wheel_angles: Tuple[float, float]) -> None:
        self.x, self.y, self.yaw = pose.x, pose.y, pose.yaw
        self.last = tuple(wheel_angles)

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, wrap_angle(self.yaw))

    def update(self, wheel_angles: Tuple[float, float]) -> Pose2D:
        """Integrate the wheel increments since the last call."""
        r, b = self.geometry.wheel_radius, self.geometry.wheel_separation
        dl = r * (wheel_angles[0] - self.last[0])
        dr = r * (wheel_angles[1] - self.last[1])
        self.last = tuple(wheel_angles)
        if self.noise > 0.0:
            el, er = self.rng.normal(0.0, self.noise, 2)
            dl, dr = dl * (1.0 + el), dr * (1.0 + er)
        ds, dth = (dl + dr) / 2.0, (dr - dl) / b
        # exact arc integration: chord length 2·ds/dθ·sin(dθ/2) along the mid heading
        chord = ds if abs(dth) < 1e-9 else 2.0 * ds / dth * math.sin(dth / 2.0)
        mid = self.yaw + dth / 2.0
        self.x += chord * math.cos(mid)
        self.y += chord * math.sin(mid)
        self.yaw = wrap_angle(self.yaw + dth)
        return self.pose


class Gyro:
    """The TurtleBot3's rate gyro about z, integrated into a heading (as its firmware and an IMU
    filter without a magnetometer do): each sample's rate is the true turn since the last one, plus
    a constant bias and white noise, Gazebo's IMU noise model (``GaussianNoiseModel``: a bias drawn
    once from N(``bias``, ``bias_std``) with a random sign, then N(0, ``noise``) per sample)."""

    def __init__(self, yaw: float, noise: float = 0.0, bias: float = 0.0, bias_std: float = 0.0,
                 rng: Optional[np.random.Generator] = None):
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.noise = noise
        b = self.rng.normal(bias, bias_std) if bias_std > 0 else bias
        self.bias = -b if self.rng.uniform() < 0.5 else b
        self.reset(yaw)

    def reset(self, yaw: float) -> None:
        self.heading = self.last_true = yaw
        self.rate = 0.0

    def update(self, true_yaw: float, dt: float) -> float:
        """The heading after ``dt`` s in which the robot turned to ``true_yaw`` (rad)."""
        if dt > 0:
            self.rate = (wrap_angle(true_yaw - self.last_true) / dt + self.bias
                         + (self.rng.normal(0.0, self.noise) if self.noise > 0 else 0.0))
            self.heading += self.rate * dt
        self.last_true = true_yaw
        return self.heading

