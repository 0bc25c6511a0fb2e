"""One robot's mission: plan from where it is to a goal, then drive the path, yielding to robots of
higher priority. The planner node is a thin ROS shell around this class. ROS-free.
"""
from __future__ import annotations

import enum
import math
from dataclasses import replace
from typing import Callable, Dict, List, Optional, Sequence

import numpy as np

from path_planning.collision import CollisionChecker, CompositeChecker
from path_planning.control import ControllerParams, PathFollower
from path_planning.coordination import Coordinator, CoordinationParams, Peer, parked_obstacles, remaining_path
from path_planning.metrics import RunRecord
from path_planning.params import PlannerParams
from path_planning.planners import derive_seed, make_checker, plan
from path_planning.planners.result import PlanResult
from path_planning.world import World


class State(enum.Enum):
    IDLE = "idle"          # no goal yet, or the last goal was refused / not reachable
    DRIVING = "driving"
    ARRIVED = "arrived"


class Mission:
    """Plan and follow for one robot.

    ``plan_to(goal, pose)`` plans (the result's status says whether the goal was accepted);
    ``tick(pose, peers, dt)`` returns the (u, w) command at the control rate.
    """

    def __init__(self, robot: str, world: World, params: PlannerParams, priority: int = 0,
                 controller: Optional[ControllerParams] = None,
                 coordination: Optional[CoordinationParams] = None,
                 replan_after: float = 3.0, retries: int = 0, log: Callable[[str], None] = lambda s: None):
        self.robot = robot
        self.world = world
        self.params = params
        self.controller = controller or ControllerParams()
        self.coordinator = Coordinator(robot, priority, coordination)
        self.replan_after = replan_after
        self.retries = int(retries)
        self.log = log
        self.checker = make_checker(world, params)   # built once, outside the measured planning time
        self._own_checker = True
        self.state = State.IDLE
        self.follower: Optional[PathFollower] = None
        self.result: Optional[PlanResult] = None
        self.record: Optional[RunRecord] = None
        self.goal: Optional[np.ndarray] = None
        self._blocked_time = 0.0
        self._last_pose: Optional[np.ndarray] = None
        self._plans = 0

    # -- planning ------------------------------------------------------------------------------------
    def plan_to(self, goal: Sequence[float], pose: Sequence[float], extra_obstacles=(), run_id: str = "") -> PlanResult:
        """Plan from ``pose`` to ``goal``; on success the robot starts driving, else it stays put."""
        world = self.world.with_boxes(extra_obstacles) if extra_obstacles else self.world
        checker = self.checker
        if extra_obstacles:
            checker = (make_checker(world, self.params) if self._own_checker else CompositeChecker(
                [checker, make_checker(World(tuple(extra_obstacles), bounds=checker.bounds), self.params)]))
        base = self.params
        trial = self._plans       # every plan_to (a new goal, a replan) is a trial of its own
        self._plans += 1
        start = (float(pose[0]), float(pose[1]))
        attempts = 0
        while True:
            # the first plan keeps the configured seed (the thesis's runs repeat exactly); replans and
            # retries draw streams of their own
            params = base if base.seed is None or trial == attempts == 0 else \
                replace(base, seed=derive_seed(base.seed, self.robot, trial, attempts))
            result = plan(world, start, (float(goal[0]), float(goal[1])), params, checker=checker)
            attempts += 1
            if not result.status.retryable or attempts > self.retries:
                break
            # the budget ran out (not a query with no path): another seed may succeed
            self.log(f"{self.robot} {params.algorithm}: {result.status.name}: {result.reason}; retry {attempts} "
                     f"of {self.retries} with a new seed")
        replanning = self.record is not None and self.state == State.DRIVING and extra_obstacles
        if not replanning:
            self.record = RunRecord(run_id=run_id, robot=self.robot, algorithm=params.algorithm,
                                    seed=result.seed, sigma=params.rrt.sigma if params.algorithm == "rrt" else None,
                                    iterations_budget=params.budget(), start_x=start[0], start_y=start[1],
                                    goal_x=float(goal[0]), goal_y=float(goal[1]))
            self._fill_plan_columns(result)
            self.record.attempts = attempts
        else:
            self.record.replans += 1
        self.result = result
        if result:
            self.goal = np.asarray(goal[:2], dtype=float)
            self.follower = PathFollower(result.path, self.controller)
            self.state = State.DRIVING
            self._blocked_time = 0.0
            self._last_pose = np.asarray(pose, dtype=float)
        elif not replanning:
            self.state = State.IDLE
            self.follower = None
        return result

    def _fill_plan_columns(self, r: PlanResult) -> None:
        rec = self.record
        rec.status, rec.success, rec.reason = r.status.name, bool(r), r.reason
        rec.iterations, rec.nodes, rec.path_length, rec.plan_time_s = r.iterations, r.nodes, r.length, r.time_s

    def use_checker(self, checker: CollisionChecker) -> None:
        """Plan on ``checker`` from now on (a map in place of the world's boxes)."""
        self.checker = checker
        self._own_checker = False

    def cancel(self) -> None:
        """Drop the goal: the robot stops (``tick`` returns zero) until the next ``plan_to``."""
        self.state = State.IDLE
        self.follower = None

    # -- driving -------------------------------------------------------------------------------------
    def remaining(self, pose: Sequence[float]) -> np.ndarray:
        """What this robot announces to the others: its remaining path, or its position when parked."""
        if self.state == State.DRIVING and self.follower is not None:
            return remaining_path(self.follower.path.points, pose)
        return np.asarray(pose[:2], dtype=float).reshape(1, 2)

    def tick(self, pose: Sequence[float], peers: Dict[str, Peer], dt: float):
        """(u, w) for this control step; drives the state machine and the run's driving columns."""
        pose = np.asarray(pose, dtype=float)
        if self.state != State.DRIVING or self.follower is None:
            return 0.0, 0.0
        rec = self.record
        if self._last_pose is not None:
            rec.driven_distance += float(np.hypot(*(pose[:2] - self._last_pose[:2])))
        self._last_pose = pose
        rec.drive_time_s += dt
        scale = self.coordinator.speed_scale(pose, self.remaining(pose), peers)
        if scale == 0.0 and self.coordinator.blocked_by_parked:
            self._blocked_time += dt
            if self._blocked_time >= self.replan_after:
                self._replan_around_parked(pose, peers)
                return 0.0, 0.0
        else:
            self._blocked_time = 0.0
        cmd = self.follower.step(pose, dt, speed_scale=scale)
        if cmd.done:
            self.state = State.ARRIVED
            rec.arrived = True
            rec.goal_error = self.follower.goal_error(pose)
            return 0.0, 0.0
        rec.goal_error = self.follower.goal_error(pose)
        return cmd.u, cmd.w

    def _replan_around_parked(self, pose, peers: Dict[str, Peer]) -> None:
        boxes = parked_obstacles({k: p for k, p in peers.items() if p.parked and k != self.robot},
                                 self.params.clearance, self.coordinator.params)
        self.log(f"{self.robot}: blocked by parked {self.coordinator.blocked_by_parked} for "
                 f"{self._blocked_time:.1f} s, replanning around it")
        self._blocked_time = 0.0
        r = self.plan_to(self.goal, pose, extra_obstacles=boxes)
        if not r:
            self.log(f"{self.robot}: no way around the parked robot ({r.reason}); waiting")
