"""The simulator node: the ROS face of ``path_planning.sim`` (messages in, core calls, messages out).

Publishes what a TurtleBot3 in Gazebo gives, per robot ``rX``: ``/rX/odom`` (wheel odometry,
``rX/odom → rX/base_footprint``), ``/rX/scan`` (frame ``rX/base_scan``), ``/rX/joint_states``
(the wheels), ``/rX/imu`` (frame ``rX/imu_link``: the gyro's rate about z and the heading integrated
from it, with the TurtleBot3 Gazebo model's gyro noise; no accelerometer, published at the odometry
rate while something listens), ``/rX/ground_truth`` (in ``map``) and tf ``rX/odom → rX/base_footprint``; plus
``/clock`` and ``map → rX/odom`` (unless ``~publish_map_tf`` is false, when a localization node
such as the mapper publishes it). It also publishes what robot_state_publisher would from the URDF
(which stays on the parameter server as ``/rX/robot_description`` for rviz): the fixed joints
(``rX/base_footprint → rX/base_link → rX/base_scan``, ...) once on the latched ``/tf_static``, and
the wheel links at their joint angles at ``wheel_tf_rate`` (in every third odometry tf message): one
process instead of one per robot, each of which looked its tf_prefix up on the master at every
joint state. ``map → rX/odom`` is *perfect localization*: ground truth composed with the inverse odometry, so ``map → rX/base_footprint`` is
always the true pose (identity while odometry is exact, since odometry starts at the spawn pose).
Subscribes ``/rX/cmd_vel`` (saturated to the Burger's limits; the robot stops after ``cmd_timeout``
without one) and ``/rX/initialpose`` (rviz's 2D Pose Estimate teleports the robot). Service
``~reset`` (std_srvs/Empty) puts every robot back at its spawn pose. ``/clicked_point``
(geometry_msgs/PointStamped, rviz's "Publish Point") drops a box there, as the planners' obstacle
layers do; service ``~add_box`` (path_planning/AddBox, for tests, scripts and the menu) drops one and
answers with its name or why not, then publishes the point on ``/clicked_point`` for the planners. Contacts: ``~contacts``
(diagnostic_msgs/DiagnosticArray, latched, one status per robot with its running count).
At ``rtf`` 0 the loop runs in lockstep with the robots' controllers and with a mapper that reports on
``/rX/scan_mapped`` (std_msgs/Header: the last scan it is done with; ``sim/lockstep.py``); while a
hold lasts over half a second of wall time, ``~holding`` (std_msgs/String) says every half second
whom it waits for, so that nodes on /clock tell a held simulator from a dead one.
"""
from __future__ import annotations

import collections
import sys
import threading
import time
from typing import Dict, Optional, Tuple

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, PoseWithCovarianceStamped, TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, LaserScan
from std_msgs.msg import Header, String
from std_srvs.srv import Empty, EmptyResponse
from tf2_msgs.msg import TFMessage

from path_planning.errors import PathPlanningError, SimError, report
from path_planning.obstacle_layer import CLICKED_BOX_SIZE
try:
    from path_planning.srv import AddBox, AddBoxResponse
except ImportError as exc:   # a checkout newer than its build
    raise ImportError(f"{exc}: the package's services are not built; run `make setup` (the catkin build "
                      "generates them) and source env.sh again") from exc
from path_planning.ros.conversions import set_yaw, stamp_of, yaw_of
from path_planning.ros.faults import init_node
from path_planning.ros.topics import publisher
from path_planning.sim.lockstep import ControllersStart, Lockstep, MapperLockstep, MapperStart, hold
from path_planning.sim.params import SimParams, resolve_paths, robots_to_list
from path_planning.sim.robot import LEFT_JOINT, RIGHT_JOINT, LinkFrame, Pose2D, read_frames
from path_planning.world import load_world

ODOM_COVARIANCE = [1e-3, 0, 0, 0, 0, 0,
                   0, 1e-3, 0, 0, 0, 0,
                   0, 0, 1e6, 0, 0, 0,
                   0, 0, 0, 1e6, 0, 0,
                   0, 0, 0, 0, 1e6, 0,
                   0, 0, 0, 0, 0, 1e-3]


