"""RRT*: the anytime contract (audited over seeds, monotone cost history, cost target), and rewiring
keeps a tree whose recorded costs are the path lengths through it."""
import numpy as np

from path_planning.params import PlannerParams
from path_planning.planners import plan

from planning_cases import QUERIES, anytime_contract, env


def test_anytime_contract():
    anytime_contract("rrt_star")


def test_result_is_a_tree_of_free_edges():
    world, _, checker = env("prueba1")
    start, goal = QUERIES["prueba1/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="rrt_star", seed=0, iterations=800), checker=checker)
    e = r.tree_edges
    assert r and len(e) == len(r.tree_nodes) - 1 and len(np.unique(e[:, 1])) == len(e)   # one parent each
    assert checker.segments_free(r.tree_nodes[e[:, 0]], r.tree_nodes[e[:, 1]]).all()
