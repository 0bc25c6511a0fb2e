"""The package's errors: one base, a few kinds, one way to report them. ROS-free.

Everything a user can get wrong (a parameter, a world or map file, a goal, a command line) raises a
:class:`PathPlanningError` whose message names the value and the fix. Entry points catch the base
and hand it to :func:`report`, which prints ``prog: message`` (stderr, or the node's fatal log) and
returns :data:`EXIT_INPUT`. Subclassing ValueError keeps ``except ValueError`` callers working.
"""
from __future__ import annotations

import sys
from typing import Callable, Optional

EXIT_INPUT = 2   # bad input: nothing was started


class PathPlanningError(ValueError):
    """Base of every error the package raises on bad input."""


class ParamError(PathPlanningError):
    """A parameter (planner, controller, simulator, node, route) unknown, mistyped or out of range."""


class WorldError(PathPlanningError):
    """A world file or obstacle set that cannot be read or used."""


class MapError(PathPlanningError):
    """A map file (map_server format) that cannot be read, written or used."""


class SimError(PathPlanningError):
    """The simulator cannot do what was asked (a robot's URDF, an unknown robot, a bad command)."""


class SpawnError(SimError):
    """A robot whose spawn (or teleport) pose overlaps a wall or another robot."""


class GoalError(PathPlanningError):
    """A goal that cannot be used (out of the map, in a wall, in a frame tf cannot transform)."""


class ResultsError(PathPlanningError):
    """A results file (a run's JSON, runs.csv) that cannot be read as results rows."""


class UsageError(PathPlanningError):
    """A command line that cannot be run (a flag without its value, a value out of range)."""


def report(prog: str, exc: BaseException, log: Optional[Callable[[str], None]] = None) -> int:
    """Print ``prog: message`` the one way every entry point does; returns :data:`EXIT_INPUT`."""
    text = f"{prog}: {exc}"
    if log is None:
        print(text, file=sys.stderr)
    else:
        log(text)
    return EXIT_INPUT
