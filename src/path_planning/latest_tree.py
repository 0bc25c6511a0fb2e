"""The latest planar transform of every tf frame, composed into poses without a tf2 lookup.

A planner asks every tick where each robot of the fleet is *now*. Through tf2's Python binding each
such lookup builds a TransformStamped out of genpy objects (about 50 µs), and with eight robots the
lookups were a fifth of a planner's CPU. This tree keeps, per child frame, its parent, its latest
stamp and its (x, y, yaw), as the /tf messages come, and composes a chain in a few microseconds.

A pose is the latest transform of each link composed (tf2's ``Time(0)`` interpolates every link to
the oldest link's latest stamp instead; the two agree when the links come together, as the
simulator's do). Its stamp is the oldest link's, static links have none. Frames are named as tf2
names them (no leading ``/``). ROS-free: the node feeds it from its tf listener's callbacks.
"""
from __future__ import annotations

from typing import Dict, Optional, Tuple

from path_planning.geometry import Pose, compose

MAX_DEPTH = 32   # links followed up a chain at most (a tree deeper than this is a loop)


class LatestTree:
    def __init__(self):
        self._links: Dict[str, Tuple[str, Optional[float], Pose]] = {}   # child -> (parent, stamp, pose)

    def set(self, parent: str, child: str, stamp: Optional[float], pose: Pose) -> None:
        """``child``'s pose in ``parent`` at ``stamp`` (None: static). A stamp older than the one
        held is ignored (the latest is what ``Time(0)`` means); otherwise the new link replaces the
        old one, parent included (tf allows one parent per frame)."""
        child, parent = child.lstrip("/"), parent.lstrip("/")
        held = self._links.get(child)
        if held is not None and stamp is not None and held[1] is not None and stamp < held[1]:
            return
        self._links[child] = (parent, stamp, pose)

    def stamp(self, child: str) -> Optional[float]:
        """The latest stamp of ``child``'s own link, None when unknown or static."""
        held = self._links.get(child)
        return None if held is None else held[1]

    def pose(self, target: str, frame: str) -> Optional[Tuple[Pose, Optional[float]]]:
        """(``frame``'s pose in ``target``, the oldest stamp on the way) when ``frame``'s chain of
        parents reaches ``target``, else None (unknown frames, another tree, or a loop)."""
        pose: Pose = (0.0, 0.0, 0.0)
        oldest: Optional[float] = None
        for _ in range(MAX_DEPTH):
            if frame == target:
                return pose, oldest
            held = self._links.get(frame)
            if held is None:
                return None
            frame, stamp, link = held
            pose = compose(link, pose)
            if stamp is not None and (oldest is None or stamp < oldest):
                oldest = stamp
        return None

    def clear(self, keep_static: bool = True) -> None:
        """Forget the timed links (a restarted simulator's clock starts again); static ones stay
        unless ``keep_static`` is false, as in tf2's buffer."""
        self._links = {c: v for c, v in self._links.items() if keep_static and v[1] is None}
