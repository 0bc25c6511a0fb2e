"""Informed RRT* (Gammell, Srinivasa and Barfoot 2014): RRT* that, once a solution of cost c_best
exists, samples only the prolate ellipse {x : |x − start| + |x − goal| ≤ c_best} (uniformly, by
scaling and rotating the unit disc) — the only states that can improve the solution — so the tree
concentrates where the path can still get shorter. Each new incumbent is also shortcut (the
problem's motion validator, so it stays valid), which lowers c_best and shrinks the ellipse sooner.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..paramspec import param
from . import rrt_star
from .problem import Problem
from .search import SearchGraph
from .smoothing import shortcut
from .termination import Termination

NAME = "informed_rrt_star"
SUMMARY = "Informed RRT* (Gammell et al. 2014): RRT* sampling the ellipse that can still improve the path"
CAPABILITIES = frozenset({"anytime"})
ITERATIONS = 3000


@dataclass(frozen=True)
class Params(rrt_star.Params):
    """Informed RRT*: RRT*'s parameters, plus the incumbent's shortcut attempts."""

    PREFIX = NAME
    shortcuts: int = param(60, "random shortcut attempts on each new incumbent path (0: none)", "", 0, 10 ** 5,
                           integer=True)


def ellipse_sampler(problem: Problem, rng: np.random.Generator):
    """``sample(c_best, n)``: n points uniform in the informed ellipse ∩ the sampling region."""
    a, b = problem.start, problem.goal
    c_min = float(np.hypot(*(b - a)))
    centre = (a + b) / 2.0
    ang = math.atan2(b[1] - a[1], b[0] - a[0])
    rot = np.array([[math.cos(ang), -math.sin(ang)], [math.sin(ang), math.cos(ang)]])
    x0, x1, y0, y1 = problem.region

    def sample(c_best: float, n: int) -> np.ndarray:
        r1 = c_best / 2.0
        r2 = math.sqrt(max(c_best ** 2 - c_min ** 2, 0.0)) / 2.0
        out = np.zeros((0, 2))
        for _ in range(100):
            m = max(4 * n, 16)
            rad = np.sqrt(rng.random(m))
            th = rng.random(m) * 2.0 * math.pi
            pts = np.column_stack([r1 * rad * np.cos(th), r2 * rad * np.sin(th)]) @ rot.T + centre
            pts = pts[(pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1)]
            out = np.vstack([out, pts])
            if len(out) >= n:
                return out[:n]
        return problem.sample(rng, n)   # the ellipse is (almost) outside the region: plain sampling
    return sample


def solve(problem: Problem, p: Params, rng: np.random.Generator, stop: Termination) -> SearchGraph:
    refine = (lambda path: shortcut(path, problem, rng, p.shortcuts)) if p.shortcuts else None
    return rrt_star.grow(problem, p, rng, stop, informed_sample=ellipse_sampler(problem, rng), refine=refine)
