"""RRT-Connect: audited paths on every thesis query over many seeds (its default budget finds the
maze's corridors every time), the joining edge valid, and an honest status when the budget is short."""
import numpy as np

from path_planning.audit import audit_path
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan

from planning_cases import QUERIES, env


def test_every_thesis_query_every_seed_audited():
    for name, (o_rrt, _, start, goal) in sorted(QUERIES.items()):
        world, _, checker = env(o_rrt)
        for s in range(30):
            r = plan(world, start, goal, PlannerParams(algorithm="rrt_connect", seed=s), checker=checker)
            assert r, (name, s, r.reason)
            ok, why = audit_path(r.path, world.boxes, 0.3, world.bounds, step=0.01)
            assert ok, (name, s, why)
            assert np.array_equal(r.path[0], start) and np.array_equal(r.path[-1], goal)


def test_the_two_trees_form_one_tree_when_they_meet():
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="rrt_connect", seed=3), checker=checker)
    assert r and len(r.tree_edges) == len(r.tree_nodes) - 1
    a, b = r.tree_nodes[r.tree_edges[:, 0]], r.tree_nodes[r.tree_edges[:, 1]]
    assert checker.segments_free(a, b).all()


def test_a_short_budget_is_budget_exhausted():
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="rrt_connect", seed=0, iterations=5), checker=checker)
    assert r.status is Status.BUDGET_EXHAUSTED and "5 iterations" in r.reason and r.iterations == 5
