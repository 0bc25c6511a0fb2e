"""Lazy PRM: audited paths on every thesis query over many seeds; it checks far fewer edges than it
links, and the edges it reports are the checked-free ones."""
from path_planning.params import PlannerParams
from path_planning.planners import plan

from planning_cases import QUERIES, audited_runs, env


def test_audited_on_every_query():
    runs = audited_runs("lazy_prm", sorted(QUERIES), range(8))
    for name, rs in runs.items():
        assert all(rs), (name, [r.reason for r in rs if not r])


def test_only_path_edges_are_checked_and_reported_edges_are_free():
    world, _, checker = env("prueba1")
    start, goal = QUERIES["prueba1/r2"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="lazy_prm", seed=0), checker=checker)
    assert r and 0 < r.stats["edge_checks"] < 10 * len(r.tree_nodes)
    e = r.tree_edges
    assert checker.segments_free(r.tree_nodes[e[:, 0]], r.tree_nodes[e[:, 1]]).all()
