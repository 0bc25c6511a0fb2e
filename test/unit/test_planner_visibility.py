"""The optimal reference behind the contract: complete, so no path in its graph is INFEASIBLE; it
needs a box world. Its optimality and audits: test_planners.py."""
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan

from planning_cases import QUERIES, env


def test_no_path_in_the_visibility_graph_is_infeasible():
    world, _, checker = env("prueba2_all")
    r = plan(world, (0.0, -1.5), (5.0, -4.5), PlannerParams(algorithm="visibility", precheck=False), checker=checker)
    assert r.status is Status.INFEASIBLE and not r.status.retryable


def test_every_thesis_query_has_an_optimal_path():
    for name, (o_rrt, _, start, goal) in QUERIES.items():
        world, _, checker = env(o_rrt)
        r = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker)
        assert r and r.length > 0, (name, r.reason)
