"""move_base's interfaces for one robot, served by the planner node: the ``move_base`` action
(move_base_msgs/MoveBaseAction) and the ``move_base/make_plan`` service (nav_msgs/GetPlan).

The action's callbacks only queue requests; the planner node's control loop calls :meth:`tick`,
which plans, drives (through the node's :class:`~path_planning.mission.Mission`), publishes the
feedback (``base_position``) and ends the goal: SUCCEEDED on arrival, PREEMPTED by a new goal or a
cancel (the robot stops at once), ABORTED with the reason as text (no path, goal in collision, a
frame tf cannot transform to the map frame, non-finite coordinates, ``~goal_timeout`` s of sim time
without arriving).
"""
from __future__ import annotations

import math
import threading
from typing import Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_geometry_msgs  # noqa: F401  (registers PoseStamped with tf2_ros.Buffer.transform)
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from nav_msgs.srv import GetPlan, GetPlanResponse

from path_planning.errors import GoalError
from path_planning.mission import State
from path_planning.planners import plan
from path_planning.ros.conversions import set_yaw

TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
             tf2_ros.InvalidArgumentException)


def _finite_fields(ps: PoseStamped, what: str) -> None:
    """Refuse NaN/inf by the field's name (move_base would plan into garbage)."""
    p, q = ps.pose.position, ps.pose.orientation
    for name, v in (("position.x", p.x), ("position.y", p.y), ("position.z", p.z), ("orientation.x", q.x),
                    ("orientation.y", q.y), ("orientation.z", q.z), ("orientation.w", q.w)):
        if not math.isfinite(v):
            raise GoalError(f"{what}.pose.{name} is {v}: coordinates must be finite numbers")


def tolerance_candidates(checker, goal, tolerance: float, step: float = 0.05, limit: int = 8):
    """Free points within ``tolerance`` of ``goal``, nearest first (navfn's tolerance search)."""
    n = int(math.floor(tolerance / step))
    if n < 1:
        return np.empty((0, 2))
    k = np.arange(-n, n + 1) * step
    pts = np.array(np.meshgrid(k, k)).reshape(2, -1).T
    d = np.hypot(pts[:, 0], pts[:, 1])
    pts, d = pts[d <= tolerance + 1e-9], d[d <= tolerance + 1e-9]
    pts = pts[np.argsort(d, kind="stable")] + np.asarray(goal, float)
    inside = checker.in_bounds(pts)
    pts = pts[inside]
    free = pts[checker.points_free(pts)] if len(pts) else pts
    return free[:limit]


