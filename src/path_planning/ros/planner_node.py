"""The per-robot planner node: plan from where the robot is, show it in Rviz, drive it there.

One process per robot namespace (``/r1``, ``/r2``): the thesis found that two robots in one process
interfered. Everything it computes comes from :class:`path_planning.mission.Mission`; this node
reads params, poses (tf ``map → rX/base_footprint``) and goals, and publishes markers, the path,
``cmd_vel`` and the results.

Topics (relative to the robot namespace): the ``move_base`` action and ``move_base/make_plan``
service (:mod:`path_planning.ros.move_base_server`); sub ``move_base_simple/goal`` (rviz 2D Nav Goal),
``/rY/planner/reserved`` of every peer; pub ``planner/markers`` (MarkerArray), ``plan``
(nav_msgs/Path, latched), ``planner/reserved`` (nav_msgs/Path: the remaining path, or the parked
position; when it changes and every ``fleet_peers.HEARTBEAT`` s), ``planner/result`` (std_msgs/String holding JSON, latched), ``cmd_vel``.
"""
from __future__ import annotations

import difflib
import json
import os
import sys
import threading
import time
from typing import List, Optional

import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from nav_msgs.msg import Path
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from path_planning.control import ControllerParams
from path_planning.coordination import CoordinationParams
from path_planning.metrics import append_csv
from path_planning.errors import ParamError, PathPlanningError, report
from path_planning.geometry import quaternion_to_yaw
from path_planning.latest_tree import LatestTree
from path_planning.mission import Event, Mission, State, Tick
from path_planning.obstacle_layer import ObstacleLayerParams
from path_planning.params import PlannerParams, load_params
from path_planning.planners import registry
from path_planning.planners.result import PlanResult
from path_planning.ros import markers as mk
from path_planning.ros.conversions import path_msg, pose2d_of
from path_planning.ros.faults import TimeGuard, init_node
from path_planning.ros.fleet_peers import HEARTBEAT, FleetPeers, fleet_robots
from path_planning.ros.map_source import MapSource
from path_planning.ros.move_base_server import MoveBaseServer
from path_planning.ros.sim_rate import SimRate
from path_planning.ros.topics import publisher
from path_planning.watchdog import WatchdogParams
from path_planning.world import build_world, package_root, parse_bounds

# flat private params the node reads: the shared ones and every registered planner's (routed to the chosen one)
PLANNER_KEYS = tuple(dict.fromkeys(PlannerParams.shared_names() + [n for m in registry.modules() for n in m.Params.names()]))
# Every private parameter the node (and its move_base server and map source) reads: any other key is a typo.
NODE_KEYS = ("robot", "frame_id", "robots", "priority", "obstacles", "visualize_growth", "run_id", "results_dir",
             "contacts_topic", "world", "controller", "retries", "goal", "params_file", "planner", "goal_timeout",
             "map_source", "map_topic", "allow_unknown", "replan_slack", "bounds", "colour", "watchdog",
             "obstacle_layer")

_LATEST = rospy.Time(0)
TF_STALE = 3.0   # s of sim time: an older transform is stale (its publisher stopped; at rtf 0 the sim
                 # runs 20x real time, so a loaded planner can lag 1 s of sim time)
FRESH_WAIT = 0.25   # s of wall time a tick waits at most for its odometry transform to catch up with /clock


class _TfListener(tf2_ros.TransformListener):
    """A TransformListener that also keeps every frame's latest link in a :class:`LatestTree` (the
    latest poses, without a tf2 lookup each) and sets ``arrived`` after each /tf message is in, so a
    tick waiting for its odometry wakes when it comes instead of polling."""

    def __init__(self, buffer):
        self.arrived = threading.Event()
        self.latest = LatestTree()
        super().__init__(buffer)

    def _keep(self, data, static: bool):
        put = self.latest.set
        for t in data.transforms:
            tr, q = t.transform.translation, t.transform.rotation
            put(t.header.frame_id, t.child_frame_id, None if static else t.header.stamp.to_sec(),
                (tr.x, tr.y, quaternion_to_yaw(q.x, q.y, q.z, q.w)))

    def check_for_reset(self):
        """tf2's: a jump back in time clears the buffer; the tree too."""
        with self.last_update_lock:
            jumped = rospy.Time.now() < self.last_update
        super().check_for_reset()
        if jumped:
            self.latest.clear()

    def callback(self, data):
        super().callback(data)
        self._keep(data, static=False)
        self.arrived.set()

    def static_callback(self, data):
        super().static_callback(data)
        self._keep(data, static=True)


