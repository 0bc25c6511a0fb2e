"""The pybullet world: the ``.world`` file's collision elements (boxes, cylinders, spheres, meshes, at
their full 3-D poses: the same solids the planners' footprints come from) and N TurtleBot3 Burgers driven
through velocity motors on their wheel joints.

``Simulator.step(commands)`` advances one physics step and returns a ``SimState``: per robot the
wheel odometry, the ground truth and the joint states at ``odom_rate``, a lidar scan at
``lidar_rate``, and the contacts with walls and other robots at every step. Walls stop robots by
contact forces (the motors are torque-limited); nothing is ever teleported except on an explicit
``teleport``/``reset``. Deterministic: the same parameters, seed and commands give the same states.
pybullet runs in DIRECT mode (or GUI) on a client of its own, so several simulators can coexist.
"""
from __future__ import annotations

import contextlib
import math
import operator
import os
import sys
from dataclasses import dataclass
from typing import Dict, FrozenSet, List, Mapping, Optional, Sequence, Tuple

import numpy as np

import pybullet as pb

from path_planning.geometry import wrap_angle
from path_planning.sim.lidar import LidarModel
from path_planning.errors import SimError, SpawnError
from path_planning.sim.params import RobotSpec, SimParams
from path_planning.sim.robot import (LEFT_JOINT, RIGHT_JOINT, Gyro, Pose2D, RobotGeometry, WheelOdometry,
                                     read_geometry, urdf_for_pybullet)
from path_planning.footprint import Solid
from path_planning.sdf import pose_matrix
from path_planning.world import World, load_world

# fixed links merged into their parents (2 moving links per robot instead of 7: twice as fast);
# implicit cylinders (not convex hulls) for wheels that roll round
_URDF_FLAGS = pb.URDF_MERGE_FIXED_LINKS | pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_IMPLICIT_CYLINDER
SPAWN_TOLERANCE = 1e-3  # m of penetration tolerated at spawn (numerical contact slop)
_NO_CONTACTS: FrozenSet["Contact"] = frozenset()
_FIRST, _THIRD = operator.itemgetter(0), operator.itemgetter(2)   # a ray result's body and hit fraction


@dataclass(frozen=True)
class Contact:
    """Something a robot touches: ``kind`` is "wall" or "robot", ``name`` the wall or robot name."""

    kind: str
    name: str

    def __str__(self) -> str:
        return f"{self.kind}:{self.name}"


@dataclass(frozen=True)
class OdomSample:
    """Wheel odometry: pose in the robot's odom frame (which starts at its spawn pose in the world),
    body speeds from the wheel speeds, and the wheel joint states."""

    pose: Pose2D
    v: float                          # m/s
    w: float                          # rad/s
    wheel_angles: Tuple[float, float]  # rad (left, right)
    wheel_speeds: Tuple[float, float]  # rad/s


@dataclass(frozen=True)
class TruthSample:
    """Ground truth in the world frame; v, w are body-frame speeds."""

    pose: Pose2D
    v: float
    w: float
    z: float = 0.0


@dataclass(frozen=True)
class ImuSample:
    """The gyro about z: its rate (rad/s) and the heading integrated from it (rad, not wrapped; the
    spawn yaw at the start, drifting with the gyro's bias and noise)."""

    heading: float
    rate: float


@dataclass(frozen=True)
class RobotState:
    name: str
    odom: Optional[OdomSample] = None       # set on odometry ticks
    truth: Optional[TruthSample] = None     # set on odometry ticks
    imu: Optional[ImuSample] = None         # set on odometry ticks
    scan: Optional[np.ndarray] = None       # ranges (m) on lidar ticks
    contacts: FrozenSet[Contact] = frozenset()   # touching now
    new_contacts: FrozenSet[Contact] = frozenset()  # began this step
    contact_count: int = 0                  # contact events since start or reset
    command: Tuple[float, float] = (0.0, 0.0)  # the saturated (v, w) being executed


@dataclass(frozen=True)
class SimState:
    time: float                              # s of simulated time after this step
    robots: Tuple[RobotState, ...]
    odom_tick: bool = False
    scan_tick: bool = False
    contacts_updated: bool = False           # some robot's contacts began or ended this step

    def robot(self, name: str) -> RobotState:
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(name)