def read_params() -> SimParams:
    """The node's private parameters as a typed SimParams (unknown keys fail)."""
    raw = dict(rospy.get_param("~", {}))
    if "sync_publish" not in raw:
        # Synchronous publishing is ~4x cheaper but lets a stalled subscriber slow the sim once its
        # socket buffers fill: worth it only when the sim runs as fast as it can.
        try:
            raw["sync_publish"] = float(raw.get("rtf", 1.0)) == 0.0
        except (TypeError, ValueError):
            pass   # SimParams names the bad rtf
    return resolve_paths(SimParams.from_dict(raw))


def _transform(name: str, link: LinkFrame, stamp=None) -> TransformStamped:
    """A URDF joint's transform, its links under the robot's tf prefix ``name``."""
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = f"{name}/{link.parent}", f"{name}/{link.child}"
    if stamp is not None:
        t.header.stamp = stamp
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = link.xyz
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = link.rotation
    return t


def _subscribers(pub) -> set:
    """The nodes that ``pub`` sends to: rospy adds a subscriber's connection only after the handshake,
    a moment after the subscriber counts it."""
    return {getattr(c, "endpoint_id", None) for c in list(pub.impl.connections)}


class _RobotIO:
    """Preallocated messages and publishers of one robot (messages are reused: rospy serializes
    synchronously in publish(), in either publishing mode)."""

    def __init__(self, name: str, params: SimParams, lidar, frames):
        self.name = name
        self.odom_frame = f"{name}/odom"
        self.base_frame = f"{name}/base_footprint"
        sync = params.sync_publish
        self.odom_pub = publisher(f"/{name}/odom", Odometry, None if sync else 10)
        self.truth_pub = publisher(f"/{name}/ground_truth", Odometry, None if sync else 10)
        self.joints_pub = publisher(f"/{name}/joint_states", JointState, None if sync else 10)
        self.scan_pub = publisher(f"/{name}/scan", LaserScan, None if sync else 5)
        self.imu_pub = publisher(f"/{name}/imu", Imu, None if sync else 10)
        self.imu = Imu()
        self.imu.header.frame_id = f"{name}/imu_link"
        self.imu.orientation_covariance = [0.0] * 8 + [(params.gyro_bias + params.gyro_noise) ** 2]
        self.imu.angular_velocity_covariance = [0.0] * 8 + [params.gyro_noise ** 2]
        self.imu.linear_acceleration_covariance = [-1.0] + [0.0] * 8   # REP 145: not provided
        self.odom = Odometry()
        self.odom.header.frame_id = self.odom_frame
        self.odom.child_frame_id = self.base_frame
        self.odom.pose.covariance = ODOM_COVARIANCE
        self.odom.twist.covariance = ODOM_COVARIANCE
        self.truth = Odometry()
        self.truth.header.frame_id = params.map_frame
        self.truth.child_frame_id = self.base_frame
        self.joints = JointState()
        self.joints.name = [LEFT_JOINT, RIGHT_JOINT]
        self.scan = LaserScan()
        self.scan.header.frame_id = f"{name}/base_scan"
        self.scan.angle_min = lidar.angle_min
        self.scan.angle_max = lidar.angle_max
        self.scan.angle_increment = lidar.increment
        self.scan.scan_time = 1.0 / params.lidar_rate
        self.scan.range_min = lidar.range_min
        self.scan.range_max = lidar.range_max
        self.tf_odom = TransformStamped()
        self.tf_odom.header.frame_id = self.odom_frame
        self.tf_odom.child_frame_id = self.base_frame
        self.tf_map = TransformStamped()
        self.tf_map.header.frame_id = params.map_frame
        self.tf_map.child_frame_id = self.odom_frame
        self.frames = frames
        self.tf_wheels = [_transform(name, frames.wheel(j, 0.0)) for j in (LEFT_JOINT, RIGHT_JOINT)]

    def transforms(self, map_tf: bool) -> list:
        """The robot's transforms in the shared tf message (filled in place at each odometry tick)."""
        return ([self.tf_map] if map_tf else []) + [self.tf_odom]

    def fill_wheels(self, odom, stamp) -> None:
        """The wheel links' transforms at the odometry sample's joint angles."""
        for tw, joint, angle in zip(self.tf_wheels, (LEFT_JOINT, RIGHT_JOINT), odom.wheel_angles):
            tw.header.stamp = stamp
            r = tw.transform.rotation
            r.x, r.y, r.z, r.w = self.frames.wheel(joint, angle).rotation