class PlannerNode:
    def __init__(self):
        ns = rospy.get_namespace().strip("/")
        self.robot = rospy.get_param("~robot", ns)
        if not self.robot:
            raise ParamError("planner: no robot name: run the node in the robot's namespace (ns=\"r1\") or set ~robot")
        self.frame = rospy.get_param("~frame_id", "map")
        self._check_keys()
        self.robots: List[str] = fleet_robots(self.robot)
        self.priority = int(rospy.get_param("~priority", self.robots.index(self.robot)))
        self.obstacles = str(rospy.get_param("~obstacles", "prueba1"))
        self.visualize_growth = bool(rospy.get_param("~visualize_growth", False))
        self.run_id = str(rospy.get_param("~run_id", "") or time.strftime("%Y%m%d-%H%M%S"))
        results_dir = rospy.get_param("~results_dir", "") or os.path.join(package_root(), "results")
        self.csv_path = os.path.join(results_dir, "runs.csv")
        self.contacts_topic = rospy.get_param("~contacts_topic", "/sim/contacts")

        self.params = self._planner_params()
        colour = rospy.get_param("~colour", None)
        if colour is not None:
            if not (isinstance(colour, list) and len(colour) == 3 and all(isinstance(c, (int, float)) and 0 <= c <= 1
                                                                        for c in colour)):
                raise ConfigError(f"~colour={colour!r} must be [r, g, b] in [0, 1]")
            mk.set_robot_colour(self.robot, colour)
        world, oset = build_world(rospy.get_param("~world", "") or None, self.obstacles,
                                  bounds=parse_bounds(rospy.get_param("~bounds", "")), warn=rospy.logwarn)
        if oset.region is not None and self.params.region is None:
            self.params = PlannerParams.from_dict({"region": list(oset.region)}, base=self.params)
        self.world = world
        ctrl = rospy.get_param("~controller", {}) or {}
        try:
            controller = ControllerParams.from_dict(ctrl) if ctrl else ControllerParams()
        except ValueError as exc:
            raise ParamError(f"~controller: {exc}") from None
        try:
            watchdog = WatchdogParams.from_mapping(rospy.get_param("~watchdog", {}) or {})
            layer = ObstacleLayerParams.from_mapping(rospy.get_param("~obstacle_layer", {}) or {})
        except (ValueError, TypeError) as exc:
            raise ParamError(str(exc)) from None
        self.mission = Mission(self.robot, world, self.params, priority=self.priority,
                               controller=controller, coordination=CoordinationParams(),
                               retries=int(rospy.get_param("~retries", 2)),
                               log=lambda s: rospy.loginfo(s), watchdog=watchdog, layer=layer)
        self.rate_hz = controller.rate
        self.base_frame = f"{self.robot}/base_footprint"
        self._stale_ticks = 0

        self.goal_param = rospy.get_param("~goal", None)
        if self.goal_param not in (None, "", [], "none"):   # "none": roslaunch drops an empty name:=
            self.goal_param = self._parse_goal(self.goal_param)
        else:
            self.goal_param = None

        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(10.0))
        self.tf_listener = _TfListener(self.tf_buffer)
        self.pub_markers = rospy.Publisher("planner/markers", MarkerArray, queue_size=2, latch=True)
        self.pub_plan = rospy.Publisher("plan", Path, queue_size=1, latch=True)
        self.pub_reserved = rospy.Publisher("planner/reserved", Path, queue_size=1, latch=True)
        self.pub_result = rospy.Publisher("planner/result", String, queue_size=1, latch=True)
        # written in publish(): no hand-off to a writer thread (in lockstep the simulator waits for it)
        self.pub_cmd = publisher("cmd_vel", Twist, None)
        self.contacts_at_start = None
        self.contacts = 0
        self._contacts_before = 0
        self._goal_lock = threading.Lock()
        self._growth, self._next_frame = None, 0.0
        self._pending_goal = None
        self._scan = None
        self._clicked: List[np.ndarray] = []
        rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=1)
        rospy.Subscriber("/clicked_point", PointStamped, self._on_clicked, queue_size=10)
        self.fleet = FleetPeers(self.robot, self.robots, self.priority, self.pose_of)
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self._on_goal, queue_size=1)
        rospy.Subscriber(self.contacts_topic, DiagnosticArray, self._on_contacts, queue_size=10)
        self.map_source = MapSource(self)
        self._publish_world()
        self.move_base = MoveBaseServer(self)
        rospy.loginfo("%s %s: world %s + obstacles '%s' (%d boxes), priority %d of %s", self.robot,
                      self.params.algorithm, os.path.basename(world.source), self.obstacles, len(world.boxes),
                      self.priority, self.robots)

    # -- parameters --------------------------------------------------------------------------------------
    def _check_keys(self):
        for key in rospy.get_param("~", {}):
            if key not in NODE_KEYS + PLANNER_KEYS:
                near = difflib.get_close_matches(key, NODE_KEYS + PLANNER_KEYS, n=1)
                raise ParamError(f"unknown parameter ~{key}" + (f"; did you mean ~{near[0]}?" if near else
                                                                 f"; known: {', '.join(NODE_KEYS + PLANNER_KEYS)}"))

    def _planner_params(self) -> PlannerParams:
        """``~params_file`` (default params/planner.yaml), then the ``~planner`` dict (the fleet
        file's), then the flat launch-arg overrides; every unknown key is an error."""
        path = rospy.get_param("~params_file", "") or None
        base = load_params(path)
        base = PlannerParams.from_dict(rospy.get_param("~planner", None) or {}, base=base)
        overrides = {k: rospy.get_param("~" + k) for k in PLANNER_KEYS if rospy.has_param("~" + k)}
        if overrides.get("seed") in ("", "none", "None"):
            overrides["seed"] = None
        params, foreign = base.split_overrides(**overrides)
        for key, owners in foreign.items():
            rospy.logwarn("%s: ~%s=%r not used: %s has no parameter '%s' (it is one of %s)", self.robot, key,
                          overrides[key], params.algorithm, key, ", ".join(owners))
        return params

    def _parse_goal(self, value) -> np.ndarray:
        if isinstance(value, str):
            value = [v for v in value.replace(",", " ").split() if v]
        try:
            g = np.array([float(v) for v in value], dtype=float)
        except (TypeError, ValueError):
            raise ParamError(f"~goal={value!r} must be two numbers, e.g. [-2.5, -0.5]") from None
        if g.shape != (2,) or not np.all(np.isfinite(g)):
            raise ParamError(f"~goal={value!r} must be two numbers, e.g. [-2.5, -0.5]")
        return g

    # -- callbacks -----------------------------------------------------------------------------------------
    def _on_goal(self, msg: PoseStamped):
        if msg.header.frame_id.strip("/") not in ("", self.frame):
            rospy.logwarn("%s: goal in frame '%s' ignored: send it in '%s'", self.robot, msg.header.frame_id, self.frame)
            return
        with self._goal_lock:
            self._pending_goal = np.array([msg.pose.position.x, msg.pose.position.y])

    def _on_scan(self, msg: LaserScan):
        self._scan = msg

    def _on_clicked(self, msg: PointStamped):
        if msg.header.frame_id.strip("/") not in ("", self.frame):
            rospy.logwarn("%s: clicked point in frame '%s' ignored: the obstacle layer is in '%s'", self.robot,
                          msg.header.frame_id, self.frame)
            return
        with self._goal_lock:
            self._clicked.append(np.array([msg.point.x, msg.point.y]))

    def _on_contacts(self, msg: DiagnosticArray):
        for st in msg.status:
            if st.name.split("/")[-1] == self.robot or st.hardware_id == self.robot:
                for kv in st.values:
                    if kv.key == "count":
                        try:
                            total = int(kv.value)
                        except ValueError:
                            continue
                        if self.contacts_at_start is None:
                            self.contacts_at_start = total
                        elif total < self.contacts_at_start + self.contacts - self._contacts_before:
                            # a restarted simulator counts from 0 again: keep what was counted before
                            self._contacts_before, self.contacts_at_start = self.contacts, 0
                        self.contacts = self._contacts_before + total - self.contacts_at_start

    # -- poses ---------------------------------------------------------------------------------------------
    def pose_of(self, robot: str, frame: str = "base_footprint", stamp=None) -> Optional[np.ndarray]:
        """The pose of ``robot``'s ``frame`` in the map at ``stamp`` (default: the latest, None when
        older than TF_STALE), None when missing. The latest comes from the listener's tree, tf2's
        buffer answers the rest (and the latest when the tree cannot)."""
        if stamp is None:
            known = self.tf_listener.latest.pose(self.frame, f"{robot}/{frame}")
            if known is not None:
                pose, at = known
                if at is not None and rospy.get_time() - at > TF_STALE:
                    return None
                return np.array(pose)
        try:   # the core lookup: Buffer.lookup_transform adds only a can_transform without timeout
            t = self.tf_buffer.lookup_transform_core(self.frame, f"{robot}/{frame}", stamp or _LATEST)
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        if stamp is None and rospy.get_time() - t.header.stamp.to_sec() > TF_STALE:
            return None
        return np.array(pose2d_of(t))

    def await_fresh_odometry(self, now: float) -> None:
        """Wait (``FRESH_WAIT`` s of wall time at most) until the robot's odom -> base_footprint is no
        older than one control period at sim time ``now``. The /clock and /tf connections are read
        apart: a planner busy with 20 robots' transforms at rtf 0 saw /clock up to 0.6 s of sim time
        ahead of its own pose (median 0.23 s), and drove on that stale pose past its goal. In
        lockstep the simulator waits for this tick's command, so the backlog drains."""
        deadline = time.monotonic() + FRESH_WAIT
        arrived = self.tf_listener.arrived
        while not rospy.is_shutdown():
            arrived.clear()
            stamp = self.tf_listener.latest.stamp(self.base_frame)
            if stamp is None:
                return
            if now - stamp <= 1.0 / self.rate_hz:
                return
            if time.monotonic() >= deadline:
                self._stale_ticks += 1
                if self._stale_ticks % 100 == 1:   # the first, then every 100th: a laggy tf slows every tick
                    rospy.logwarn("%s: odometry transform %.3f s of sim time behind /clock after %.2f s (wall) of "
                                  "waiting; ticking on it (%d such ticks)", self.robot, now - stamp, FRESH_WAIT,
                                  self._stale_ticks)
                return
            arrived.wait(min(deadline - time.monotonic(), 0.05))

    def wait_for_pose(self, timeout: float = 30.0) -> np.ndarray:
        deadline = time.time() + timeout
        while not rospy.is_shutdown() and time.time() < deadline:
            pose = self.pose_of(self.robot)
            if pose is not None and rospy.Time.now() != rospy.Time(0):
                return pose
            time.sleep(0.05)
        raise RuntimeError(f"{self.robot}: no transform {self.frame} -> {self.robot}/base_footprint after "
                           f"{timeout:.0f} s (is the simulator running?)")

    # -- publishing ----------------------------------------------------------------------------------------
    def _publish_world(self, extra=()):
        arr = mk.marker_array(mk.world_markers(self.world, self.frame) + list(extra), self.frame)
        self.pub_markers.publish(arr)

    def _publish_plan(self, start, goal, result: PlanResult):
        ms = mk.endpoint_markers(self.robot, start, goal, self.frame)
        ms += mk.tree_markers(self.robot, result.tree_nodes, result.tree_edges, self.frame)
        if result:
            ms.append(mk.path_marker(self.robot, result.path, self.frame))
        if self.visualize_growth and len(result.tree_nodes):
            self._growth, self._next_frame = self._growth_frames(start, goal, result, ms), 0.0
            self._step_growth(rospy.get_time())
        else:
            self._publish_world(ms)
        self.pub_plan.publish(self._path_msg(result.path if result else []))

    def _path_msg(self, points) -> Path:
        return path_msg(points, self.frame, rospy.Time.now())

    def _growth_frames(self, start, goal, result: PlanResult, final, frames: int = 20):
        """The tree/roadmap growing in ``frames`` steps, then ``final`` (replayed after planning: the
        measured planning time is untouched)."""
        nodes, edges = result.tree_nodes, np.asarray(result.tree_edges, dtype=int).reshape(-1, 2)
        for k in np.unique(np.linspace(1, len(nodes), num=min(frames, len(nodes))).astype(int)):
            keep = edges[(edges < k).all(axis=1)] if len(edges) else edges
            yield mk.endpoint_markers(self.robot, start, goal, self.frame) + \
                mk.tree_markers(self.robot, nodes[:k], keep, self.frame)
        yield final

    def _step_growth(self, now: float, period: float = 0.1) -> None:
        """The next growth frame, at most one every ``period`` s of sim time (from the control loop,
        so the robot drives while its tree is drawn, and every rtf shows the same frames)."""
        if self._growth is None or now < self._next_frame:
            return
        ms = next(self._growth, None)
        if ms is None:
            self._growth = None
            return
        self._publish_world(ms)
        self._next_frame = now + period

    def _publish_reserved(self, pose):
        self.pub_reserved.publish(self._path_msg(self.mission.remaining(pose)))

    def _publish_result(self, final: bool):
        rec = self.mission.record
        if rec is None:
            return
        rec.contacts = self.contacts
        rec.obstacles = self.obstacles
        data = rec.to_dict()
        data["final"] = final
        data["warnings"] = list(self.mission.result.warnings) if self.mission.result else []
        self.pub_result.publish(String(data=json.dumps(data)))
        if final:
            try:
                moved = append_csv(self.csv_path, [rec])
                if moved:
                    rospy.logwarn("%s: %s had other columns; kept as %s, a new one started", self.robot,
                                  self.csv_path, moved)
            except OSError as exc:
                rospy.logwarn("%s: cannot append to %s: %s", self.robot, self.csv_path, exc)

    def _on_events(self, tick, pose) -> None:
        """Log what the step did; a new path (replanned, or to a siding) goes to ``plan`` and rviz."""
        for e in tick.events:
            log = rospy.logwarn if e.kind == "deadlock" else rospy.loginfo
            log("%s: %s %s", self.robot, e.kind.replace("_", " "), e.detail)
        if tick.has("replanned", "gave_way") and self.mission.follower is not None:
            path = self.mission.follower.path.points
            ms = mk.endpoint_markers(self.robot, pose[:2], path[-1], self.frame)
            if self.mission.result is not None:   # the last plan's tree, under a siding's path too
                ms += mk.tree_markers(self.robot, self.mission.result.tree_nodes, self.mission.result.tree_edges, self.frame)
            ms.append(mk.path_marker(self.robot, path, self.frame))
            self._growth = None
            self._publish_world(ms)
            self.pub_plan.publish(self._path_msg(path))

    # -- main loop -----------------------------------------------------------------------------------------
    def start_goal(self, goal, pose) -> PlanResult:
        start = pose[:2]
        rospy.loginfo("%s %s: planning (%.2f, %.2f) -> (%.2f, %.2f)", self.robot, self.params.algorithm,
                      start[0], start[1], goal[0], goal[1])
        result = self.mission.plan_to(goal, pose, run_id=self.run_id)
        for w in result.warnings:
            rospy.logwarn("%s %s: %s", self.robot, self.params.algorithm, w)
        if result:
            rospy.loginfo("%s %s", self.robot, result.summary())
        else:
            rospy.logerr("%s %s: goal (%.2f, %.2f) refused: %s", self.robot, self.params.algorithm,
                         goal[0], goal[1], result.reason or result.status.value)
        self._publish_plan(start, goal, result)
        self._publish_result(final=not result)
        return result

    def _stop(self):
        self.pub_cmd.publish(Twist())

    def _announce_controller(self, wait: float = 5.0) -> None:
        """The first command, once the first plan is made (on a map: before waiting for it): a
        simulator at rtf 0 holds sim time until every planner's (sim_node ``~await_controllers``), so
        that all robots set off at one sim time. A driving robot's first tick sends it, any other a
        stop. A command sent before the base's subscription is up is lost: wait for it (``wait`` s of
        wall time at most; warned)."""
        deadline = time.monotonic() + wait
        while self.pub_cmd.get_num_connections() == 0 and not rospy.is_shutdown():
            if time.monotonic() > deadline:
                rospy.logwarn("%s: nothing subscribes to %s after %.0f s (wall): is the robot's base or the "
                              "simulator up?", self.robot, self.pub_cmd.resolved_name, wait)
                break
            time.sleep(0.01)
        if self.mission.state != State.DRIVING:
            self._stop()

    def _sense(self, pose, peers) -> None:
        """Feed the obstacle layer: the latest scan, and boxes dropped from rviz."""
        with self._goal_lock:
            clicked, self._clicked = self._clicked, []
        for x, y in clicked:
            if np.hypot(x - pose[0], y - pose[1]) < 0.3:
                rospy.logwarn("%s: box at (%.2f, %.2f) ignored: it would cover me", self.robot, x, y)
                continue
            box = self.mission.layer.add_box(x, y)
            rospy.loginfo("%s: box %s dropped at (%.2f, %.2f), %.2f m", self.robot, box.name, x, y, box.size_x)
        msg, self._scan = self._scan, None
        if msg is None:
            return
        sensor = self.pose_of(self.robot, "base_scan", msg.header.stamp)   # the laser when the scan was taken
        if sensor is None:
            return
        # the peers as this tick sees them: the scan is a tick or two old, a peer drives 2-4 cm
        # meanwhile, well inside robot_radius's margin (0.2 m) over a Burger's half-size (0.11 m)
        new = self.mission.layer.add_scan(sensor, msg.ranges, msg.angle_min, msg.angle_increment,
                                          others=[p.pose[:2] for p in peers.values()])
        if new:
            rospy.logdebug("%s: laser sees %d new obstacle cell(s) the world lacks, e.g. (%.2f, %.2f)", self.robot,
                          len(new), *new[0])

    def _resume_after_restart(self):
        """Time jumped back: the simulator restarted. Hold the robot, forget the old tf, and go on from
        where the robot now is (the same goal, replanned), or exit non-zero if tf does not return."""
        self._stop()
        self.tf_buffer.clear()
        self.tf_listener.latest.clear()
        now = rospy.Time.now().to_sec()
        self.fleet.liveness.reset(now, time.monotonic())
        pose = self.wait_for_pose()
        rospy.logwarn("%s: simulator restarted: resuming from (%.2f, %.2f)", self.robot, pose[0], pose[1])
        tick = Tick()
        if self.mission.resume(pose, "the simulator restarted"):
            tick.events.append(Event("replanned", "after the simulator restarted"))
        self._on_events(tick, pose)
        return pose

    def spin(self):
        pose = self.wait_for_pose()
        if self.map_source.source != "world":
            self._announce_controller()   # the map may need the simulation to run: a mapper maps its scans
        self.map_source.wait()
        self._publish_reserved(pose)
        if self.goal_param is not None:
            self.start_goal(self.goal_param, pose)
        if self.map_source.source == "world":
            self._announce_controller()
        rate = SimRate(self.rate_hz)
        # the simulator's ~holding, beside its ~contacts
        guard = TimeGuard(self.robot, self._stop, self.contacts_topic.rsplit("/", 1)[0] + "/holding")
        last_reserved = last_tick = rospy.get_time()
        last_announced = (self.mission.state, self.mission.follower)
        was_driving = stale = False
        while not rospy.is_shutdown():
            now = rospy.get_time()   # sim time: the step is what the simulator advanced, at any rtf
            if guard.jumped_back(now):
                self._resume_after_restart()
                last_reserved = last_tick = rospy.get_time()
                rate = SimRate(self.rate_hz)
                continue
            dt, last_tick = max(now - last_tick, 0.0), now   # all of it: driving time in sim seconds
            self.move_base.publish_status(now)
            self.await_fresh_odometry(now)
            pose = self.pose_of(self.robot)
            if pose is None:
                if not stale and self.mission.state == State.DRIVING:
                    rospy.logwarn("%s: my transform %s -> %s/base_footprint is missing or older than %.1f s: "
                                  "robot held", self.robot, self.frame, self.robot, TF_STALE)
                    self._stop()
                stale = True
                self._sleep(rate)
                continue
            if stale:
                rospy.loginfo("%s: transform back, going on", self.robot)
                stale = False
            with self._goal_lock:
                goal, self._pending_goal = self._pending_goal, None
            if goal is not None:
                self.move_base.replaced()
                self.start_goal(goal, pose)
            self.map_source.tick(pose)
            self.move_base.tick(pose)
            peers = self.fleet.peers()
            tick = self.mission.tick(pose, peers, dt)
            driving = self.mission.state == State.DRIVING
            if driving or was_driving:
                cmd = Twist()
                cmd.linear.x, cmd.angular.z = tick.command
                self.pub_cmd.publish(cmd)
            # the command first (in lockstep the simulator waits for it), then the latest scan: what
            # it shows reaches the next tick
            self._sense(pose, peers)
            self._on_events(tick, pose)
            if self.mission.take_outcome():
                rec = self.mission.record
                if rec.status == "ABORTED":
                    rospy.logerr("%s: goal ABORTED at (%.2f, %.2f): %s", self.robot, pose[0], pose[1], rec.reason)
                else:
                    rospy.loginfo("%s: arrived at (%.2f, %.2f), goal error %.3f m (at rest), drove %.2f m in %.1f s "
                                  "(sim), %d contacts", self.robot, pose[0], pose[1], rec.goal_error,
                                  rec.driven_distance, rec.drive_time_s, self.contacts)
                self._publish_result(final=True)
            # a new path (a goal, a replan, a siding) or state at once, else the heartbeat the peers'
            # liveness checks (parked too); the peers cut the path at where tf says the robot is
            announced = (self.mission.state, self.mission.follower)
            if announced != last_announced or tick.events or now - last_reserved >= HEARTBEAT:
                self._publish_reserved(pose)
                last_reserved, last_announced = now, announced
            self.fleet.publish_status(self.mission)
            self._step_growth(now)
            was_driving = driving
            self._sleep(rate)

    @staticmethod
    def _sleep(rate):
        try:
            rate.sleep()
        except rospy.ROSTimeMovedBackwardsException:
            pass   # the loop's jumped_back() reports it and resumes


def main():
    init_node("planner")
    try:
        node = PlannerNode()
    except PathPlanningError as exc:
        sys.exit(report(f"{rospy.get_namespace().strip('/') or '?'} planner", exc, rospy.logfatal))
    try:
        node.spin()
    except rospy.ROSInterruptException:
        pass
    except RuntimeError as exc:
        rospy.logfatal(str(exc))
        sys.exit(1)