@dataclass
class _Robot:
    spec: RobotSpec
    body: int
    joints: Tuple[int, int]
    odom: WheelOdometry
    gyro: Gyro
    spawn: Pose2D
    inertial: Tuple[tuple, tuple] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # base COM in the link frame
    command: Tuple[float, float] = (0.0, 0.0)
    command_time: float = -math.inf
    applied: Tuple[float, float] = (math.nan, math.nan)
    applied_command: Optional[Tuple[float, float]] = None  # the (v, w) whose wheel targets are set
    contacts: FrozenSet[Contact] = frozenset()
    contact_count: int = 0
    last_odom: Optional[OdomSample] = None
    gyro_time: float = 0.0                  # s of sim time of the gyro's last sample
    last_scan: Optional[np.ndarray] = None
    inertial_inv: Tuple[tuple, tuple] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # link frame in the COM frame
    joint_list: Sequence[int] = ()  # the wheel joints as pybullet takes them
    quiet: Optional["RobotState"] = None  # the last state without samples, reused while nothing changes


@contextlib.contextmanager
def _quiet_stdout():
    """Silence C-level writes to stdout (file descriptor 1) for the duration."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _quaternion(m: np.ndarray) -> List[float]:
    """(x, y, z, w) of a 4×4 transform's rotation (Shepperd's method: the largest of w, x, y, z first)."""
    r = m[:3, :3]
    t = np.trace(r)
    k = int(np.argmax([t, r[0, 0], r[1, 1], r[2, 2]]))
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + t)
        q = (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s
    else:
        i, j, n = (k - 1, k % 3, (k + 1) % 3)
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[n, n])
        q = [0.0, 0.0, 0.0, (r[n, j] - r[j, n]) / s]
        q[i], q[j], q[n] = 0.25 * s, (r[j, i] + r[i, j]) / s, (r[n, i] + r[i, n]) / s
    return [float(v) for v in q]


def _solid_of_box(b) -> Solid:
    """A box footprint given without its solid (a World built in code) as a solid of its height."""
    return Solid(b.name, "box", pose_matrix((b.cx, b.cy, b.z, 0.0, 0.0, b.yaw)), (b.size_x, b.size_y, b.size_z))


def _saturate(v: float, limit: float) -> float:
    return max(-limit, min(limit, v))


class Simulator:
    """N TurtleBot3 Burgers among static walls. Use as a context manager or call ``close()``."""

    def __init__(self, params: SimParams, world: Optional[World] = None):
        self.params = params
        self.world = world if world is not None else load_world(params.world)
        self.geometry: RobotGeometry = read_geometry(params.urdf)
        self.lidar = LidarModel(params.lidar_beams, params.lidar_range_min, params.lidar_range_max,
                                params.lidar_noise)
        self._rng_lidar = np.random.default_rng([params.seed, 1])
        self._tick = 0
        self._substeps = max(1, int(round(params.physics_rate / params.step_rate)))
        self._next_odom = 1.0 / params.odom_rate
        self._next_scan = 1.0 / params.lidar_rate
        self._cid = pb.connect(pb.GUI if params.gui else pb.DIRECT)
        if self._cid < 0:
            raise SimError("pybullet: cannot connect (GUI needs a display)" if params.gui else "pybullet: cannot connect")
        self._robots: List[_Robot] = []
        self._by_name: Dict[str, _Robot] = {}
        self._scan_offset = np.array(self.geometry.scan_offset)
        self._ray_batch_limit = getattr(pb, "MAX_RAY_INTERSECTION_BATCH_SIZE", 16384)
        self._rays_as_lists = not pb.isNumpyEnabled()  # a pybullet built without numpy takes lists faster
        try:
            self._build(params)
        except BaseException:
            self.close()
            raise

    # --- construction ------------------------------------------------------------------------

    def _build(self, params: SimParams) -> None:
        c = self._cid
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=params.dt, numSolverIterations=params.solver_iterations,
                                     enableConeFriction=int(params.cone_friction), deterministicOverlappingPairs=1,
                                     physicsClientId=c)
        if params.gui:
            pb.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self._ground = pb.createMultiBody(0, plane, physicsClientId=c)
        pb.changeDynamics(self._ground, -1, lateralFriction=1.0, physicsClientId=c)
        self._wall_of_body: Dict[int, str] = {}
        for solid in self.world.solids or [_solid_of_box(b) for b in self.world.walls]:
            self._wall_of_body[self._add_solid(solid, params.gui)] = solid.name
        urdf = urdf_for_pybullet(params.urdf)
        try:   # pybullet has read it once the robots are loaded: no temp file outlives a killed simulator
            for i, spec in enumerate(params.robots):
                self._add_robot(i, spec, urdf)
        finally:
            os.unlink(urdf)
        self._contact_table()
        pb.performCollisionDetection(physicsClientId=c)

    def _add_solid(self, solid, gui: bool) -> int:
        """One static body for a collision element, at its full 3-D pose: box, cylinder, sphere or
        a triangle mesh (pybullet's concave static mesh)."""
        c = self._cid
        if solid.kind == "box":
            geo = dict(shapeType=pb.GEOM_BOX, halfExtents=[v / 2.0 for v in solid.size])
        elif solid.kind == "cylinder":
            geo = dict(shapeType=pb.GEOM_CYLINDER, radius=solid.size[0], height=solid.size[1])
        elif solid.kind == "sphere":
            geo = dict(shapeType=pb.GEOM_SPHERE, radius=solid.size[0])
        else:
            geo = dict(shapeType=pb.GEOM_MESH, vertices=solid.vertices.tolist(), indices=solid.faces.ravel().tolist())
        shape = pb.createCollisionShape(physicsClientId=c, **geo)
        vis = dict(geo)
        if solid.kind == "cylinder":
            vis["length"] = vis.pop("height")
        visual = pb.createVisualShape(rgbaColor=[0.75, 0.35, 0.25, 1], physicsClientId=c, **vis) if gui else -1
        return pb.createMultiBody(0, shape, visual, basePosition=solid.pose[:3, 3].tolist(),
                                  baseOrientation=_quaternion(solid.pose), physicsClientId=c)

    def _add_robot(self, i: int, spec: RobotSpec, urdf: str) -> None:
        c, params = self._cid, self.params
        with _quiet_stdout():  # the URDF merge prints every link it merges
            body = pb.loadURDF(urdf, [spec.x, spec.y, 0.0], pb.getQuaternionFromEuler([0, 0, spec.yaw]),
                               flags=_URDF_FLAGS, physicsClientId=c)
        n_joints = pb.getNumJoints(body, physicsClientId=c)
        names = {pb.getJointInfo(body, j, physicsClientId=c)[1].decode(): j for j in range(n_joints)}
        joints = (names[LEFT_JOINT], names[RIGHT_JOINT])
        # the tyres grip; everything else (the caster above all) is a frictionless skid
        for link in range(-1, n_joints):
            mu = params.wheel_friction if link in joints else 0.0
            pb.changeDynamics(body, link, lateralFriction=mu, rollingFriction=0.0, spinningFriction=0.0,
                              physicsClientId=c)
        spawn = Pose2D(spec.x, spec.y, wrap_angle(spec.yaw))
        odom = WheelOdometry(self.geometry, spawn, (0.0, 0.0), params.odom_noise,
                             np.random.default_rng([params.seed, 2, i]))
        gyro = Gyro(spawn.yaw, params.gyro_noise, params.gyro_bias, params.gyro_bias_std,
                    np.random.default_rng([params.seed, 3, i]))
        info = pb.getDynamicsInfo(body, -1, physicsClientId=c)
        robot = _Robot(spec=spec, body=body, joints=joints, odom=odom, gyro=gyro, spawn=spawn,
                       inertial=(info[3], info[4]),
                       inertial_inv=pb.invertTransform(info[3], info[4]), joint_list=list(joints))
        self._robots.append(robot)
        self._by_name[spec.name] = robot
        self._check_clear(robot, spawn, "spawned")
        self._drive(robot, 0.0, 0.0)

    def _contact_table(self) -> None:
        """(body A, body B) of a contact point -> what each robot involved touches: one dict lookup
        per contact point (wheel-ground points, most of them, miss)."""
        self._contact_of: Dict[Tuple[int, int], Tuple[Tuple[int, Contact], ...]] = {}
        for i, r in enumerate(self._robots):
            for body, wall in self._wall_of_body.items():
                hit = ((i, Contact("wall", wall)),)
                self._contact_of[(r.body, body)] = hit
                self._contact_of[(body, r.body)] = hit
            for k, other in enumerate(self._robots):
                if k != i:
                    self._contact_of[(r.body, other.body)] = ((i, Contact("robot", other.spec.name)),
                                                              (k, Contact("robot", r.spec.name)))

    def _check_clear(self, robot: _Robot, pose: Pose2D, verb: str) -> None:
        """Raise SpawnError if the robot at ``pose`` overlaps a wall or another robot."""
        c = self._cid
        where = f"robot '{robot.spec.name}' {verb} at pose (x={pose.x:.3f}, y={pose.y:.3f}, yaw={pose.yaw:.3f})"
        for body, wall in self._wall_of_body.items():
            pts = pb.getClosestPoints(robot.body, body, 0.0, physicsClientId=c)
            if any(p[8] < -SPAWN_TOLERANCE for p in pts):
                raise SpawnError(f"{where} is inside wall '{wall}' of {self.world.source or 'the world'}")
        for other in self._robots:
            if other is robot:
                continue
            pts = pb.getClosestPoints(robot.body, other.body, 0.0, physicsClientId=c)
            if any(p[8] < -SPAWN_TOLERANCE for p in pts):
                raise SpawnError(f"{where} overlaps robot '{other.spec.name}'")

    def add_box(self, x: float, y: float, size: float, height: float = 0.3) -> str:
        """Drop a static box (``size`` m square) at (x, y): a wall for the physics, the lidar and the
        contacts (rviz's "Publish Point" through the node). SimError, and nothing placed, when it would
        overlap a robot. Returns its name."""
        c = self._cid
        if not (math.isfinite(x) and math.isfinite(y) and size > 0):
            raise SimError(f"box at ({x}, {y}) size {size}: not a finite point and a positive size")
        name = f"box_{len(self._wall_of_body) + 1}"
        half = [size / 2.0, size / 2.0, height / 2.0]
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.9, 0.8, 0.1, 1],
                                      physicsClientId=c) if self.params.gui else -1
        body = pb.createMultiBody(0, shape, visual, basePosition=[x, y, height / 2.0], physicsClientId=c)
        for r in self._robots:
            if any(p[8] < -SPAWN_TOLERANCE for p in pb.getClosestPoints(r.body, body, 0.0, physicsClientId=c)):
                pb.removeBody(body, physicsClientId=c)
                raise SimError(f"box at ({x:.2f}, {y:.2f}) would overlap robot '{r.spec.name}': not placed")
        self._wall_of_body[body] = name
        for i, r in enumerate(self._robots):
            hit = ((i, Contact("wall", name)),)
            self._contact_of[(r.body, body)] = hit
            self._contact_of[(body, r.body)] = hit
        return name

    # --- properties --------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._tick * self.params.dt

    @property
    def period(self) -> float:
        """Simulated time one ``step()`` advances, s."""
        return self._substeps * self.params.dt

    @property
    def robot_names(self) -> Tuple[str, ...]:
        return tuple(r.spec.name for r in self._robots)

    @property
    def client_id(self) -> int:
        return self._cid

    def _robot(self, name: str) -> _Robot:
        try:
            return self._by_name[name]
        except KeyError:
            raise SimError(f"no robot named '{name}' (robots: {', '.join(self.robot_names)})") from None

    def _link_pose(self, r: _Robot):
        """base_footprint's world pose (pybullet reports the base's centre of mass)."""
        pos, orn = pb.getBasePositionAndOrientation(r.body, physicsClientId=self._cid)
        return pb.multiplyTransforms(pos, orn, *r.inertial_inv)

    def _set_link_pose(self, r: _Robot, pos, orn) -> None:
        com = pb.multiplyTransforms(pos, orn, *r.inertial)
        pb.resetBasePositionAndOrientation(r.body, com[0], com[1], physicsClientId=self._cid)

    # --- commands ----------------------------------------------------------------------------

    def _drive(self, robot: _Robot, v: float, w: float) -> None:
        """Set the wheel motors: velocity control while moving, the wheel speeds ramped at
        ``wheel_acceleration`` (as the Burger's motors' acceleration profile: a step in speed at the
        stall torque spins the tyres, and odometry counts the slip); at rest a position hold at the
        current wheel angles, as a stopped Dynamixel holds (pybullet's velocity motor at 0 rad/s
        lets a loaded wheel creep about 0.6 mm/s)."""
        if (v, w) == robot.applied_command:  # the step loop calls this every control period
            return
        target = self.geometry.wheel_speeds(v, w)
        current = (0.0, 0.0) if math.isnan(robot.applied[0]) else robot.applied
        delta = max(abs(target[0] - current[0]), abs(target[1] - current[1]))
        limit = self.params.wheel_acceleration * self.period
        if delta > limit:  # one ramp step, both wheels scaled together
            k = limit / delta
            target = (current[0] + k * (target[0] - current[0]), current[1] + k * (target[1] - current[1]))
        reached = delta <= limit
        if target == robot.applied:
            robot.applied_command = (v, w) if reached else None
            return
        c = self._cid
        forces = [self.params.wheel_torque] * 2
        if target == (0.0, 0.0):
            angles = [s[0] for s in pb.getJointStates(robot.body, list(robot.joints), physicsClientId=c)]
            pb.setJointMotorControlArray(robot.body, list(robot.joints), pb.POSITION_CONTROL,
                                         targetPositions=angles, targetVelocities=[0.0, 0.0],
                                         forces=forces, physicsClientId=c)
        else:
            pb.setJointMotorControlArray(robot.body, list(robot.joints), pb.VELOCITY_CONTROL,
                                         targetVelocities=list(target), forces=forces, physicsClientId=c)
        robot.applied = target
        robot.applied_command = (v, w) if reached else None

    def _command(self, robot: _Robot, cmd: Sequence[float]) -> None:
        try:
            v, w = float(cmd[0]), float(cmd[1])
        except (TypeError, ValueError, IndexError):
            raise SimError(f"robot '{robot.spec.name}': command {cmd!r} is not (v, w)") from None
        if not (math.isfinite(v) and math.isfinite(w)):
            v, w = 0.0, 0.0  # a NaN command stops the robot rather than poisoning the physics
        robot.command = (_saturate(v, self.params.max_linear), _saturate(w, self.params.max_angular))
        robot.command_time = self.time

    # --- stepping ----------------------------------------------------------------------------

    def step(self, commands: Optional[Mapping[str, Sequence[float]]] = None) -> SimState:
        """Apply new (v, w) commands (m/s, rad/s; saturated to the Burger's limits), advance one
        control period (``physics_rate / step_rate`` physics steps, contacts checked at each), and
        return the state. A robot with no command for ``cmd_timeout`` s stops."""
        p = self.params
        if commands:
            for name, cmd in commands.items():
                self._command(self._robot(name), cmd)
        now = self.time
        timeout = p.cmd_timeout
        for r in self._robots:
            if now - r.command_time > timeout:
                r.command = (0.0, 0.0)
            self._drive(r, *r.command)

        touching = [set() for _ in self._robots]
        c, contact_of, step_sim, contact_points = self._cid, self._contact_of, pb.stepSimulation, pb.getContactPoints
        for _ in range(self._substeps):
            step_sim(physicsClientId=c)
            # this physics step's robot-wall and robot-robot contacts (one query for all bodies)
            for pt in contact_points(physicsClientId=c):
                hit = contact_of.get((pt[1], pt[2]))
                if hit is not None:
                    for i, contact in hit:
                        touching[i].add(contact)
        self._tick += self._substeps
        t = self.time
        eps = 0.25 * p.dt  # float slack on tick times

        new, changed = self._update_contacts(touching)
        odom_tick = t + eps >= self._next_odom
        while self._next_odom <= t + eps:
            self._next_odom += 1.0 / p.odom_rate
        scan_tick = t + eps >= self._next_scan
        while self._next_scan <= t + eps:
            self._next_scan += 1.0 / p.lidar_rate
        scans = self._scan_all() if scan_tick else None
        if scans is not None:
            for r, scan in zip(self._robots, scans):
                r.last_scan = scan

        states = []
        for i, r in enumerate(self._robots):
            if odom_tick or scans is not None or new[i]:
                odom = truth = imu = None
                if odom_tick:
                    odom, truth = self._sample(r)
                    imu = ImuSample(r.gyro.update(truth.pose.yaw, t - r.gyro_time), r.gyro.rate)
                    r.gyro_time = t
                states.append(RobotState(name=r.spec.name, odom=odom, truth=truth, imu=imu,
                                         scan=None if scans is None else scans[i], contacts=r.contacts,
                                         new_contacts=new[i], contact_count=r.contact_count, command=r.command))
                continue
            q = r.quiet  # nothing sampled and no new contact: reuse the last such state if it still holds
            if q is None or q.contacts is not r.contacts or q.command != r.command or q.contact_count != r.contact_count:
                q = r.quiet = RobotState(name=r.spec.name, contacts=r.contacts, contact_count=r.contact_count,
                                         command=r.command)
            states.append(q)
        return SimState(time=t, robots=tuple(states), odom_tick=odom_tick, scan_tick=scan_tick,
                        contacts_updated=changed)

    def run(self, duration: float, commands: Optional[Mapping[str, Sequence[float]]] = None) -> SimState:
        """Step for ``duration`` s of sim time, re-sending ``commands`` every step. Returns the last state."""
        state = None
        n = max(1, int(round(duration / self.period)))
        for _ in range(n):
            state = self.step(commands)
        return state

    def _sample(self, r: _Robot) -> Tuple[OdomSample, TruthSample]:
        c = self._cid
        js = pb.getJointStates(r.body, r.joint_list, physicsClientId=c)
        angles = (js[0][0], js[1][0])
        speeds = (js[0][1], js[1][1])
        pose = r.odom.update(angles)
        v, w = self.geometry.body_speeds(*speeds)
        odom = OdomSample(pose=pose, v=v, w=w, wheel_angles=angles, wheel_speeds=speeds)
        r.last_odom = odom
        return odom, self._truth(r)

    def odometry(self, name: str) -> OdomSample:
        """The robot's latest odometry sample (taken at the last odometry tick)."""
        r = self._robot(name)
        if r.last_odom is None:
            return self._sample(r)[0]
        return r.last_odom

    def last_scan(self, name: str) -> Optional[np.ndarray]:
        """The robot's latest scan (ranges, m), or None before the first lidar tick."""
        return self._robot(name).last_scan

    def truth(self, name: str) -> TruthSample:
        """The robot's ground-truth pose and body speeds now."""
        return self._truth(self._robot(name))

    def _truth(self, r: _Robot) -> TruthSample:
        pos, orn = self._link_pose(r)
        lin, ang = pb.getBaseVelocity(r.body, physicsClientId=self._cid)
        yaw = pb.getEulerFromQuaternion(orn)[2]
        v = lin[0] * math.cos(yaw) + lin[1] * math.sin(yaw)
        return TruthSample(pose=Pose2D(pos[0], pos[1], yaw), v=v, w=ang[2], z=pos[2])

    def _update_contacts(self, touching: List[set]) -> Tuple[List[FrozenSet[Contact]], bool]:
        """Contacts during the last control period; a contact event is one that was not there before.
        Returns the new contacts per robot and whether any robot's set of contacts changed."""
        new_all = []
        changed = False
        for r, now in zip(self._robots, touching):
            if now == r.contacts:  # the usual case: unchanged (mostly empty); keep the same frozenset
                new_all.append(_NO_CONTACTS)
                continue
            changed = True
            now = frozenset(now)
            new = now - r.contacts
            r.contact_count += len(new)
            r.contacts = now
            new_all.append(new)
        return new_all, changed

    def _scan_all(self) -> List[np.ndarray]:
        """One rayTestBatch for every robot's scanner; rays built and results converted with numpy."""
        c = self._cid
        n_robots = len(self._robots)
        origins = np.empty((n_robots, 3))
        rots = np.empty((n_robots, 3, 3))
        for k, r in enumerate(self._robots):
            pos, orn = self._link_pose(r)
            origins[k] = pos
            rots[k] = np.reshape(pb.getMatrixFromQuaternion(orn), (3, 3))
        origins += rots @ self._scan_offset
        starts, ends = self.lidar.rays_batch(origins, rots)
        if self._rays_as_lists:  # pragma: no cover
            starts, ends = starts.tolist(), ends.tolist()
        limit = self._ray_batch_limit
        if len(starts) <= limit:
            results = pb.rayTestBatch(starts, ends, numThreads=1, physicsClientId=c)
        else:
            results = []
            for k in range(0, len(starts), limit):
                results.extend(pb.rayTestBatch(starts[k:k + limit], ends[k:k + limit], numThreads=1,
                                               physicsClientId=c))
        count = len(results)
        hit = np.fromiter(map(_FIRST, results), dtype=int, count=count) >= 0   # the body hit, -1: none
        frac = np.fromiter(map(_THIRD, results), dtype=float, count=count)
        shape = (n_robots, self.lidar.beams)
        return list(self.lidar.ranges(hit.reshape(shape), frac.reshape(shape), self._rng_lidar))

    # --- teleport and reset ------------------------------------------------------------------

    def teleport(self, name: str, pose: Pose2D) -> None:
        """Put a robot at ``pose`` at rest, its odometry restarted there (as Gazebo's set_model_state
        moves a TurtleBot3 whose odometry is world-referenced). SpawnError if the pose is not free;
        the robot then stays where it was."""
        r = self._robot(name)
        c = self._cid
        old = pb.getBasePositionAndOrientation(r.body, physicsClientId=c)
        self._place(r, pose)
        pb.performCollisionDetection(physicsClientId=c)
        try:
            self._check_clear(r, pose, "teleported")
        except SpawnError:
            pb.resetBasePositionAndOrientation(r.body, old[0], old[1], physicsClientId=c)
            raise
        angles = tuple(pb.getJointState(r.body, j, physicsClientId=c)[0] for j in r.joints)
        r.odom.reset(pose, angles)
        r.gyro.reset(pose.yaw)
        r.command, r.command_time = (0.0, 0.0), -math.inf
        r.applied, r.applied_command = (math.nan, math.nan), None
        self._drive(r, 0.0, 0.0)

    def _place(self, r: _Robot, pose: Pose2D) -> None:
        c = self._cid
        self._set_link_pose(r, [pose.x, pose.y, 0.0], pb.getQuaternionFromEuler([0, 0, pose.yaw]))
        pb.resetBaseVelocity(r.body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        for j in r.joints:
            angle = pb.getJointState(r.body, j, physicsClientId=c)[0]
            pb.resetJointState(r.body, j, angle, 0.0, physicsClientId=c)

    def reset(self) -> None:
        """Every robot back to its spawn pose at rest, odometry and contact counts restarted.
        Simulated time keeps running (like Gazebo's reset_world), so ROS time never goes back."""
        for r in self._robots:
            self._place(r, r.spawn)
        for r in self._robots:
            angles = tuple(pb.getJointState(r.body, j, physicsClientId=self._cid)[0] for j in r.joints)
            r.odom.reset(r.spawn, angles)
            r.gyro.reset(r.spawn.yaw)
            r.command, r.command_time = (0.0, 0.0), -math.inf
            r.contacts, r.contact_count = frozenset(), 0
            r.applied, r.applied_command = (math.nan, math.nan), None
            r.quiet = None
            self._drive(r, 0.0, 0.0)
        pb.performCollisionDetection(physicsClientId=self._cid)

    # --- lifetime ----------------------------------------------------------------------------

    def close(self) -> None:
        if getattr(self, "_cid", -1) >= 0:
            try:
                pb.disconnect(physicsClientId=self._cid)
            except pb.error:
                pass
            self._cid = -1

    def __enter__(self) -> "Simulator":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):  # pragma: no cover - best effort
        try:
            self.close()
        except Exception:
            pass
