"""The thesis's PRM behind the contract: the thesis's stop near the goal can be turned off
(early_stop: false samples the whole budget), and a roadmap that stays disconnected is
BUDGET_EXHAUSTED. Floors and audits: test_planners.py; pinned roadmaps: test_thesis_pins.py."""
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan

from planning_cases import QUERIES, env


def test_early_stop_off_samples_the_whole_budget():
    world, oset, checker = env("prueba3_prm_r2")
    start, goal = QUERIES["prueba3/r2"][2:]
    for s in range(5):
        base = PlannerParams(algorithm="prm", iterations=100, seed=s, region=oset.region)
        all_n = plan(world, start, goal, base.with_overrides(early_stop=False), checker=checker)
        assert all_n.iterations == all_n.nodes == 100
        stopped = plan(world, start, goal, base, checker=checker)
        assert stopped.iterations <= 100


def test_a_disconnected_roadmap_is_budget_exhausted_with_the_reason():
    world, oset, checker = env("prueba3_prm_r1")
    start, goal = QUERIES["prueba3/r1"][2:]
    r = plan(world, start, goal, PlannerParams(algorithm="prm", iterations=10, seed=0, region=oset.region),
             checker=checker)
    assert r.status is Status.BUDGET_EXHAUSTED and "does not connect start and goal" in r.reason
