"""Informed RRT*: the anytime contract, and its samples lie in the informed ellipse."""
import numpy as np

from path_planning.planners.informed_rrt_star import ellipse_sampler
from path_planning.planners.problem import Problem

from planning_cases import anytime_contract, env


def test_anytime_contract():
    anytime_contract("informed_rrt_star")


def test_samples_lie_in_the_ellipse_and_the_region():
    _, _, checker = env("prueba1")
    problem = Problem(checker, (3.0, -2.0), (-2.5, -0.5))
    pts = ellipse_sampler(problem, np.random.default_rng(0))(7.0, 2000)
    d = np.hypot(*(pts - problem.start).T) + np.hypot(*(pts - problem.goal).T)
    x0, x1, y0, y1 = problem.region
    assert len(pts) == 2000 and np.all(d <= 7.0 + 1e-9)
    assert np.all((pts[:, 0] >= x0) & (pts[:, 0] <= x1) & (pts[:, 1] >= y0) & (pts[:, 1] <= y1))
