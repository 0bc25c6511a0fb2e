"""The mapping node: both robots' scans into one occupancy grid (the thesis's gmapping step).

Subscribes ``/<robot>/scan`` for every robot of ``~robots``; the scan's odometry pose comes from tf
(``<robot>/odom → <scan frame>`` at the scan's stamp). Publishes latched ``/map`` and
``/map_metadata`` at most every ``~map_update_interval`` s, ``/<robot>/mapped_pose`` (the corrected
base pose, per scan) and, with ``~publish_tf``, the corrected ``map → <robot>/odom`` at 20 Hz.
``~pose_frame`` map takes each scan's pose from tf ``map → scan`` (the simulator's ground truth) in
place of odometry: mapping with known poses. ``~missing_data_ray_length`` (m, default 0): a beam
that returned nothing clears that far (open space becomes known; exploration needs it).
Every other private parameter is a :class:`MapperConfig` field, ``~matcher``, ``~grid`` and
``~model`` dicts of its nested ones (mapping.launch's ``mapper_params:=FILE.yaml`` loads them; an
unknown key stops the node with a did-you-mean), e.g. ``~relocalize`` and ``~max_untrusted_distance``
(a robot without a trusted match for that distance is lost: its scans go in provisionally until it
relocalizes against the map without them; the mapper logs both, and every ``lost_warning_every`` m it
is still lost, as warnings). ``~use_imu`` (default true): the heading of
``/<robot>/imu`` (sensor_msgs/Imu, a TurtleBot3's gyro) at each scan's stamp turns the prediction
in place of the wheels' (:class:`MultiRobotMapper`); a robot whose IMU says nothing by its first scans
is mapped on its wheels alone, with a warning naming it.
``/<robot>/scan_mapped`` (std_msgs/Header, per scan: the header of the last scan it is done with,
mapped or skipped; stamp 0 once it listens to the scans and as its first scan comes in): the simulator
at rtf 0 waits for it before the next scan, so none is dropped while the mapper is busy. Scans it missed (a gap of more than one ``scan_time`` between stamps) and
skipped (no transform) are warnings; latched ``~scans`` (std_msgs/String, JSON, with each /map):
per robot the scans ``mapped``, ``missed``, ``skipped`` and turned without an IMU sample (``no_imu``)
so far, the stamp of the ``first``, whether the mapper has it ``lost`` now (``lost_distance`` m driven
since), its ``losses`` and ``relocalizations`` so far and the ``trusted_pose`` [x, y] of its last
trusted match (the frontier explorer sends a robot lost for long back there, and warns of a map
saved while a robot is lost).
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from dataclasses import fields

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import MapMetaData
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from sensor_msgs.msg import Imu, LaserScan
from std_msgs.msg import Header, String

from path_planning.errors import ParamError, PathPlanningError, report
from path_planning.geometry import compose, inverse, quaternion_to_yaw
from path_planning.mapping.headings import Headings
from path_planning.mapping.mapper import MapperConfig, MultiRobotMapper
from path_planning.ros.conversions import pose2d_of, set_yaw
from path_planning.ros.fleet_peers import fleet_names
from path_planning.ros.map_msgs import metadata, to_msg
from path_planning.ros.faults import init_node
from path_planning.paramspec import reject_unknown

TF_WAIT = 0.5   # s of wall time a scan waits for its transform (and its IMU heading)
# the node's own parameters; every other private parameter is a MapperConfig field (matcher, grid and
# model as nested dicts)
NODE_KEYS = {"robots", "map_frame", "publish_tf", "map_update_interval", "pose_frame", "missing_data_ray_length",
             "use_imu"}
CONFIG_KEYS = {f.name for f in fields(MapperConfig)}


def _flag(value, name: str = "~relocalize") -> bool:
    """A boolean parameter as given (bool("false") would be True: a silent wrong answer)."""
    if isinstance(value, bool):
        return value
    raise ParamError(f"{name} must be true or false, got {value!r}")


class MapperNode:
    """Messages in, :class:`MultiRobotMapper` calls, messages out."""

    def __init__(self):
        raw = dict(rospy.get_param("~", {}))
        node = {k: raw.pop(k) for k in NODE_KEYS if k in raw}
        unknown = {k: v for k, v in raw.items() if k not in CONFIG_KEYS}
        reject_unknown(unknown, NODE_KEYS | CONFIG_KEYS, "~")
        if "missing_ray_length" in raw:
            raise ParamError("~missing_ray_length: set ~missing_data_ray_length (gmapping's name) instead")
        self.robots = [str(r) for r in node["robots"]] if node.get("robots") not in (None, "", []) else fleet_names()
        self.map_frame = str(node.get("map_frame", "map"))
        self.publish_tf = _flag(node.get("publish_tf", True), "~publish_tf")
        self.interval = float(node.get("map_update_interval", 2.0))
        self.pose_frame = str(node.get("pose_frame", "odom"))
        if self.pose_frame not in ("odom", "map"):
            raise ParamError(f"~pose_frame must be odom (wheel odometry) or map (the simulator's ground truth), "
                             f"got {self.pose_frame!r}")
        if not self.robots or not all(isinstance(r, str) and r for r in self.robots):
            raise ParamError(f"~robots must be a non-empty list of robot names, got {self.robots!r}")
        if not self.interval > 0:
            raise ParamError(f"~map_update_interval must be > 0 s, got {self.interval}")
        missing = float(node.get("missing_data_ray_length", 0.0))
        if not (math.isfinite(missing) and missing >= 0):
            raise ParamError(f"~missing_data_ray_length must be a finite number >= 0 m, got {missing}")
        config = MapperConfig.from_dict(dict(raw, missing_ray_length=missing), prefix="~")
        correct = config.correct
        self.mapper = MultiRobotMapper(config, warn=rospy.logwarn)
        self.lock = threading.Lock()
        self.use_imu = _flag(node.get("use_imu", True), "~use_imu")
        self.imu = {r: Headings() for r in self.robots}
        self.imu_lock = threading.Lock()   # not self.lock: a relocalization holds that for seconds
        self.no_imu = set()   # robots warned of: nothing on their IMU topic
        self.buffer = tf2_ros.Buffer(rospy.Duration(10.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.broadcaster = tf2_ros.TransformBroadcaster()
        self.map_pub = rospy.Publisher("/map", OccupancyGridMsg, queue_size=1, latch=True)
        self.meta_pub = rospy.Publisher("/map_metadata", MapMetaData, queue_size=1, latch=True)
        self.pose_pubs = {r: rospy.Publisher(f"/{r}/mapped_pose", PoseStamped, queue_size=5) for r in self.robots}
        self.done_pubs = {r: rospy.Publisher(f"/{r}/scan_mapped", Header, queue_size=5) for r in self.robots}
        self.counts_pub = rospy.Publisher("~scans", String, queue_size=1, latch=True)
        self.counts = {r: {"mapped": 0, "missed": 0, "skipped": 0, "no_imu": 0, "first": None} for r in self.robots}
        self.last_stamp = {}
        self.dirty = False
        self.last_map = rospy.Time(0)
        self.last_tf_stamp = rospy.Time(0)
        self.scan_subs = [rospy.Subscriber(f"/{r}/scan", LaserScan, self.on_scan, callback_args=r, queue_size=1,
                                           buff_size=1 << 16) for r in self.robots]
        if self.use_imu:
            for r in self.robots:
                rospy.Subscriber(f"/{r}/imu", Imu, self.on_imu, callback_args=r, queue_size=50)
        threading.Thread(target=self.announce, name="mapper-announce", daemon=True).start()
        rospy.Timer(rospy.Duration(self.interval), self.publish_map)
        if self.publish_tf:
            rospy.Timer(rospy.Duration(0.05), self.publish_transforms)
        rospy.loginfo("mapper: robots %s, pose correction %s (relocalization %s, heading from %s), /map every %.1f s, "
                      "%s map -> rX/odom", self.robots, "on" if correct else "off", "on" if config.relocalize else "off",
                      "the IMU" if self.use_imu else "the wheels", self.interval,
                      "publishing" if self.publish_tf else "not publishing")

    def announce(self) -> None:
        """Once every scan subscription and tf are connected, "done with none" on each robot's
        scan_mapped: a simulator waiting for the mapper to start (``await_mapper``) sends its first
        scans then, and none is lost or skipped by a mapper that was still starting (wall time: sim
        time may stand still)."""
        subs = self.scan_subs + [self.listener.tf_sub, self.listener.tf_static_sub]
        warn_at = time.monotonic() + 10.0
        while not rospy.is_shutdown() and not all(sub.get_num_connections() > 0 for sub in subs):
            if warn_at is not None and time.monotonic() > warn_at:
                rospy.logwarn("mapper: after 10 s (wall) nothing publishes %s yet: no scans to map (is the simulator "
                              "or the robots' driver running, with these robot names?)",
                              ", ".join(sub.name for sub in subs if sub.get_num_connections() == 0))
                warn_at = None
            time.sleep(0.05)
        deadline = time.monotonic() + 2.0   # the simulator's subscriptions to ours, connecting meanwhile
        while (not rospy.is_shutdown() and time.monotonic() < deadline
               and not all(pub.get_num_connections() > 0 for pub in self.done_pubs.values())):
            time.sleep(0.05)
        for pub in self.done_pubs.values():
            pub.publish(Header())

    def on_imu(self, msg: Imu, robot: str) -> None:
        q = msg.orientation
        with self.imu_lock:
            self.imu[robot].add(msg.header.stamp.to_sec(), quaternion_to_yaw(q.x, q.y, q.z, q.w))

    def _heading(self, robot: str, stamp: float):
        """The IMU heading at a scan's stamp, waiting up to ``TF_WAIT`` s of wall time for the sample
        after it (the simulator publishes it with the odometry, on another connection); None without
        one. Nothing on the IMU topic by the first scans is warned of once; a scan without a sample
        around its stamp (a gap, a late sample) is counted (``~scans``: ``no_imu``) and warned of."""
        if not self.use_imu:
            return None
        imu = self.imu[robot]
        deadline = time.monotonic() + TF_WAIT
        while True:
            with self.imu_lock:
                if not imu.count or imu.covers(stamp) or time.monotonic() > deadline:
                    heading = imu.at(stamp)
                    break
            time.sleep(0.002)
        if heading is not None:
            return heading
        if not imu.count:
            if robot not in self.no_imu and self.counts[robot]["mapped"] >= 5:
                self.no_imu.add(robot)
                rospy.logwarn("%s mapper: nothing on /%s/imu by its first scans: its heading comes from the "
                              "wheels alone (~use_imu false says so)", robot, robot)
            return None
        self.counts[robot]["no_imu"] += 1
        rospy.logwarn_throttle(10.0, "%s mapper: no /%s/imu sample around t=%.2f s: that scan turned by the wheels "
                               "(%d so far)", robot, robot, stamp, self.counts[robot]["no_imu"])
        return None

    def on_scan(self, scan: LaserScan, robot: str) -> None:
        if robot not in self.last_stamp:   # the first scan takes long: "done with none yet" lets the
            self.done_pubs[robot].publish(Header())   # simulator wait for it and not run on meanwhile
        self._count_missed(scan, robot)
        try:
            pose = self._map_scan(scan, robot)
        finally:
            self.done_pubs[robot].publish(scan.header)
        if pose is None:
            return
        msg = PoseStamped()
        msg.header.stamp, msg.header.frame_id = scan.header.stamp, self.map_frame
        msg.pose.position.x, msg.pose.position.y = pose[0], pose[1]
        set_yaw(msg.pose.orientation, pose[2])
        self.pose_pubs[robot].publish(msg)

    def _count_missed(self, scan: LaserScan, robot: str) -> None:
        """Scans that never reached the callback (rospy's queue of one dropped them while the mapper
        was busy): counted from the gap to the previous stamp, and warned."""
        t = scan.header.stamp.to_sec()
        last, self.last_stamp[robot] = self.last_stamp.get(robot), t
        if last is None:
            self.counts[robot]["first"] = t
            rospy.loginfo("%s mapper: first scan at t=%.2f s", robot, t)
        if last is None or not scan.scan_time > 0 or t <= last:
            return
        missed = int(round((t - last) / scan.scan_time)) - 1
        if missed > 0:
            self.counts[robot]["missed"] += missed
            rospy.logwarn("%s mapper: %d scan(s) missed between t=%.2f and %.2f s (%d so far): they are not mapped",
                          robot, missed, last, t, self.counts[robot]["missed"])

    def _map_scan(self, scan: LaserScan, robot: str):
        """The scan into the map; its corrected base pose, or None when it was skipped."""
        odom_frame = f"{robot}/odom" if self.pose_frame == "odom" else self.map_frame
        try:
            odom_scan = self._lookup(odom_frame, scan.header.frame_id, scan.header.stamp)
            base_scan = self._lookup(f"{robot}/base_footprint", scan.header.frame_id, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException) as exc:
            self.counts[robot]["skipped"] += 1
            rospy.logwarn_throttle(5.0, "%s mapper: scan skipped, no transform (%d so far): %s", robot,
                                   self.counts[robot]["skipped"], exc)
            return None
        offset = pose2d_of(base_scan)
        odom_base = compose(pose2d_of(odom_scan), inverse(offset))
        ranges = np.asarray(scan.ranges, dtype=float)
        angles = scan.angle_min + scan.angle_increment * np.arange(ranges.size)
        heading = self._heading(robot, scan.header.stamp.to_sec()) if self.pose_frame == "odom" else None
        with self.lock:
            if robot not in self.mapper.robots:
                self.mapper.add_robot(robot, scan_offset=offset)
            pose = self.mapper.add_scan(robot, odom_base, ranges, angles, scan.range_min, scan.range_max, heading)
            self.counts[robot]["mapped"] += 1
            self.dirty = True
        return pose

    def _lookup(self, target: str, source: str, stamp):
        """tf ``target → source`` at ``stamp``, waiting up to ``TF_WAIT`` s of *wall* time for it: the
        simulator publishes a scan's transform before the scan, so it is in this process already or
        about to be read; at rtf 0 the simulator holds /clock until this scan is done, so a wait in
        sim time (tf2_ros's timeout) would not end."""
        deadline = time.monotonic() + TF_WAIT
        while True:
            try:
                return self.buffer.lookup_transform(target, source, stamp)
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException):
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.002)

    def publish_map(self, _event=None) -> None:
        with self.lock:
            if not self.dirty:
                return
            grid = self.mapper.grid.to_grid(self.map_frame)
            self.dirty = False
            tracks = {n: (t.accepted, t.scans) for n, t in self.mapper.robots.items()}
            for n, t in self.mapper.robots.items():
                self.counts[n].update(lost=t.lost, lost_distance=round(t.lost_distance, 2), losses=t.losses,
                                      relocalizations=t.relocalizations,
                                      trusted_pose=None if t.trusted_pose is None else
                                      [round(v, 3) for v in t.trusted_pose[:2]])
            counts = json.dumps(self.counts, sort_keys=True)
        stamp = rospy.Time.now()
        self.counts_pub.publish(String(counts))
        self.map_pub.publish(to_msg(grid, stamp))
        self.meta_pub.publish(metadata(grid, stamp))
        known = np.count_nonzero(grid.data >= 0) * grid.resolution ** 2
        rospy.logdebug("mapper: /map %.1f m² known; matches accepted %s", known, tracks)

    def publish_transforms(self, _event=None) -> None:
        # without the lock: a relocalization re-inserting a lost robot's scans holds it for seconds,
        # and the corrections (tuples, replaced whole) are safe to read meanwhile
        corrections = {n: t.map_to_odom for n, t in list(self.mapper.robots.items())}
        stamp = rospy.Time.now() + rospy.Duration(0.1)  # valid a little ahead, as gmapping's
        if stamp <= self.last_tf_stamp:
            # a timer catching up on sim time fires again at the same time: tf2 would warn
            # TF_REPEATED_DATA in every listener (thousands of lines a run)
            return
        self.last_tf_stamp = stamp
        out = []
        for name, (x, y, yaw) in corrections.items():
            tf = TransformStamped()
            tf.header.stamp, tf.header.frame_id, tf.child_frame_id = stamp, self.map_frame, f"{name}/odom"
            tf.transform.translation.x, tf.transform.translation.y = x, y
            set_yaw(tf.transform.rotation, yaw)
            out.append(tf)
        if out:
            try:
                self.broadcaster.sendTransform(out)
            except rospy.ROSException:
                if not rospy.is_shutdown():   # the timer fired as the node shut down: nothing to send
                    raise


def main(argv=None):
    init_node("mapper")
    try:
        MapperNode()
    except PathPlanningError as exc:
        sys.exit(report("mapper", exc, rospy.logfatal))
    rospy.spin()
