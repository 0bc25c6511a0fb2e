"""One robot's mission: plan from where it is to a goal, then drive the path, coordinating with the
other robots of the fleet (:mod:`path_planning.coordination`: yield, give way to a siding, resolve
deadlocks). The planner node is a thin ROS shell around this class. ROS-free.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field, replace
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from path_planning.collision import CollisionChecker, CompositeChecker
from path_planning.control import ControllerParams, PathFollower
from path_planning.coordination import (CoordinationParams, Coordinator, DeadlockDetector, Peer,
                                        parked_obstacles, rank_of, remaining_path, robot_box,
                                        siding_candidates)
from path_planning.metrics import RunRecord
from path_planning.obstacle_layer import ObstacleLayer, ObstacleLayerParams
from path_planning.params import PlannerParams
from path_planning.planners import derive_seed, make_checker, plan
from path_planning.planners.result import PlanResult
from path_planning.watchdog import ProgressWatchdog, Verdict, WatchdogParams
from path_planning.world import World

SIDING_TRIES = 12   # nearest siding candidates tried before giving up for this step
SETTLED_SPEED = 0.005   # m/s: below this for SETTLE_TIME the robot is at rest and its goal error final
SETTLE_TIME = 0.3       # s (sim)
COUNTED_TICK = 0.5      # s (sim): the most one tick adds to the watchdog's and the deadlock detector's
                        # clocks; on a loaded host at rtf 0 a tick can span seconds the robot was not steered


class State(enum.Enum):
    IDLE = "idle"          # no goal yet, or the last goal was refused / not reachable
    DRIVING = "driving"    # to the goal, or to a siding while giving way (``Mission.siding``)
    ARRIVED = "arrived"
    ABORTED = "aborted"    # the watchdog gave up, or a new obstacle left no way round: robot stopped


@dataclass(frozen=True)
class Event:
    """Something a control step did: ``kind`` is replanned | arrived | blocked | gave_way | deadlock | starving."""

    kind: str
    detail: str = ""


@dataclass
class Tick:
    """What ``Mission.tick`` returns: the (u, w) command and what happened in this step."""

    u: float = 0.0
    w: float = 0.0
    events: List[Event] = field(default_factory=list)

    @property
    def command(self) -> Tuple[float, float]:
        return self.u, self.w

    def has(self, *kinds: str) -> bool:
        return any(e.kind in kinds for e in self.events)


class Mission:
    """Plan and follow for one robot.

    ``plan_to(goal, pose)`` plans (the result's status says whether the goal was accepted);
    ``tick(pose, peers, dt)`` returns a :class:`Tick` at the control rate; ``dt`` is the sim time
    since the last tick. ``layer`` holds what the laser sees that the world lacks (the caller feeds
    it); a new obstacle on the path makes the robot replan, and the progress ``watchdog`` replans and
    then aborts a robot that stops getting closer. ``take_outcome()`` is True once per goal, when its
    result is final (arrived and at rest, or aborted).
    """

    def __init__(self, robot: str, world: World, params: PlannerParams, priority: int = 0,
                 controller: Optional[ControllerParams] = None,
                 coordination: Optional[CoordinationParams] = None,
                 retries: int = 0, log: Callable[[str], None] = lambda s: None,
                 watchdog: Optional[WatchdogParams] = None, layer: Optional[ObstacleLayerParams] = None):
        self.robot = robot
        self.world = world
        self.params = params
        self.controller = controller or ControllerParams()
        self.coordinator = Coordinator(robot, priority, coordination)
        self.detector = DeadlockDetector(self.coordinator.params)
        self.retries = int(retries)
        self.log = log
        self.checker = make_checker(world, params)   # built once, outside the measured planning time
        self._own_checker = True
        self.state = State.IDLE
        self.follower: Optional[PathFollower] = None
        self.result: Optional[PlanResult] = None
        self.record: Optional[RunRecord] = None
        self.goal: Optional[np.ndarray] = None
        self.siding: Optional[np.ndarray] = None   # where the robot drives while giving way
        self.returning = False                     # it reached this goal once (ranks below the others)
        self.waited, self.starving = 0.0, False
        self.waiting_for: Optional[str] = None
        self._last_pose: Optional[np.ndarray] = None
        self._remaining = None   # (follower, (x, y), its remaining path)
        self._plans = 0
        self._strikes: Dict[str, int] = {}
        self._around: Dict[str, object] = {}        # parked robots this goal's replans plan around
        self.layer = ObstacleLayer(world, layer)
        self.watchdog = ProgressWatchdog(watchdog or WatchdogParams())
        self._layer_seen = self.layer.version
        self._settle = 0.0
        self._final = False     # the current goal's result is final
        self._taken = False     # ... and take_outcome() has said so

    @property
    def done(self) -> bool:
        """Parked or returning: ranks below every robot still on its way."""
        return self.state != State.DRIVING or self.returning

    def peer(self, pose: Sequence[float]) -> Peer:
        """What the other robots know of this one (the ROS node announces the same on its topics)."""
        return Peer(self.robot, self.coordinator.priority, pose, self.remaining(pose),
                    parked=self.state != State.DRIVING, returning=self.returning, starving=self.starving)

    @property
    def rank(self):
        return rank_of(self.coordinator.priority, self.done, self.robot, self.starving)

    # -- planning ------------------------------------------------------------------------------------
    def plan_to(self, goal: Sequence[float], pose: Sequence[float], extra_obstacles=(), run_id: str = "") -> PlanResult:
        """Plan a new goal from ``pose`` (around ``extra_obstacles``, kept for this goal's replans);
        on success the robot starts driving, else it stays put."""
        self._around = {b.name: b for b in extra_obstacles}
        result, attempts, params = self._solve(goal, pose, *self._with_boxes(
            tuple(extra_obstacles) + self._layer_boxes(pose), self.params))
        start = (float(pose[0]), float(pose[1]))
        self.record = RunRecord.planned(result, params, self.robot, start, goal, run_id=run_id, attempts=attempts)
        self.result = result
        self.siding, self.returning, self._strikes = None, False, {}
        self.waited, self.starving = 0.0, False   # s waited or giving way on this goal; ranks first once long
        if result:
            self.goal = np.asarray(goal[:2], dtype=float)
            self._final = self._taken = False
            self._drive(result.path, pose, recovery=False)
        else:
            self.state, self.follower, self.goal = State.IDLE, None, None
        return result

    def _solve(self, goal, pose, world, checker):
        base = self.params
        trial = self._plans       # every plan (a new goal, a replan) is a trial of its own
        self._plans += 1
        start, goal = (float(pose[0]), float(pose[1])), (float(goal[0]), float(goal[1]))
        attempts = 0
        while True:
            # the first plan keeps the configured seed (the thesis's runs repeat exactly); replans and
            # retries draw streams of their own
            params = base if base.seed is None or trial == attempts == 0 else \
                replace(base, seed=derive_seed(base.seed, self.robot, trial, attempts))
            result = plan(world, start, goal, params, checker=checker)
            attempts += 1
            if not result.status.retryable or attempts > self.retries:
                break
            # the budget ran out (not a query with no path): another seed may succeed
            self.log(f"{self.robot} {params.algorithm}: {result.status.name}: {result.reason}; retry {attempts} "
                     f"of {self.retries} with a new seed")
        return result, attempts, params

    def _drive(self, path, pose, recovery: bool = True) -> None:
        self.follower = PathFollower(path, self.controller)
        self.state = State.DRIVING
        self._last_pose = np.asarray(pose, dtype=float)
        self.detector.reset(pose)
        self.watchdog.start(self.follower.path.length, recovery=recovery)

    def _replan(self, pose, why: str = "") -> Optional[PlanResult]:
        """Plan the current goal again from ``pose``, around the parked robots found blocking this
        goal so far: the same run, one more replan."""
        world, checker = self._with_boxes(tuple(self._around.values()) + self._layer_boxes(pose), self.params)
        result, _, _ = self._solve(self.goal, pose, world, checker)
        if not result:
            self.log(f"{self.robot}: replanning {why} failed ({result.reason or result.status.value})")
            return None
        self.record.replans += 1
        self.result = result
        self.siding = None
        self._drive(result.path, pose)
        return result

    def _layer_boxes(self, pose) -> tuple:
        """The obstacle layer's boxes for a plan from ``pose`` (none under the robot itself)."""
        self._layer_seen = self.layer.version
        return tuple(self.layer.boxes(exclude=pose, exclude_radius=0.15))

    def _with_boxes(self, boxes, params: PlannerParams):
        """The world and checker with ``boxes`` (robots) added, on the map checker when one is used."""
        if not boxes and params.clearance == self.params.clearance:
            return self.world, self.checker
        world = self.world.with_boxes(boxes)
        if self._own_checker:
            return world, make_checker(world, params)
        return world, CompositeChecker([self.checker, make_checker(World(tuple(boxes), bounds=self.checker.bounds), params)])

    def use_checker(self, checker: CollisionChecker) -> None:
        """Plan on ``checker`` from now on (a map in place of the world's boxes)."""
        self.checker = checker
        self._own_checker = False

    def cancel(self) -> None:
        """Drop the goal: the robot stops (``tick`` returns zero) until the next ``plan_to``."""
        self.state, self.follower, self.goal, self.siding = State.IDLE, None, None, None

    # -- driving -------------------------------------------------------------------------------------
    def remaining(self, pose: Sequence[float]) -> np.ndarray:
        """What this robot announces to the others: its remaining path, or its position when parked
        (the tick's, reused by the node when the pose is the same: it is read, never written)."""
        if self.state == State.DRIVING and self.follower is not None:
            at, held = (float(pose[0]), float(pose[1])), self._remaining
            if held is None or held[0] is not self.follower or held[1] != at:
                held = self._remaining = self.follower, at, remaining_path(self.follower.path.points, pose)
            return held[2]
        return np.asarray(pose[:2], dtype=float).reshape(1, 2)

    def tick(self, pose: Sequence[float], peers: Dict[str, Peer], dt: float) -> Tick:
        """One control step: the command, and the events of the step (the state machine, the
        coordination and the run's driving columns advance)."""
        pose = np.asarray(pose, dtype=float)
        out = Tick()
        if self.record is not None and self.record.arrived and not self._final:
            if self.state == State.ARRIVED:
                self._settling(pose, dt)
            else:
                self._final = True   # it left the goal (giving way) before coming to rest
        if self.state in (State.ARRIVED, State.IDLE, State.ABORTED):
            d = self.coordinator.decide(pose, self.remaining(pose), peers, done=True)
            if d.give_way_to:
                self._give_way(pose, peers, d.give_way_to, out)
            return out
        if self.state != State.DRIVING or self.follower is None:
            return out
        rec = self.record
        if rec is not None:
            if self._last_pose is not None:
                rec.driven_distance += float(np.hypot(*(pose[:2] - self._last_pose[:2])))
            rec.drive_time_s += dt
        self._last_pose = pose
        rest = self.remaining(pose)
        d = self.coordinator.decide(pose, rest, peers, done=self.done, siding=self.siding, starving=self.starving)
        if d.give_way_to and self._give_way(pose, peers, d.give_way_to, out):
            return out
        if d.waiting_for != self.waiting_for and d.waiting_for is not None:
            out.events.append(Event("blocked", d.reason))
        self.waiting_for = d.waiting_for
        counted = min(dt, COUNTED_TICK)
        if not self.done and (d.scale == 0.0 or d.waiting_for is not None or self.siding is not None):
            self.waited += counted
            starve_after = self.coordinator.params.starve_after
            if not self.starving and self.waited >= starve_after:
                self.starving = True
                out.events.append(Event("starving", f"waited or gave way {starve_after:.0f} s on this goal: "
                                                    f"ranks above the robots that have not"))
        blocker = self.detector.update(pose, peers.get(d.waiting_for) if d.waiting_for else None, counted)
        if blocker is not None:
            self._resolve_deadlock(pose, peers, blocker, d.reason, out)
            return out
        if self.layer.version != self._layer_seen:
            if not self._check_layer(pose, out):
                return out
            rest = self.remaining(pose)   # it may have replanned
        verdict = self.watchdog.update(float(np.sum(np.linalg.norm(np.diff(rest, axis=0), axis=1))), counted,
                                       waiting=d.scale == 0.0 or d.waiting_for is not None)
        if verdict != Verdict.OK and not self._recover(pose, verdict, out):
            return out
        cmd = self.follower.step(pose, dt, speed_scale=d.scale)
        if not cmd.done:
            if self.goal is not None:
                rec.goal_error = float(np.hypot(*(pose[:2] - self.goal)))
            out.u, out.w = cmd.u, cmd.w
            return out
        if self.siding is not None and self.goal is None:
            self.siding, self.state = None, State.IDLE     # an idle robot moved out of the way: it stays
            return out
        if self.siding is not None:
            self.log(f"{self.robot}: at the siding ({self.siding[0]:.2f}, {self.siding[1]:.2f}), planning to the goal")
            if self._replan(pose, why="from the siding"):
                out.events.append(Event("replanned", "from the siding to the goal"))
            else:
                self.log(f"{self.robot}: cannot plan from the siding to the goal: stopped there")
                self.state, self.siding = (State.ARRIVED if self.returning else State.IDLE), None
                if not self.returning:
                    rec.reason = "no path from the siding to the goal"
            return out
        self.state = State.ARRIVED
        self.returning = True
        rec.arrived = True
        rec.goal_error = self.follower.goal_error(pose)
        self._settle = 0.0
        out.events.append(Event("arrived", f"goal error {rec.goal_error:.3f} m"))
        return out

    # -- faults: obstacles the world lacks, no progress, coming to rest ----------------------------------
    def _check_layer(self, pose, out: Tick) -> bool:
        """The layer changed: replan if a new obstacle is on the path. False when the robot aborted."""
        self._layer_seen = self.layer.version
        boxes = self.layer.boxes(exclude=pose, exclude_radius=0.15)
        name = self.layer.blocking(self.remaining(pose), self.params.clearance * 0.9, boxes, skip=self.params.clearance)
        if name is None:
            return True
        self.log(f"{self.robot}: obstacle {name} (not in the world file) on my path, replanning around it")
        return self._replan_or_abort(pose, f"obstacle {name} on the path", out)

    def _recover(self, pose, verdict: Verdict, out: Tick) -> bool:
        """The watchdog fired: replan (RECOVER) or give up (ABORT). False when the robot aborted."""
        if verdict == Verdict.ABORT:
            self.abort(self.watchdog.reason)
            return False
        self.log(f"{self.robot}: {self.watchdog.reason}; recovery: replanning from here with what the laser sees")
        return self._replan_or_abort(pose, self.watchdog.reason, out)

    def _replan_or_abort(self, pose, why: str, out: Tick) -> bool:
        goal = self.goal if self.siding is None else self.siding
        if self.siding is not None:   # on the way to a siding: any way to it will do
            world, checker = self._with_boxes(tuple(self._around.values()) + self._layer_boxes(pose), self.params)
            r = plan(world, pose[:2], goal, self.params, checker=checker)
            if r:
                self._drive(r.path, pose)
                out.events.append(Event("replanned", why))
                return True
        elif self._replan(pose, why=f"({why})"):
            out.events.append(Event("replanned", why))
            return True
        self.abort(f"{why}, and no way round")
        return False

    def resume(self, pose, why: str) -> bool:
        """Replan the goal being driven from ``pose`` (the robot was moved, e.g. by a restarted
        simulator); abort it when there is no path. False when it aborted."""
        return self.state != State.DRIVING or self._replan_or_abort(pose, why, Tick())

    def abort(self, reason: str) -> None:
        """Give the goal up: the robot stops and the record says why."""
        if self.record is not None:
            self.record.status, self.record.reason = "ABORTED", reason
            if self.goal is not None and self._last_pose is not None:
                self.record.goal_error = float(np.hypot(*(self._last_pose[:2] - self.goal)))
        self.state, self.follower, self.goal, self.siding = State.ABORTED, None, None, None
        self._final = True
        self.log(f"{self.robot}: ABORTED: {reason}")

    def _settling(self, pose, dt: float) -> None:
        """After arrival: the goal error is taken once the robot has come to rest. A step of no sim
        time (two ticks at one /clock) says nothing about the speed: it neither counts nor resets."""
        if dt <= 0 and self._last_pose is not None:
            return
        moved = float(np.hypot(*(pose[:2] - self._last_pose[:2]))) if self._last_pose is not None else 0.0
        self._last_pose = pose
        if self.goal is not None:
            self.record.goal_error = float(np.hypot(*(pose[:2] - self.goal)))
        self._settle = self._settle + dt if dt > 0 and moved <= SETTLED_SPEED * dt else 0.0
        if self._settle >= SETTLE_TIME:
            self._final = True

    def take_outcome(self) -> bool:
        """True once when the current goal's result became final."""
        if self._final and not self._taken:
            self._taken = True
            return True
        return False

    def _give_way(self, pose, peers: Dict[str, Peer], to: List[str], out: Tick, blocked: bool = False) -> bool:
        """Drive to the nearest siding outside the band of every higher-ranked moving peer's path."""
        p = self.coordinator.params
        others = [q for q in peers.values() if q.name != self.robot]
        higher = [q for q in others if q.rank < self.rank and not q.parked]
        avoid = [q.remaining for q in higher] + [peers[n].remaining for n in to if n in peers]
        points = [q.pose for q in others] + [q.remaining[-1] for q in others]
        boxes = []
        for q in others:   # plan around the robots near by, leaving this robot's own position outside
            dist = float(np.hypot(q.pose[0] - pose[0], q.pose[1] - pose[1]))
            half = min(p.safe_distance - self.params.clearance + 0.05, dist - self.params.clearance - 0.05)
            if half > 0.02 and dist < p.siding_radius + p.safe_distance:
                boxes.append(robot_box(q.name, q.pose, half))
        # exact and deterministic on the world's boxes; on a map, the robot's own planner
        params = (PlannerParams(algorithm="visibility", clearance=self.params.clearance) if self._own_checker
                  else self.params)
        world, checker = self._with_boxes(boxes, params)
        for c in siding_candidates(checker, pose, avoid, points, p)[:SIDING_TRIES]:
            r = plan(world, pose[:2], c, params, checker=checker)
            if r:
                if self.record is not None:
                    self.record.replans += 1
                was_done = self.done
                self.siding = np.asarray(c, dtype=float)
                self._drive(r.path, pose, recovery=False)   # giving way is not a failed recovery
                self.returning = was_done and self.record is not None and self.record.arrived
                self.waiting_for = None
                self.log(f"{self.robot}: giving way to {', '.join(to)}: to the siding ({c[0]:.2f}, {c[1]:.2f})")
                out.events.append(Event("gave_way", f"to {', '.join(to)}, siding ({c[0]:.2f}, {c[1]:.2f})"))
                return True
        if self.siding is None or blocked:
            self.log(f"{self.robot}: in the way of {', '.join(to)} and no siding within {p.siding_radius:.1f} m")
        return False

    def _resolve_deadlock(self, pose, peers: Dict[str, Peer], blocker: str, reason: str, out: Tick) -> None:
        """Waiting without progress: replan around a parked blocker, give way to a higher-ranked one;
        a lower-ranked one should give way itself, and after two periods this robot gives way anyway."""
        out.events.append(Event("deadlock", f"no progress for {self.coordinator.params.deadlock_after:.0f} s: {reason}"))
        self.log(f"{self.robot}: deadlock: no progress for {self.coordinator.params.deadlock_after:.1f} s ({reason})")
        q = peers.get(blocker)
        if q is None:
            return
        if q.parked:
            self._around[q.name] = parked_obstacles({q.name: q}, self.params.clearance, self.coordinator.params)[0]
            if self._replan(pose, why=f"around the parked {q.name}"):
                out.events.append(Event("replanned", f"around the parked {q.name}"))
            return
        strikes = self._strikes[blocker] = self._strikes.get(blocker, 0) + 1
        if q.rank < self.rank or strikes >= 2:
            self._give_way(pose, peers, [blocker], out, blocked=True)
