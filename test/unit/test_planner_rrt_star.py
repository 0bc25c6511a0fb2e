"""rrt_star: audited paths on every thesis query over many seeds; as an anytime planner its recorded
cost never increases and ends at the returned path's length; a cost target ends it early."""
import pytest

from path_planning.params import PlannerParams
from path_planning.planners import Status, plan

from planning_cases import MAZE, QUERIES, audited_runs, env

ALG = "rrt_star"


def test_audited_on_every_query():
    runs = audited_runs(ALG, sorted(QUERIES), range(8), iterations=1500)
    for name, rs in runs.items():
        floor = 6 if name in MAZE else 8
        assert sum(bool(r) for r in rs) >= floor, (name, [r.reason for r in rs if not r])
        for r in rs:
            assert r or r.status is Status.BUDGET_EXHAUSTED


def test_cost_history_is_monotone_and_ends_at_the_path():
    world, _, checker = env("prueba2:4,1,7")
    start, goal = QUERIES["prueba2/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm=ALG, seed=2, iterations=1500), checker=checker)
    h = r.stats["cost_history"]
    assert r and len(h) >= 1
    costs = [c for _, c in h]
    assert costs == sorted(costs, reverse=True) and costs[-1] == pytest.approx(r.raw_length, rel=1e-6)


def test_a_cost_target_ends_the_search_once_met():
    world, _, checker = env("prueba1")
    start, goal = QUERIES["prueba1/r2"][2:]
    opt = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker).length
    r = plan(world, start, goal, PlannerParams(algorithm=ALG, seed=1, iterations=20000, cost_target=1.3 * opt),
             checker=checker)
    assert r and r.raw_length <= 1.3 * opt and "target" in r.stats["stopped_by"] and r.iterations < 20000
