"""Shared data for the planning tests: the thesis's queries and worlds (shared/reference)."""
import functools
import os

from path_planning.collision import BoxChecker
from path_planning.world import build_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORLD = os.path.join(ROOT, "worlds", "mundo.world")
OBSTACLES = os.path.join(ROOT, "params", "obstacles.yaml")

# name: (obstacle set for RRT/visibility, obstacle set for PRM, start, goal)
QUERIES = {
    "prueba1/r1": ("prueba1", "prueba1", (3.0, -2.0), (-2.5, -0.5)),
    "prueba1/r2": ("prueba1", "prueba1", (2.0, 3.0), (-0.5, -4.0)),
    "prueba2/r1": ("prueba2:4,1,7", "prueba2:4,1,7", (0.0, -1.5), (5.0, -4.5)),
    "prueba2/r2": ("prueba2:4,1,7", "prueba2:4,1,7", (-5.0, -1.0), (-3.0, 4.5)),
    "prueba3/r1": ("prueba3", "prueba3_prm_r1", (1.0, -2.0), (-1.0, 4.5)),
    "prueba3/r2": ("prueba3", "prueba3_prm_r2", (5.5, -1.5), (-3.0, -3.5)),
}
MAZE = ("prueba3/r1", "prueba3/r2")


@functools.lru_cache(maxsize=None)
def env(oset: str):
    """(world, obstacle set, exact checker at 0.3 m), built once per test session."""
    world, s = build_world(WORLD, oset, OBSTACLES)
    return world, s, BoxChecker(world, 0.3)


def audited_runs(algorithm, queries, seeds, **shared):
    """Plan every query × seed with ``algorithm``; every success re-checked by the independent audit.
    Returns {query: [PlanResult]}."""
    import numpy as np
    from path_planning.audit import audit_path
    from path_planning.params import PlannerParams
    from path_planning.planners import plan

    out = {}
    for name in queries:
        o_rrt, _, start, goal = QUERIES[name]
        world, _, checker = env(o_rrt)
        runs = []
        for s in seeds:
            r = plan(world, start, goal, PlannerParams.from_dict(dict(algorithm=algorithm, seed=s, **shared)),
                     checker=checker)
            if r:
                for path in (r.raw_path, r.path):
                    ok, why = audit_path(path, world.boxes, 0.3, world.bounds, step=0.01)
                    assert ok, (algorithm, name, s, why)
                assert np.array_equal(r.path[0], start) and np.array_equal(r.path[-1], goal)
            runs.append(r)
        out[name] = runs
    return out


def anytime_contract(algorithm):
    """An anytime planner's contract: audited on every query over seeds; its recorded cost never
    increases and ends at the returned path's length; a cost target ends it early."""
    import pytest
    from path_planning.params import PlannerParams
    from path_planning.planners import Status, plan

    for name, rs in audited_runs(algorithm, sorted(QUERIES), range(8), iterations=1500).items():
        assert sum(bool(r) for r in rs) >= (6 if name in MAZE else 8), (name, [r.reason for r in rs if not r])
        assert all(r or r.status is Status.BUDGET_EXHAUSTED for r in rs)
    world, _, checker = env("prueba2:4,1,7")
    start, goal = QUERIES["prueba2/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm=algorithm, seed=2, iterations=1500), checker=checker)
    costs = [c for _, c in r.stats["cost_history"]]
    assert r and costs == sorted(costs, reverse=True) and costs[-1] == pytest.approx(r.raw_length, rel=1e-6)
    world, _, checker = env("prueba1")
    start, goal = QUERIES["prueba1/r2"][2:]
    opt = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker).length
    r = plan(world, start, goal, PlannerParams(algorithm=algorithm, seed=1, iterations=20000, cost_target=1.3 * opt),
             checker=checker)
    assert r and r.raw_length <= 1.3 * opt and "target" in r.stats["stopped_by"] and r.iterations < 20000
