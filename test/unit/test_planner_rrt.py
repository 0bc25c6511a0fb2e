"""The thesis's RRT behind the contract: its budget ends the search honestly (iterations or time),
retries only make sense on BUDGET_EXHAUSTED. Its success floors and audits are in test_planners.py,
its pinned trees in test_thesis_pins.py."""
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan

from planning_cases import QUERIES, env


def test_an_exhausted_budget_is_budget_exhausted_and_names_it():
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="rrt", iterations=20, seed=0), checker=checker)
    assert r.status is Status.BUDGET_EXHAUSTED and r.status.retryable and "20 iterations" in r.reason
    assert r.iterations == 20 and not r.status.is_input_error


def test_a_time_limit_ends_the_search_before_the_iterations():
    """The room all seven Prueba 2 obstacles close (precheck off): the tree grows until the time limit."""
    world, _, checker = env("prueba2_all")
    p = PlannerParams(algorithm="rrt", iterations=10 ** 5, seed=0, time_limit=0.05, clock="cpu", precheck=False)
    r = plan(world, (5.0, -4.5), (0.0, -1.5), p, checker=checker)
    assert r.status is Status.BUDGET_EXHAUSTED and "0.05 s of cpu time" in r.reason
    assert 0 < r.iterations < 10 ** 5 and r.stats["cpu_s"] < 1.0
