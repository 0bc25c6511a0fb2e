"""Anytime path shortening: the anytime contract, and tighten() only ever shortens a valid path,
keeps it valid (the independent audit) and pulls it to the optimum's length around the corners."""
import numpy as np
import pytest

from path_planning.audit import audit_path
from path_planning.params import PlannerParams
from path_planning.planners import plan
from path_planning.planners.aps import tighten
from path_planning.planners.problem import Problem
from path_planning.planners.result import path_length
from path_planning.planners.termination import Termination

from planning_cases import MAZE, QUERIES, anytime_contract, env


def test_anytime_contract():
    anytime_contract("aps")


@pytest.mark.parametrize("name", MAZE)
def test_tighten_shortens_to_near_the_optimum_and_stays_valid(name):
    oset, _, start, goal = QUERIES[name]
    world, _, checker = env(oset)
    opt = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker).length
    problem = Problem(checker, start, goal)
    problem.validate()                      # r2's start is inside the margin: the way-out rule applies
    for seed in range(3):
        raw = plan(world, start, goal, PlannerParams(algorithm="rrt_connect", seed=seed), checker=checker).path
        lengths = []
        out = tighten(raw, problem, 60, 0.02, Termination(10 ** 6), 0, report=lambda p: lengths.append(path_length(p)))
        assert lengths == sorted(lengths, reverse=True) and lengths[0] <= path_length(raw)
        assert np.array_equal(out[0], start) and np.array_equal(out[-1], goal)
        ok, why = audit_path(out, world.boxes, 0.3, world.bounds, step=0.002)
        assert ok, (name, seed, why)
        assert path_length(out) <= 1.01 * opt, (name, seed, path_length(out) / opt)


def test_tighten_keeps_to_the_budget():
    oset, _, start, goal = QUERIES["prueba3/r1"]
    world, _, checker = env(oset)
    problem = Problem(checker, start, goal)
    problem.validate()
    raw = plan(world, start, goal, PlannerParams(algorithm="rrt_connect", seed=0), checker=checker).path
    stop = Termination(100)
    assert np.array_equal(tighten(raw, problem, 60, 0.02, stop, 100), raw) and "100 iterations" in stop.why
