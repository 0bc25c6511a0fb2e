"""The thesis's RRT and PRM give, for the same seed, the same tree/roadmap and numbers as before the
planner registry (recorded from commit 324d734 by the same loop; only NO_PATH was split into
BUDGET_EXHAUSTED / EXTRACTION_FAILED). Trees and paths are compared by a digest of their coordinates
rounded to 1e-9 m."""
import hashlib
import json
import os

import numpy as np
import pytest

from path_planning.params import PlannerParams
from path_planning.planners import plan

from planning_cases import QUERIES, ROOT, env

PINS = json.load(open(os.path.join(ROOT, "test", "data", "thesis_planner_pins.json")))
CONFIGS = {
    "rrt_s0.7": ("rrt", dict(algorithm="rrt", sigma=0.7)),
    "rrt_s0.9_thesis": ("rrt", dict(algorithm="rrt", sigma=0.9, extraction="thesis")),
    "rrt_smooth": ("rrt", dict(algorithm="rrt", smooth=True)),
    "prm": ("prm", dict(algorithm="prm")),
    "prm_thesis": ("prm", dict(algorithm="prm", extraction="thesis")),
    "prm_expand": ("prm", dict(algorithm="prm", expand=True)),
    "prm_100": ("prm", dict(algorithm="prm", iterations=100)),
}


def digest(a):
    return hashlib.sha256(np.ascontiguousarray(np.round(np.asarray(a, float), 9)).tobytes()).hexdigest()[:16]


@pytest.mark.parametrize("config", sorted(CONFIGS))
def test_same_seed_same_tree_and_numbers(config):
    kind, kw = CONFIGS[config]
    for q, (o_rrt, o_prm, start, goal) in sorted(QUERIES.items()):
        world, oset, checker = env(o_prm if kind == "prm" else o_rrt)
        for seed in (0, 1, 7):
            p = PlannerParams().with_overrides(seed=seed, **kw)
            if oset.region is not None:
                p = p.with_overrides(region=list(oset.region))
            r = plan(world, start, goal, p, checker=checker)
            got = dict(status=r.status.name, iterations=r.iterations, nodes=r.nodes, length=round(r.length, 9),
                       raw_length=round(r.raw_length, 9), tree_nodes=digest(r.tree_nodes),
                       tree_edges=digest(r.tree_edges), path=digest(r.path))
            assert got == PINS[f"{config}|{q}|{seed}"], (config, q, seed)