class SimNode:
    """Runs the simulator loop in the calling thread; ROS callbacks only queue data for it.

    Per control period (120 Hz of sim time) the loop steps the core and publishes; /clock goes out
    every ``clock_every`` periods (``clock_rate``, 20 Hz: each /clock wakes every sleeping thread of
    every node) and at every scan tick, before the scans stamped with that time; odometry (30 Hz) may
    be stamped up to one /clock period ahead of /clock. All robots' odometry transforms go in one
    TFMessage per odometry tick, their wheels in it too at every ``wheel_every``-th. With
    ``sync_publish`` the sim thread writes each message to its subscribers' sockets itself (rospy's queue_size=None): rospy's queued mode hands every message to a writer thread
    per connection and yields to it (time.sleep(0)), about 100 us per message against 25 us."""

    def __init__(self, params: SimParams, sim):
        self.params = params
        self.sim = sim
        self._lock = threading.Condition()
        # at rtf 0, hold the simulation for driven robots' next commands (sim/lockstep.py)
        self.lockstep = Lockstep(sim.robot_names, params.lockstep_lag) if params.lockstep else None
        # ... and each scan for the mapper to be done with the robot's previous one
        self.mapper_lock = (MapperLockstep(sim.robot_names, 1.0 / params.lidar_rate)
                            if params.mapper_lockstep else None)
        self.mapper_start = (MapperStart(self.mapper_lock, sim.robot_names, self._mapper_listens)
                             if self.mapper_lock is not None and params.await_mapper else None)
        # ... and, after the first odometry, every awaited planner's first command
        self.controllers_start = (ControllersStart(params.await_controllers, self._controller_listens)
                                  if self.lockstep is not None and params.await_controllers else None)
        self._mapper_ids: Dict[str, str] = {}   # per robot: the node that reports on its scans
        self._mapped_subs = {n: rospy.Subscriber(f"/{n}/scan_mapped", Header, self._on_scan_mapped, callback_args=n,
                                                 queue_size=10) for n in sim.robot_names} if self.mapper_lock else {}
        self._commands: Dict[str, Tuple[float, float]] = {}
        self._requests: "collections.deque" = collections.deque()  # append/popleft are thread-safe
        sync = params.sync_publish
        self.clock_pub = publisher("/clock", Clock, None if sync else 10)
        self.tf_pub = publisher("/tf", TFMessage, None if sync else 100)
        self.contacts_pub = rospy.Publisher("~contacts", DiagnosticArray, queue_size=10, latch=True)
        self.holding_pub = rospy.Publisher("~holding", String, queue_size=1)
        frames = read_frames(params.urdf)
        self.io = {n: _RobotIO(n, params, sim.lidar, frames) for n in sim.robot_names}
        # one TFMessage for every robot's map -> odom and odom -> base_footprint, the same with the
        # wheels at every wheel_every-th (one message less to every tf listener), filled in place
        self._tf = TFMessage([t for n in sim.robot_names for t in self.io[n].transforms(params.publish_map_tf)])
        self._tf_wheels = TFMessage(self._tf.transforms + [t for n in sim.robot_names for t in self.io[n].tf_wheels])
        self.wheel_every = max(1, int(round(params.odom_rate / params.wheel_tf_rate)))
        self._odom_ticks = 0
        self.tf_static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.tf_static_pub.publish(TFMessage([_transform(n, link, stamp_of(sim.time))
                                              for n in sim.robot_names for link in frames.fixed]))
        self.clock_every = max(1, int(round(1.0 / (params.clock_rate * sim.period))))
        self._cmd_subs = {n: rospy.Subscriber(f"/{n}/cmd_vel", Twist, self._on_cmd_vel, callback_args=n,
                                              queue_size=1) for n in sim.robot_names}
        for n in sim.robot_names:
            rospy.Subscriber(f"/{n}/initialpose", PoseWithCovarianceStamped, self._on_initialpose,
                             callback_args=n, queue_size=1)
        rospy.Subscriber("/clicked_point", PointStamped, self._on_clicked, queue_size=10)
        self.clicked_pub = rospy.Publisher("/clicked_point", PointStamped, queue_size=10)
        self.reset_srv = rospy.Service("~reset", Empty, self._on_reset)
        self.add_box_srv = rospy.Service("~add_box", AddBox, self._on_add_box)
        self._clock = Clock()
        self.steps = 0
        self._publish_contacts(None, 0.0)
        for line in params.ignored_waits():
            rospy.logwarn("sim: %s", line)
        if self.mapper_lock:
            rospy.loginfo("sim: lockstep with a mapper reporting on /rX/scan_mapped: each scan waits until it is "
                          "done with the robot's previous one (up to %g s of wall time)%s", params.mapper_timeout,
                          "; the first wait until it listens" if self.mapper_start else "")
        rospy.loginfo("sim: %d robot(s) %s in %s (%d walls), rtf %s%s, physics %.0f Hz, odom %.0f Hz "
                      "(wheel tf %.0f Hz), lidar %.0f Hz, /clock %.0f Hz (%s publishing); map -> rX/odom is perfect localization",
                      len(sim.robot_names), robots_to_list(params.robots), sim.world.source,
                      len(sim.world.walls), params.rtf or "max",
                      f" (lockstep: a driven robot holds it {params.lockstep_lag:g} s after its last cmd_vel)"
                      if self.lockstep else "", params.physics_rate, params.odom_rate,
                      params.odom_rate / self.wheel_every, params.lidar_rate, 1.0 / (self.clock_every * sim.period), "synchronous" if sync else "queued")

    # --- callbacks (other threads): hand data over -------------------------------------------

    def _on_cmd_vel(self, msg: Twist, name: str) -> None:
        with self._lock:
            self._commands[name] = (msg.linear.x, msg.angular.z)
            if self.lockstep is not None:
                self.lockstep.command(name, self.sim.time, msg.linear.x, msg.angular.z)
                if self.controllers_start is not None:
                    self.controllers_start.command(name)
                self._lock.notify()

    def _on_scan_mapped(self, msg: Header, name: str) -> None:
        self._mapper_ids.setdefault(name, msg._connection_header.get("callerid", ""))
        with self._lock:
            self.mapper_lock.mapped(name, msg.stamp.to_sec())
            self._lock.notify()

    def _on_initialpose(self, msg: PoseWithCovarianceStamped, name: str) -> None:
        frame = msg.header.frame_id.lstrip("/")
        if frame not in ("", self.params.map_frame):
            rospy.logwarn("%s: initialpose in frame '%s' ignored: give it in '%s'", name, frame,
                          self.params.map_frame)
            return
        p = msg.pose.pose
        self._requests.append(("teleport", name, Pose2D(p.position.x, p.position.y, yaw_of(p.orientation)), None))

    def _on_clicked(self, msg: PointStamped) -> None:
        if msg._connection_header.get("callerid") == rospy.get_name():
            return   # ~add_box's announcement of a box already placed
        frame = msg.header.frame_id.lstrip("/")
        if frame not in ("", self.params.map_frame):
            rospy.logwarn("sim: clicked point in frame '%s' ignored: give it in '%s'", frame, self.params.map_frame)
            return
        self._requests.append(("box", None, (msg.point.x, msg.point.y), None))

    def _on_add_box(self, req):
        done, out = threading.Event(), {}
        self._requests.append(("box", None, (req.x, req.y), (done, out)))
        if not done.wait(10.0):
            return AddBoxResponse(False, "", "the simulator did not step within 10 s (wall)")
        if "error" in out:
            return AddBoxResponse(False, "", out["error"])
        msg = PointStamped()
        msg.header.frame_id = self.params.map_frame
        msg.header.stamp = rospy.Time.now()
        msg.point.x, msg.point.y = req.x, req.y
        self.clicked_pub.publish(msg)
        return AddBoxResponse(True, out["name"], "")

    def _on_reset(self, _req):
        done = threading.Event()
        self._requests.append(("reset", None, None, done))
        if not done.wait(10.0):
            rospy.logwarn("sim: reset not done within 10 s")
        return EmptyResponse()

    # --- main loop --------------------------------------------------------------------------

    def _handle_requests(self) -> None:
        while self._requests:
            kind, name, pose, done = self._requests.popleft()
            if kind == "teleport":
                try:
                    self.sim.teleport(name, pose)
                    with self._lock:
                        self._commands.pop(name, None)
                    rospy.loginfo("%s: teleported to (%.3f, %.3f, %.3f)", name, pose.x, pose.y, pose.yaw)
                except SimError as exc:
                    rospy.logwarn("%s: teleport refused: %s", name, exc)
            elif kind == "box":
                reply = {} if done is None else done[1]
                try:
                    reply["name"] = self.sim.add_box(pose[0], pose[1], CLICKED_BOX_SIZE)
                    rospy.loginfo("sim: %s dropped at (%.2f, %.2f), %.2f m square", reply["name"], pose[0],
                                  pose[1], CLICKED_BOX_SIZE)
                except SimError as exc:
                    reply["error"] = str(exc)
                    rospy.logwarn("sim: %s", exc)
                if done is not None:
                    done[0].set()
            elif kind == "reset":
                self.sim.reset()
                with self._lock:
                    self._commands.clear()
                    for n in self.sim.robot_names if self.lockstep else ():
                        self.lockstep.release(n)
                self._publish_contacts(None, self.sim.time)
                rospy.loginfo("sim: reset, every robot back at its spawn pose")
                done.set()

    def spin(self) -> None:
        p = self.params
        if self.controllers_start is not None:
            rospy.loginfo("sim: waiting for the controllers of %s before the first step",
                          ", ".join(self.controllers_start.names))
            self._wait_start(self.controllers_start, self.sim.time)
            self.controllers_start.stepped = True
            if not p.publish_map_tf:   # their poses need a localization node, which needs the simulation to run
                rospy.loginfo("sim: map -> rX/odom comes from a localization node: no hold for the first commands")
                self.controllers_start = None
        wall0, sim0 = time.perf_counter(), self.sim.time
        while not rospy.is_shutdown():
            if self._requests:
                self._handle_requests()
            commands = None
            if self._commands:
                with self._lock:
                    commands, self._commands = self._commands, {}
            state = self.sim.step(commands)
            self.steps += 1
            if self.mapper_lock is not None and state.scan_tick:
                self._hold_mapper(state.time)
            self.publish(state)
            if self.controllers_start is not None and state.odom_tick:
                self._hold_start(state.time)
            if self.lockstep is not None:
                self._hold(state.time)
            elif p.rtf > 0:
                ahead = (wall0 + (state.time - sim0) / p.rtf) - time.perf_counter()
                if ahead > 0:
                    time.sleep(ahead)
                elif ahead < -0.2:  # cannot keep up: run as fast as possible, do not burst later
                    wall0, sim0 = time.perf_counter(), state.time

    def _mapper_listens(self, name: str) -> bool:
        """Whether ``name``'s first scan and its transform would reach the mapper: no node reports on
        its scans (none maps it), or the one that does is among the connections of the scan's and
        /tf's publishers (rospy adds a subscriber there only after the handshake, a moment after the
        subscriber counts the connection: a mapper starting under load missed a robot's first two
        scans, or the first scan's transform)."""
        if self._mapped_subs[name].get_num_connections() == 0:
            return True
        mapper = self._mapper_ids.get(name)
        return mapper is not None and all(mapper in _subscribers(pub) for pub in (self.io[name].scan_pub, self.tf_pub))

    def _hold(self, t: float) -> None:
        """Lockstep: wait until no driven robot's command is overdue at sim time ``t`` (the clock has
        told its controller that ``t`` came), its controller left, or the wait timed out."""
        with self._lock:
            late = self.lockstep.late(t)
        if not late:
            return
        self._publish_clock(t)
        self._wait(self.lockstep, t, self.params.lockstep_timeout, lambda n: self._cmd_subs[n].get_num_connections() > 0)

    def _hold_start(self, t: float) -> None:
        """Once, after the first odometry (the planners need a pose): hold sim time ``t`` until every
        awaited controller has sent its first command, so that no robot sets off at a sim time the
        host's speed decides."""
        start = self.controllers_start
        rospy.loginfo("sim: holding at t=%.3f s until the first cmd_vel of %s", t, ", ".join(start.names))
        self._publish_clock(t)
        self._wait_start(start, t)
        self.controllers_start = None

    def _wait_start(self, start: ControllersStart, t: float) -> None:
        """Hold sim time ``t`` for ``start``, serving requests (a box, a reset) meanwhile."""
        while not rospy.is_shutdown():
            with self._lock:
                if not start.late(t):
                    return
            self._handle_requests()
            self._wait(start, t, self.params.controllers_timeout, lambda n: True)

    def _controller_listens(self, name: str) -> bool:
        """Whether a node publishes ``name``'s cmd_vel (after the handshake: its caller id is known)
        and is among the connections of /tf's publisher, so the first pose reaches it."""
        tf_to = _subscribers(self.tf_pub)
        return any(getattr(c, "callerid_pub", None) in tf_to for c in list(self._cmd_subs[name].impl.connections))

    def _hold_mapper(self, t: float) -> None:
        """Lockstep with the mapper: before the scans at sim time ``t`` go out, wait until it is done
        with each robot's previous one (/clock says ``t`` first, so a tf lookup waiting in sim time
        ends), then record them as sent (before they are: a fast reply is not lost)."""
        if self.mapper_start is not None:   # the first scans: once the mapper listens
            start, self.mapper_start = self.mapper_start, None
            self._publish_clock(t)
            self._wait(start, t, self.params.mapper_timeout, lambda n: True)
        with self._lock:
            late = self.mapper_lock.late(t)
        if late:
            self._publish_clock(t)
            self._wait(self.mapper_lock, t, self.params.mapper_timeout,
                       lambda n: self._mapped_subs[n].get_num_connections() > 0)
        with self._lock:
            for n in self.sim.robot_names:
                self.mapper_lock.published(n, t)

    def _wait(self, who, t: float, timeout: float, connected) -> None:
        """``lockstep.hold`` for ``who`` at sim time ``t``: interrupted by a request or shutdown,
        timeouts warned, a long hold told on ~holding."""
        hold(who, t, self._lock, timeout, connected, stop=lambda: rospy.is_shutdown() or bool(self._requests),
             warn=lambda s: rospy.logwarn("sim: %s", s), beat=lambda s: self._beat(t, s))

    def _beat(self, t: float, waiting_for: str) -> None:
        """A long hold goes on: say so on ~holding, so that nodes on /clock do not take the
        simulator for dead (faults.TimeGuard)."""
        self.holding_pub.publish(String(f"sim time held at t={t:.2f} s, waiting for {waiting_for}"))

    def _publish_clock(self, t: float):
        """Publish /clock at ``t`` unless it already says so; the stamp."""
        stamp = stamp_of(t)
        if self._clock.clock != stamp:
            self._clock.clock = stamp
            self.clock_pub.publish(self._clock)
        return stamp

    def publish(self, state) -> None:
        t = state.time
        stamp = stamp_of(t) if state.odom_tick or state.scan_tick else None
        if state.scan_tick or self.steps % self.clock_every == 0 or self.steps == 1:
            self._publish_clock(t)  # first at one control period: never time 0
        if state.odom_tick:
            for r in state.robots:
                self._publish_odom(r, stamp)
            if self._odom_ticks % self.wheel_every == 0:
                for r in state.robots:
                    self.io[r.name].fill_wheels(r.odom, stamp)
                self.tf_pub.publish(self._tf_wheels)
            else:
                self.tf_pub.publish(self._tf)
            self._odom_ticks += 1
        if state.scan_tick:
            for r in state.robots:
                io = self.io[r.name]
                io.scan.header.stamp = stamp
                io.scan.ranges = r.scan.tolist()
                io.scan_pub.publish(io.scan)
        if state.contacts_updated:  # a contact began or ended
            self._publish_contacts(state, t)

    def _publish_odom(self, r, stamp) -> None:
        """Fill and publish the robot's odom, ground truth and joint states; fill its odometry
        transforms (published by ``publish`` in the one TFMessage)."""
        io = self.io[r.name]
        o, g = r.odom, r.truth
        m = io.odom
        m.header.stamp = stamp
        m.pose.pose.position.x, m.pose.pose.position.y = o.pose.x, o.pose.y
        set_yaw(m.pose.pose.orientation, o.pose.yaw)
        m.twist.twist.linear.x, m.twist.twist.angular.z = o.v, o.w
        io.odom_pub.publish(m)
        m = io.truth
        m.header.stamp = stamp
        m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z = g.pose.x, g.pose.y, g.z
        set_yaw(m.pose.pose.orientation, g.pose.yaw)
        m.twist.twist.linear.x, m.twist.twist.angular.z = g.v, g.w
        io.truth_pub.publish(m)
        j = io.joints
        j.header.stamp = stamp
        j.position = list(o.wheel_angles)
        j.velocity = list(o.wheel_speeds)
        io.joints_pub.publish(j)
        if io.imu_pub.get_num_connections():   # built only for a listener (the mapper): 8 robots at 30 Hz
            m = io.imu
            m.header.stamp = stamp
            set_yaw(m.orientation, r.imu.heading)
            m.angular_velocity.z = r.imu.rate
            io.imu_pub.publish(m)
        tf = io.tf_odom
        tf.header.stamp = stamp
        tf.transform.translation.x, tf.transform.translation.y = o.pose.x, o.pose.y
        set_yaw(tf.transform.rotation, o.pose.yaw)
        corr = g.pose.compose(o.pose.inverse())  # perfect localization: map -> odom
        tm = io.tf_map
        tm.header.stamp = stamp
        tm.transform.translation.x, tm.transform.translation.y = corr.x, corr.y
        set_yaw(tm.transform.rotation, corr.yaw)

    # --- contacts ---------------------------------------------------------------------------

    def _publish_contacts(self, state, t: float) -> None:
        msg = DiagnosticArray()
        msg.header.stamp = stamp_of(t)
        for name in self.sim.robot_names:
            r = state.robot(name) if state is not None else None
            contacts = r.contacts if r is not None else frozenset()
            count = r.contact_count if r is not None else 0
            listed = ", ".join(sorted(str(c) for c in contacts))
            st = DiagnosticStatus(level=DiagnosticStatus.WARN if contacts else DiagnosticStatus.OK,
                                  name=name, hardware_id=name,
                                  message=f"touching {listed}" if contacts else "no contact")
            st.values = [KeyValue("count", str(count)), KeyValue("touching", listed)]
            msg.status.append(st)
            for c in (r.new_contacts if r is not None else ()):
                rospy.logwarn("%s: contact with %s %s at t=%.2f s (%d so far)", name, c.kind, c.name, t, count)
        self.contacts_pub.publish(msg)


def main(argv=None) -> None:
    init_node("sim", argv=argv)
    try:
        params = read_params()
        from path_planning.sim.simulator import Simulator  # pybullet loads here
        sim = Simulator(params, load_world(params.world, warn=rospy.logwarn))
    except PathPlanningError as exc:
        sys.exit(report("sim", exc, rospy.logfatal))
    except ImportError as exc:
        rospy.logfatal("sim: %s (pybullet comes with the package's venv: make setup; source env.sh)", exc)
        sys.exit(1)
    try:
        SimNode(params, sim).spin()
    finally:
        sim.close()
