"""The optimal reference behind the planner contract: :mod:`.visibility`'s reduced visibility graph
(box worlds only), searched by A*. Complete: no path in its graph means no path exists."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..paramspec import ParamSet
from . import visibility
from .problem import Problem
from .search import SearchGraph
from .termination import Termination

NAME = "visibility"
SUMMARY = "optimal reference: reduced visibility graph of the inflated boxes + A* (box worlds only)"
CAPABILITIES = frozenset({"box_only", "complete", "optimal"})
ITERATIONS = 1  # no sampling


@dataclass(frozen=True)
class Params(ParamSet):
    """No tunable parameters (the arc approximation is fixed by :mod:`.visibility`)."""

    PREFIX = NAME


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    """The visibility graph with start (node 0) and goal (last node); no sampling, no budget."""
    return visibility.solve(problem, None, rng)
