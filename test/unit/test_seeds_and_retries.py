"""Seeds come from one helper (SeedSequence over base, robot, trial, attempt) and never collide; a
mission retries only when the budget ran out, never on a proven INFEASIBLE query."""
import itertools

from path_planning.mission import Mission
from path_planning.params import PlannerParams
from path_planning.planners import Status, derive_seed
from path_planning.world import build_world


def test_derived_seeds_are_distinct_and_repeatable():
    keys = list(itertools.product(range(3), ("r1", "r2"), range(4), range(4)))
    seeds = [derive_seed(*k) for k in keys]
    assert len(set(seeds)) == len(keys) and all(0 <= s < 2 ** 63 for s in seeds)
    assert seeds == [derive_seed(*k) for k in keys]
    assert derive_seed(1, "r1", 0, 1) != derive_seed(2, "r2", 0, 0)   # r1's retry is not r2's stream


def test_mission_retries_only_on_budget_exhausted():
    world, _ = build_world(obstacles="prueba3")
    logs = []
    m = Mission("r1", world, PlannerParams(algorithm="rrt", iterations=5, seed=4), retries=2, log=logs.append)
    r = m.plan_to((-1.0, 4.5), (1.0, -2.0))
    assert r.status is Status.BUDGET_EXHAUSTED and m.record.attempts == 3 and len(logs) == 2
    assert r.seed == derive_seed(4, "r1", 0, 2)   # the first attempt used 4 itself, as the thesis
    world, _ = build_world(obstacles="prueba2_all")
    logs.clear()
    m = Mission("r1", world, PlannerParams(algorithm="rrt", seed=4), retries=2, log=logs.append)
    r = m.plan_to((5.0, -4.5), (0.0, -1.5))
    assert r.status is Status.INFEASIBLE and m.record.attempts == 1 and not logs