class MoveBaseServer:
    """``move_base`` (action) and ``move_base/make_plan`` (service) of one planner node."""

    def __init__(self, node):
        self.node = node
        self._lock = threading.Lock()
        self._requests = []            # ("goal", (id, goal_msg)) | ("cancel", id), in arrival order
        self._active = False
        self._goal_id = ""             # the id of the goal the control loop drives (or drove last)
        self._deadline = math.inf
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, auto_start=False)
        self.server.register_goal_callback(self._on_goal)
        self.server.register_preempt_callback(self._on_preempt)
        self.plan_service = rospy.Service("move_base/make_plan", GetPlan, self._make_plan)
        self.server.start()
        # actionlib's status timer is a rospy.Timer on sim time: its thread woke at every /clock to
        # publish at 5 Hz (a twentieth of a planner's CPU among eight) and died on a jump back in
        # time. The control loop publishes the status instead, at the same rate of sim time.
        a = self.server.action_server
        if a.status_timer is not None:
            a.status_timer.shutdown()
        self._status_period = 1.0 / a.status_frequency if a.status_frequency > 0 else math.inf
        self._next_status = -math.inf

    # -- callbacks (actionlib's threads): queue only ------------------------------------------------
    def _on_goal(self):
        goal = self.server.accept_new_goal()   # the previous goal, if active, becomes PREEMPTED
        with self._lock:
            self._requests.append(("goal", (self.server.current_goal.get_goal_id().id, goal)))

    def _on_preempt(self):
        if self.server.is_new_goal_available():
            return                              # replaced by a new goal: _on_goal follows
        with self._lock:
            self._requests.append(("cancel", self.server.current_goal.get_goal_id().id))
        self.node.pub_cmd.publish(Twist())     # stop now; the control loop ends the goal on its next tick

    # -- conversions ---------------------------------------------------------------------------------
    def to_map(self, ps: PoseStamped, what: str) -> Tuple[float, float]:
        """(x, y) of a stamped pose in the node's map frame; GoalError when tf cannot say."""
        _finite_fields(ps, what)
        frame = ps.header.frame_id.strip("/")
        if frame in ("", self.node.frame):
            return ps.pose.position.x, ps.pose.position.y
        query = PoseStamped()
        query.header.frame_id, query.pose = frame, ps.pose   # stamp 0: the latest transform
        try:
            out = self.node.tf_buffer.transform(query, self.node.frame, rospy.Duration(0.5))
        except TF_ERRORS as exc:
            raise GoalError(f"{what} is in frame '{frame}', which tf cannot transform to "
                            f"'{self.node.frame}': {exc}") from None
        return out.pose.position.x, out.pose.position.y

    def _feedback(self, pose) -> MoveBaseFeedback:
        fb = MoveBaseFeedback()
        fb.base_position.header.frame_id = self.node.frame
        fb.base_position.header.stamp = rospy.Time.now()
        fb.base_position.pose.position.x, fb.base_position.pose.position.y = float(pose[0]), float(pose[1])
        set_yaw(fb.base_position.pose.orientation, float(pose[2]))
        return fb

    def _end(self, how: str, text: str) -> None:
        """End the goal the control loop drives, unless a new goal has replaced it since (actionlib
        set it PREEMPTED then, and the server's current goal, which ``set_*`` would end, is the new
        one: an explorer that cancelled a goal and at once sent the next saw the next one preempted)."""
        self._active = False
        # actionlib's two locks, in its own order (the other deadlocked against a cancel coming in):
        # no goal is accepted between the check and the end
        with self.server.action_server.lock, self.server.lock:
            if self.server.current_goal.get_goal_id().id != self._goal_id:
                return
            log = rospy.loginfo if how == "succeeded" else rospy.logwarn
            log("%s move_base: goal %s%s", self.node.robot, how, f": {text}" if text else "")
            getattr(self.server, f"set_{how}")(MoveBaseResult(), text)

    # -- the control loop's side -----------------------------------------------------------------------
    def publish_status(self, now: float) -> None:
        """The action's status (every goal's), every ``1 / actionlib_status_frequency`` s of sim time
        ``now`` and once again after a jump back in time: what clients' ``wait_for_server`` waits for."""
        if now < self._next_status - self._status_period or now >= self._next_status:
            self.server.action_server.publish_status()
            self._next_status = now + self._status_period

    def tick(self, pose) -> None:
        """Handle queued requests and end the active goal when it is done (a canceled or aborted
        goal leaves the mission idle: the node's loop then commands zero velocity)."""
        with self._lock:
            requests, self._requests = self._requests, []
        for kind, what in requests:
            if kind == "cancel":
                if self._active and what == self._goal_id:
                    self.node.mission.cancel()
                    self._end("preempted", "canceled by the client")
                continue
            (self._goal_id, goal), self._active = what, True
            try:
                x, y = self.to_map(goal.target_pose, "goal.target_pose")
            except GoalError as exc:
                self.node.mission.cancel()
                self._end("aborted", str(exc))
                continue
            result = self.node.start_goal(np.array([x, y]), pose)
            if not result:
                self._end("aborted", f"{result.status.value}: {result.reason}")
                continue
            self._deadline = rospy.get_time() + float(rospy.get_param("~goal_timeout", 300.0))
        if not self._active:
            return
        state = self.node.mission.state
        if state == State.ARRIVED:
            self._end("succeeded", f"arrived, {self.node.mission.record.goal_error:.3f} m from the goal")
        elif state == State.ABORTED:   # the progress watchdog, or no way round a new obstacle
            self._end("aborted", self.node.mission.record.reason)
        elif state != State.DRIVING:
            r = self.node.mission.result
            why = f"{r.status.value}: {r.reason}" if r is not None and not r else "the robot stopped driving"
            self._end("aborted", f"replanning failed: {why}")
        elif rospy.get_time() > self._deadline:
            self.node.mission.cancel()
            self._end("aborted", f"timeout: not at the goal within ~goal_timeout="
                                 f"{rospy.get_param('~goal_timeout', 300.0)} s of sim time")
        else:
            self.server.publish_feedback(self._feedback(pose))

    def replaced(self) -> None:
        """A goal from ``move_base_simple/goal`` replaced the action's goal (as move_base does)."""
        if self._active:
            self._end("preempted", "replaced by a goal on move_base_simple/goal")

    # -- make_plan ---------------------------------------------------------------------------------------
    def _make_plan(self, req) -> GetPlanResponse:
        resp = GetPlanResponse()
        resp.plan.header.frame_id = self.node.frame
        resp.plan.header.stamp = rospy.Time.now()
        try:
            if req.start.header.frame_id.strip("/") == "":
                pose = self.node.pose_of(self.node.robot)
                if pose is None:
                    raise GoalError(f"start has no frame and the robot's pose ({self.node.frame} -> "
                                    f"{self.node.robot}/base_footprint) is not known")
                start = (float(pose[0]), float(pose[1]))
            else:
                start = self.to_map(req.start, "start")
            goal = self.to_map(req.goal, "goal")
            if not math.isfinite(req.tolerance) or req.tolerance < 0:
                raise GoalError(f"tolerance is {req.tolerance}: it must be a finite number >= 0")
        except GoalError as exc:
            rospy.logwarn("%s make_plan: no plan: %s", self.node.robot, exc)
            return resp
        path, why = self.plan_path(start, goal, req.tolerance)
        if path is None:
            rospy.logwarn("%s make_plan: no plan from (%.2f, %.2f) to (%.2f, %.2f): %s", self.node.robot,
                          start[0], start[1], goal[0], goal[1], why)
            return resp
        resp.plan = self.node._path_msg(path)
        resp.plan.poses[-1].pose.orientation = req.goal.pose.orientation
        return resp

    def plan_path(self, start, goal, tolerance: float = 0.0) -> Tuple[Optional[np.ndarray], str]:
        """A path start → goal on the node's map, or to the nearest free point within ``tolerance``
        when the goal itself cannot be reached. (None, reason) when there is none."""
        checker, params = self.node.mission.checker, self.node.params
        result = plan(None, start, goal, params, checker=checker)
        if result or tolerance <= 0 or result.status.is_input_error and result.status.name.startswith("START"):
            return (result.path, "") if result else (None, f"{result.status.value}: {result.reason}")
        for alt in tolerance_candidates(checker, goal, tolerance):
            r = plan(None, start, alt, params, checker=checker)
            if r:
                return r.path, ""
        return None, f"{result.status.value}: {result.reason}; no reachable free point within {tolerance} m"
