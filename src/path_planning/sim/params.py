"""Typed simulator parameters: launch args → rosparam → ``SimParams.from_dict`` → the core.

A misspelt key or a value of the wrong type fails at start-up with a message naming it.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields, replace
from typing import Any, Mapping, Optional, Sequence, Tuple

from path_planning.errors import ParamError


_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class RobotSpec:
    """One robot: its name (namespace and tf prefix) and spawn pose in the world frame."""

    name: str
    x: float = 0.0    # m
    y: float = 0.0    # m
    yaw: float = 0.0  # rad, counter-clockwise from +x


DEFAULT_ROBOTS = (RobotSpec("r1", 0.0, 0.0, 0.0), RobotSpec("r2", 2.11, 2.44, 0.0))  # the thesis launch


@dataclass(frozen=True)
class SimParams:
    """Everything the simulator and its node need. Units in the comments."""

    world: str = ""                       # SDF .world file ("" = the package's worlds/mundo.world)
    urdf: str = ""                        # robot URDF ("" = the package's urdf/turtlebot3_burger.urdf)
    robots: Tuple[RobotSpec, ...] = DEFAULT_ROBOTS
    seed: int = 0                         # seeds the sensor and odometry noise
    rtf: float = 1.0                      # real-time factor the node paces to; 0 = as fast as possible
                                          #   (in lockstep with the robots' controllers)
    lockstep_lag: float = 0.11            # s of sim time: at rtf 0, a driven robot holds the simulation this
                                          #   long after its last cmd_vel until the next (sim/lockstep.py); 0: off.
                                          #   Just over two 20 Hz control periods: 0.06 held it at nearly every
                                          #   /clock, a fifth slower with two robots and a quarter with eight,
                                          #   for the same determinism (bench/results/determinism.md)
    lockstep_timeout: float = 2.0         # s of wall time: a hold longer than this doubles that robot's lag
    mapper_timeout: float = 30.0          # s of wall time: at rtf 0 each scan waits until a mapper that reports
                                          #   on /rX/scan_mapped is done with that robot's previous one (a
                                          #   relocalization takes seconds); longer, the simulator runs on for
                                          #   that robot until the mapper catches up (warned); 0 (or lockstep_lag 0): never wait for it
    await_mapper: bool = False            # at rtf 0 with the mapper wait on: a mapper is on its way (mapping.launch);
                                          #   the first scans wait until it listens (up to mapper_timeout)
    await_controllers: Tuple[str, ...] = ()  # at rtf 0 with lockstep on: robots whose controllers (planners) are
                                          #   on their way; after the first odometry the simulation holds until
                                          #   each has sent its first command (sim/lockstep.py ControllersStart;
                                          #   that hold only with publish_map_tf: else a localization node must
                                          #   see the simulation run before the planners have a pose)
    controllers_timeout: float = 60.0     # s of wall time that start waits at most
    gui: bool = False                     # open the pybullet window instead of DIRECT mode
    physics_rate: float = 120.0           # Hz, physics steps per simulated second (240 Hz cost the core 36 % more
                                          #   CPU with 8 robots for the same contacts: bench/results/determinism.md)
    solver_iterations: int = 20           # pybullet constraint solver iterations per step
    cone_friction: bool = False           # pybullet's friction cone; false: the friction pyramid (two independent
                                          #   directions per contact), ODE's and so Gazebo's default model: 40 %
                                          #   less physics CPU, and the tyres slip less (noise-free odometry after
                                          #   120 s of random driving: 2.5-6 cm and 0.1-0.5 deg off, against
                                          #   9-13 cm and 2.6-10.5 deg with the cone)
    odom_rate: float = 30.0               # Hz: odometry, ground truth, joint states, tf
    wheel_tf_rate: float = 10.0           # Hz: the wheel links' tf (ROS layer only: rviz's wheels turning),
                                          #   in the odometry tf message of every odom_rate/wheel_tf_rate-th
                                          #   tick (rounded): every planner takes in every robot's tf
    lidar_rate: float = 5.0               # Hz: LDS-01 scans
    step_rate: float = 120.0              # Hz: control periods (step() calls, /clock); physics_rate/step_rate
                                          #   physics steps each, rounded
    lidar_beams: int = 360                # beams per scan, 360/beams degrees apart, beam 0 forward
    lidar_range_min: float = 0.12         # m
    lidar_range_max: float = 3.5          # m; nothing within range reads inf
    lidar_noise: float = 0.0              # m, std of Gaussian noise on each hit
    odom_noise: float = 0.0               # std of the relative error of each wheel increment (slip)
    gyro_noise: float = 2e-4              # rad/s, std of the IMU gyro's white noise per sample (odom_rate) ...
    gyro_bias: float = 7.5e-6             # rad/s, ... its constant bias, drawn once with a random sign ...
    gyro_bias_std: float = 8e-7           # rad/s, ... from N(gyro_bias, gyro_bias_std): the TurtleBot3
                                          #   Gazebo model's IMU noise (turtlebot3_burger.gazebo.xacro)
    max_linear: float = 0.22              # m/s, the Burger's limit; commands are saturated to it
    max_angular: float = 2.84             # rad/s
    cmd_timeout: float = 0.5              # s of sim time without a command before the robot stops
    wheel_torque: float = 1.0             # N m, the wheel motors' torque limit (Dynamixel XL430 stall)
    wheel_friction: float = 1.0           # tyre-floor friction coefficient
    wheel_acceleration: float = 20.0      # rad/s^2, the wheel motors' acceleration ramp (0.66 m/s^2 at the
                                          #   tyre: a step at the stall torque spins the tyres, 10 % odometry drift)
    map_frame: str = "map"                # the shared world frame (ROS layer only)
    publish_map_tf: bool = True           # ROS layer only: publish map -> rX/odom (perfect localization);
                                          #   false when a localization node (the mapper) publishes it
    clock_rate: float = 20.0              # Hz of sim time: /clock (ROS layer only), the controllers' rate (every
                                          #   node wakes at each /clock); a whole number of control periods apart
                                          #   (rounded), and also at every scan tick (not at odometry ticks:
                                          #   odometry may be stamped ahead of /clock by up to one period)
    sync_publish: bool = True             # ROS layer only: publish from the sim loop itself (rospy
                                          #   queue_size=None: no writer-thread hand-off per message, 4x cheaper);
                                          #   false: rospy's queued publishers (a stalled subscriber only loses
                                          #   messages instead of slowing the sim once its socket buffers fill);
                                          #   the node defaults it to (rtf == 0) when the param is not set

    def __post_init__(self):
        for name in ("physics_rate", "odom_rate", "lidar_rate", "step_rate", "clock_rate", "lidar_range_min",
                     "lidar_range_max", "max_linear", "max_angular", "cmd_timeout", "wheel_torque",
                     "wheel_acceleration", "lockstep_timeout", "wheel_tf_rate"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ParamError(f"parameter '{name}' must be a positive number, got {v!r}")
        for name in ("rtf", "lidar_noise", "odom_noise", "gyro_noise", "gyro_bias", "gyro_bias_std", "wheel_friction",
                     "lockstep_lag", "mapper_timeout", "controllers_timeout"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ParamError(f"parameter '{name}' must be a number >= 0, got {v!r}")
        if self.lidar_range_min >= self.lidar_range_max:
            raise ParamError(f"lidar_range_min {self.lidar_range_min} must be below lidar_range_max {self.lidar_range_max}")
        if self.lidar_beams < 1:
            raise ParamError(f"parameter 'lidar_beams' must be >= 1, got {self.lidar_beams}")
        if self.solver_iterations < 1:
            raise ParamError(f"parameter 'solver_iterations' must be >= 1, got {self.solver_iterations}")
        for rate in ("odom_rate", "lidar_rate", "step_rate"):
            if getattr(self, rate) > self.physics_rate:
                raise ParamError(f"parameter '{rate}' {getattr(self, rate)} Hz exceeds physics_rate {self.physics_rate} Hz")
        if self.wheel_tf_rate > self.odom_rate:
            raise ParamError(f"parameter 'wheel_tf_rate' {self.wheel_tf_rate} Hz exceeds odom_rate {self.odom_rate} Hz")
        if self.clock_rate > self.step_rate:
            raise ParamError(f"parameter 'clock_rate' {self.clock_rate} Hz exceeds step_rate {self.step_rate} Hz")
        if not self.robots:
            raise ParamError("parameter 'robots' is empty: give at least one {name, x, y, yaw}")
        seen = set()
        for r in self.robots:
            if not _NAME_RE.match(r.name):
                raise ParamError(f"robot name '{r.name}' must be a ROS name: a letter, then letters, digits or _")
            if r.name in seen:
                raise ParamError(f"robot name '{r.name}' appears twice in 'robots'")
            if not all(math.isfinite(v) for v in (r.x, r.y, r.yaw)):
                raise ParamError(f"robot '{r.name}' spawn pose ({r.x}, {r.y}, {r.yaw}) is not finite")
            seen.add(r.name)
        unknown = [n for n in self.await_controllers if n not in seen]
        if unknown:
            raise ParamError(f"parameter 'await_controllers' names {', '.join(unknown)}, not among the robots "
                             f"({', '.join(r.name for r in self.robots)})")

    @property
    def dt(self) -> float:
        """Physics step, s."""
        return 1.0 / self.physics_rate

    @property
    def lockstep(self) -> bool:
        """Whether the simulation holds for the robots' controllers (rtf 0 with a lockstep lag)."""
        return self.rtf == 0 and self.lockstep_lag > 0

    @property
    def mapper_lockstep(self) -> bool:
        """Whether, in lockstep, each scan also waits for a mapper reporting on /rX/scan_mapped."""
        return self.lockstep and self.mapper_timeout > 0

    def ignored_waits(self) -> Tuple[str, ...]:
        """The start waits that are set but cannot apply, one line each (for a warning): both need
        lockstep, ``await_mapper`` the mapper's lockstep too."""
        why = "" if self.lockstep else (f"rtf is {self.rtf:g}, not 0" if self.rtf != 0 else "lockstep_lag is 0")
        out = []
        if self.await_controllers and not self.lockstep:
            out.append(f"await_controllers ({', '.join(self.await_controllers)}) is ignored: {why}, so the "
                       f"simulation does not hold for the planners' first commands")
        if self.await_mapper and not self.mapper_lockstep:
            out.append(f"await_mapper is ignored: {why or 'mapper_timeout is 0'}, so the first scans do not wait "
                       f"for a mapper")
        return tuple(out)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "SimParams":
        """Build from a flat mapping (the node's private rosparams). Unknown keys raise ParamError."""
        known = {f.name: f for f in fields(cls)}
        unknown = sorted(set(d) - set(known))
        if unknown:
            raise ParamError(f"unknown parameter(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
        kwargs = {}
        defaults = cls()
        for key, value in d.items():
            if key == "robots":
                kwargs[key] = parse_robots(value)
                continue
            if key == "await_controllers":
                kwargs[key] = parse_names(key, value)
                continue
            kwargs[key] = _coerce(key, value, type(getattr(defaults, key)))
        return cls(**kwargs)


def _coerce(key: str, value: Any, typ: type) -> Any:
    if typ is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false"):
            return value.lower() == "true"
        raise ParamError(f"parameter '{key}' must be true or false, got {value!r}")
    if typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParamError(f"parameter '{key}' must be an integer, got {value!r}")
        return value
    if typ is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParamError(f"parameter '{key}' must be a number, got {value!r}")
        return float(value)
    if typ is str:
        if not isinstance(value, str):
            raise ParamError(f"parameter '{key}' must be a string, got {value!r}")
        return value
    raise ParamError(f"parameter '{key}' has an unsupported type")  # pragma: no cover


def parse_robots(value: Any) -> Tuple[RobotSpec, ...]:
    """``[{name: r1, x: 0, y: 0, yaw: 0}, ...]`` → RobotSpecs (x, y, yaw default to 0)."""
    if not isinstance(value, Sequence) or isinstance(value, str):
        raise ParamError(f"parameter 'robots' must be a list of {{name, x, y, yaw}}, got {value!r}")
    out = []
    for i, item in enumerate(value):
        if not isinstance(item, Mapping) or "name" not in item:
            raise ParamError(f"robots[{i}] must be a mapping with a 'name' (and x, y, yaw), got {item!r}")
        extra = sorted(set(item) - {"name", "x", "y", "yaw"})
        if extra:
            raise ParamError(f"robots[{i}] ('{item['name']}'): unknown key(s) {', '.join(map(str, extra))}; use name, x, y, yaw")
        vals = {}
        for k in ("x", "y", "yaw"):
            v = item.get(k, 0.0)
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ParamError(f"robots[{i}] ('{item['name']}'): {k} must be a number, got {v!r}")
            vals[k] = float(v)
        out.append(RobotSpec(name=str(item["name"]), **vals))
    return tuple(out)


def parse_names(key: str, value: Any) -> Tuple[str, ...]:
    """Robot names as a list, or one string of them apart by spaces or commas ("" = none)."""
    if isinstance(value, str):
        return tuple(n for n in value.replace(",", " ").split() if n)
    if isinstance(value, Sequence) and all(isinstance(n, str) for n in value):
        return tuple(value)
    raise ParamError(f"parameter '{key}' must be robot names (a list, or one string apart by spaces), got {value!r}")


def robots_to_list(robots: Sequence[RobotSpec]) -> list:
    """The inverse of ``parse_robots`` (for rosparam and logs)."""
    return [{"name": r.name, "x": r.x, "y": r.y, "yaw": r.yaw} for r in robots]


def resolve_paths(params: SimParams, package_root: Optional[str] = None) -> SimParams:
    """Fill empty ``world``/``urdf`` with the package's defaults."""
    import os

    from path_planning.world import package_root as _root

    root = package_root or _root()
    world = params.world or os.path.join(root, "worlds", "mundo.world")
    urdf = params.urdf or os.path.join(root, "urdf", "turtlebot3_burger.urdf")
    return replace(params, world=world, urdf=urdf)
