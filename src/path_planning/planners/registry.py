"""The planners, by name. Each is one module exporting ``NAME``, ``SUMMARY``, a frozen ``Params``
dataclass of declared parameters (:mod:`path_planning.paramspec`), ``CAPABILITIES`` and
``solve(problem, params, rng, stop) -> SearchGraph``. Adding a planner is one module listed here and
its test file ``test/unit/test_planner_<name>.py`` (a unit test fails without it).

Capabilities: ``thesis`` (the thesis's planners: the menu's choices), ``thesis_walk`` (supports the
thesis's greedy extraction), ``anytime`` (keeps improving until the budget; reports cost over time),
``roadmap`` (a graph with cycles, searched by A*), ``box_only`` (needs a box world, not a grid),
``complete`` (no path found means none exists), ``optimal``.
"""
from __future__ import annotations

from types import ModuleType
from typing import List, Tuple

from . import aps, bit_star, informed_rrt_star, lazy_prm, prm, prm_star, rrt, rrt_connect, rrt_star, visibility_planner

_MODULES: Tuple[ModuleType, ...] = (rrt, prm, rrt_connect, rrt_star, informed_rrt_star, prm_star, lazy_prm,
                                      aps, bit_star, visibility_planner)
DEFAULT = "rrt_connect"   # what `plan` and the node use when no algorithm is named (params/planner.yaml says it too)
THESIS = tuple(m.NAME for m in _MODULES if "thesis" in m.CAPABILITIES)


def modules() -> Tuple[ModuleType, ...]:
    return _MODULES


def names() -> List[str]:
    return [m.NAME for m in _MODULES]


def module(name: str) -> ModuleType:
    for m in _MODULES:
        if m.NAME == name:
            return m
    raise KeyError(f"no planner {name!r}; registered: {', '.join(names())}")


def has(name: str, capability: str) -> bool:
    return capability in module(name).CAPABILITIES
