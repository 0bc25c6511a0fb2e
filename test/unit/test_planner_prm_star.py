"""PRM*: the anytime contract, and its roadmap's edges are all free."""
from path_planning.params import PlannerParams
from path_planning.planners import plan

from planning_cases import QUERIES, anytime_contract, env


def test_anytime_contract():
    anytime_contract("prm_star")


def test_roadmap_edges_are_free():
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="prm_star", seed=0, iterations=800), checker=checker)
    e = r.tree_edges
    assert len(e) and checker.segments_free(r.tree_nodes[e[:, 0]], r.tree_nodes[e[:, 1]]).all()
