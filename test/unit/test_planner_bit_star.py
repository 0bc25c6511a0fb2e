"""BIT*: the anytime contract, and its tree is a tree of free edges rooted at the start."""
import numpy as np

from path_planning.params import PlannerParams
from path_planning.planners import plan

from planning_cases import QUERIES, anytime_contract, env


def test_anytime_contract():
    anytime_contract("bit_star")


def test_tree_edges_are_free_and_rooted_at_the_start():
    oset, _, start, goal = QUERIES["prueba3/r2"]      # the start is inside the margin: the way-out rule
    world, _, checker = env(oset)
    r = plan(world, start, goal, PlannerParams(algorithm="bit_star", seed=3, iterations=1200), checker=checker)
    assert r, r.reason
    nodes, edges = r.tree_nodes, r.tree_edges
    children = edges[:, 1]
    assert len(np.unique(children)) == len(children) and 0 not in children      # one parent each; 0 is the root
    from path_planning.planners.problem import Problem
    problem = Problem(checker, start, goal)
    problem.validate()
    assert problem.edges_free(nodes[edges[:, 0]], nodes[edges[:, 1]]).all()
    assert r.nodes == len(edges)
