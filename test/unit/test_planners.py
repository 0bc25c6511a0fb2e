"""Planners on the thesis's queries: success floors over seeds, every returned path re-checked by the
independent dense audit, statuses for bad queries, fast failure on infeasible ones, determinism."""
import math
import time

import numpy as np
import pytest

from path_planning.audit import audit_path, clearance_along
from path_planning.collision import BoxChecker
from path_planning.params import PlannerParams
from path_planning.planners import Status, plan, registry
from path_planning.world import Box, World

from planning_cases import MAZE, QUERIES, env

SEEDS = range(20)
RRT = PlannerParams(algorithm="rrt").with_overrides(sigma=0.7, iterations=1000)


def extended(algorithm, **shared):
    """The thesis's planners with RRT's sigma 0.7 and PRM's expand extension (each in its own set)."""
    return PlannerParams.from_dict(dict(algorithm=algorithm, rrt={"sigma": 0.7}, prm={"expand": True}, **shared))


def audited(res, world, clearance=0.3):
    assert len(res.path) >= 2
    for p in (res.raw_path, res.path):
        ok, why = audit_path(p, world.boxes, clearance, world.bounds, step=0.01)
        assert ok, why
    assert res.length == pytest.approx(float(np.hypot(*np.diff(res.path, axis=0).T).sum()))
    return res


def run(name, params, algorithm_set="rrt"):
    oset_rrt, oset_prm, start, goal = QUERIES[name]
    world, oset, checker = env(oset_prm if algorithm_set == "prm" else oset_rrt)
    if oset.region is not None:
        params = params.with_overrides(region=list(oset.region))
    return world, [plan(world, start, goal, params.with_overrides(seed=s), checker=checker) for s in SEEDS]


@pytest.fixture(scope="module")
def optimal():
    out = {}
    for name, (o_rrt, o_prm, start, goal) in QUERIES.items():
        for o in {o_rrt, o_prm}:
            world, _, checker = env(o)
            res = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker)
            assert res, (name, res.reason)
            audited(res, world)
            out[(name, o)] = res.length
    return out


@pytest.mark.parametrize("name", sorted(QUERIES))
def test_rrt_succeeds_on_every_thesis_query(name):
    """RRT n=1000, sigma 0.7: every seed on Prueba 1 and 2; the maze's floor is 85% (measured 95% and
    85% for seeds 0-19; the failures are trees that have not passed a 0.4 m-wide free corridor after
    1000 samples — with 3000 samples every seed succeeds, see the next test)."""
    world, results = run(name, RRT)
    ok = [audited(r, world) for r in results if r]
    floor = 17 if name in MAZE else 20
    assert len(ok) >= floor, [r.reason for r in results if not r]
    for r in results:
        assert r.iterations >= r.nodes and r.iterations <= 1000
        if r:
            assert len(r.tree_nodes) == r.nodes + 2 and len(r.tree_edges) == r.nodes + 1  # a tree
        else:
            assert r.status is Status.BUDGET_EXHAUSTED and "1000 iterations" in r.reason


@pytest.mark.parametrize("name", MAZE)
def test_rrt_with_a_larger_budget_always_succeeds_on_the_maze(name):
    world, results = run(name, RRT.with_overrides(iterations=4000))
    assert all(results), [r.reason for r in results if not r]
    for r in results:
        audited(r, world)


@pytest.mark.parametrize("name", sorted(QUERIES))
def test_prm_expand_succeeds_everywhere_and_thesis_prm_paths_are_valid(name):
    """PRM with ``expand`` (keep sampling until connected) succeeds on every seed. The thesis's PRM
    (stop when a sample lands within 1 m of the goal) often stops before start and goal connect: its
    rate is reported by bench/planners.py and floored here at what it measures on seeds 0-19."""
    world, results = run(name, PlannerParams(algorithm="prm").with_overrides(expand=True), "prm")
    assert all(results), [r.reason for r in results if not r]
    for r in results:
        audited(r, world)
    world, results = run(name, PlannerParams(algorithm="prm"), "prm")
    floors = {"prueba1/r1": 17, "prueba1/r2": 18, "prueba2/r1": 14, "prueba2/r2": 17, "prueba3/r1": 4, "prueba3/r2": 1}
    assert sum(bool(r) for r in results) >= floors[name]
    for r in results:
        assert r.iterations == r.nodes == len(r.tree_nodes) - 2
        if r:
            audited(r, world)
        else:
            assert "does not connect" in r.reason


@pytest.mark.parametrize("name", MAZE)
def test_smoothing_reaches_near_optimal_and_never_beats_the_reference(name, optimal):
    world, results = run(name, RRT.with_overrides(smooth=True))
    ratios = []
    for r in results:
        if r:
            audited(r, world)
            assert r.length <= r.raw_length + 1e-9
            ratios.append(r.length / optimal[(name, QUERIES[name][0])])
    # the reference's arcs are polygons: at most ~0.6 % longer than the true optimum
    assert min(ratios) >= 0.99
    assert float(np.median(ratios)) <= 1.05


def test_visibility_is_the_exact_shortest_path_around_one_box():
    """Around a 1 m box at clearance 0.3 from (-2, 0) to (2, 0): two tangents, two arcs, the top edge."""
    w = World(boxes=(Box("b", 0.0, 0.0, 1.0, 1.0),), bounds=(-3, 3, -3, 3))
    res = plan(w, (-2.0, 0.0), (2.0, 0.0), PlannerParams(algorithm="visibility"))
    r, c = 0.3, np.array([-0.5, 0.5])                      # the top-left corner circle
    p = np.array([-2.0, 0.0])
    dist = np.linalg.norm(c - p)
    tangent = math.sqrt(dist ** 2 - r ** 2)
    # angle of the tangent point seen from the corner, measured from +x; the arc runs from it to 90°
    phi = math.atan2(*(p - c)[::-1]) - math.acos(r / dist)
    arc = r * (phi - math.pi / 2) if phi > math.pi / 2 else r * (phi + 2 * math.pi - math.pi / 2)
    exact = 2 * (tangent + arc) + 1.0
    assert res and exact - 1e-9 <= res.length <= exact + 0.01
    audited(res, w)


@pytest.mark.parametrize("algorithm", ["rrt", "prm", "visibility"])
def test_start_inside_the_margin_plans_a_way_out(algorithm):
    """Prueba 3 r2 starts 0.25 m inside the clearance of obst8: allowed, with a warning; the first
    edge only moves away from the wall."""
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r2"][2:]
    for s in range(3):
        res = plan(world, start, goal, extended(algorithm, seed=s, smooth=True),
                   checker=checker)
        assert res, res.reason
        assert any("inside the 0.30 m clearance of obst8" in w for w in res.warnings)
        audited(res, world)
        first = np.linspace(res.path[0], res.path[1], 400)
        d = np.minimum(clearance_along(first, world.boxes), 0.3)
        assert np.all(np.diff(d) >= -1e-9) and d[-1] >= 0.3 - 1e-9


def test_goal_inside_the_margin_is_approached_monotonically():
    world, _, checker = env("prueba3")
    res = plan(world, (-3.0, -3.5), (5.5, -1.5), RRT.with_overrides(seed=1, iterations=4000), checker=checker)
    assert res and res.warnings
    last = np.linspace(res.path[-2], res.path[-1], 400)
    d = np.minimum(clearance_along(last, world.boxes), 0.3)
    assert np.all(np.diff(d) <= 1e-9)


@pytest.mark.parametrize("start, goal, status, words", [
    ((1.8, 0.5), (-2.5, -0.5), Status.START_IN_COLLISION, ["start (1.80, 0.50)", "Wall_50"]),
    ((3.0, -2.0), (0.05, 3.1), Status.GOAL_IN_COLLISION, ["goal (0.05, 3.10)", "Wall_47"]),
    ((6.5, 0.0), (-2.5, -0.5), Status.START_OUT_OF_BOUNDS, ["start (6.50, 0.00)", "x [-6, 6]"]),
    ((3.0, -2.0), (0.0, -7.0), Status.GOAL_OUT_OF_BOUNDS, ["goal (0.00, -7.00)"]),
    ((float("nan"), 0.0), (0.0, 0.0), Status.START_OUT_OF_BOUNDS, ["not a finite point"]),
])
def test_bad_queries_are_statuses_naming_the_point_and_wall(start, goal, status, words):
    world, _, checker = env("prueba1")
    for alg in ("rrt", "prm", "visibility"):
        res = plan(world, start, goal, PlannerParams(algorithm=alg, seed=0), checker=checker)
        assert res.status is status and not res and not res.status
        assert res.status.is_input_error
        for w in words:
            assert w in res.reason


def test_never_valid_world_fails_fast():
    """A world that is all obstacle, and one whose start is walled in: failure statuses before any
    sampling (the speed itself is bench/planners.py's; CPU time here only guards against a hang)."""
    solid = World(boxes=(Box("block", 0.0, 0.0, 12.0, 12.0),))
    t = time.process_time()
    res = plan(solid, (1.0, 1.0), (-1.0, -1.0), PlannerParams(algorithm="rrt", seed=0))
    assert res.status is Status.START_IN_COLLISION and res.iterations == 0 and time.process_time() - t < 1.0
    cage = World(boxes=(Box("n", 0, 1, 2.2, 0.2), Box("s", 0, -1, 2.2, 0.2), Box("e", 1, 0, 0.2, 2.2), Box("w", -1, 0, 0.2, 2.2)))
    checker = BoxChecker(cage, 0.3)
    for alg in registry.names():
        t = time.process_time()
        res = plan(cage, (0.0, 0.0), (4.0, 4.0), PlannerParams(algorithm=alg, seed=0, iterations=100000), checker=checker)
        assert res.status is Status.INFEASIBLE and time.process_time() - t < 1.0
        assert "different free regions" in res.reason and res.iterations == 0


def test_all_seven_prueba2_obstacles_close_r1_in_and_every_draw_is_feasible():
    world, _, checker = env("prueba2_all")
    t = time.process_time()
    res = plan(world, (0.0, -1.5), (5.0, -4.5), RRT.with_overrides(seed=0), checker=checker)
    assert res.status is Status.INFEASIBLE and "different free regions" in res.reason and res.iterations == 0
    assert time.process_time() - t < 1.0     # the 50 ms figure is bench/planners.py's
    # the precheck is an over-approximation: it never rejects a query that has a path
    for digits in ("1,2,3", "4,1,7", "5,6,7", "2,2,2", "5,5,5"):
        world, _, checker = env("prueba2:" + digits)
        for name in ("prueba2/r1", "prueba2/r2"):
            start, goal = QUERIES[name][2:]
            res = plan(world, start, goal, PlannerParams(algorithm="visibility"), checker=checker)
            assert res, (digits, name, res.reason)


@pytest.mark.parametrize("algorithm", ["rrt", "prm"])
def test_same_seed_same_result(algorithm):
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    p = extended(algorithm, seed=11, smooth=True)
    a = plan(world, start, goal, p, checker=checker)
    b = plan(world, start, goal, p, checker=checker)
    c = plan(world, start, goal, p.with_overrides(seed=12), checker=checker)
    assert a and b and np.array_equal(a.path, b.path) and np.array_equal(a.tree_nodes, b.tree_nodes)
    assert (a.iterations, a.nodes, a.length) == (b.iterations, b.nodes, b.length)
    assert not np.array_equal(a.tree_nodes, c.tree_nodes)
    assert a.seed == 11
    drawn = plan(world, start, goal, extended(algorithm, seed=None), checker=checker)
    again = plan(world, start, goal, extended(algorithm, seed=drawn.seed),
                 checker=checker)
    assert drawn.seed is not None and np.array_equal(drawn.path, again.path)


def test_thesis_extraction_paths_are_valid_and_failures_say_why():
    world, results = run("prueba3/r2", PlannerParams(algorithm="rrt", extraction="thesis").with_overrides(sigma=0.7))
    for r in results:
        if r:
            audited(r, world)
        else:
            assert r.reason.startswith("thesis extraction") or "iterations" in r.reason
    assert sum(bool(r) for r in results) >= 10


def test_tree_edges_are_collision_free():
    world, _, checker = env("prueba3")
    start, goal = QUERIES["prueba3/r1"][2:]
    for alg in ("rrt", "prm"):
        res = plan(world, start, goal, extended(alg, seed=5),
                   checker=checker)
        e = res.tree_edges
        a, b = res.tree_nodes[e[:, 0]], res.tree_nodes[e[:, 1]]
        exact = BoxChecker(world, 0.3, lattice=None)
        assert exact.segments_free(a, b).all()


def test_grid_world_paths_stay_out_of_inflated_cells():
    from path_planning.collision import GridChecker
    from path_planning.mapio import grid_from_world
    world, _, _ = env("prueba1")
    grid = grid_from_world(world, 0.05)
    checker = GridChecker(grid, 0.3, bounds=world.bounds)
    start, goal = QUERIES["prueba1/r2"][2:]
    for alg in ("rrt", "prm"):
        for s in range(3):
            res = plan(None, start, goal, extended(alg, seed=s, smooth=True),
                       checker=checker)
            assert res, res.reason
            for a, b in zip(res.path[:-1], res.path[1:]):
                t = np.linspace(0, 1, int(np.hypot(*(b - a)) / 0.005) + 2)[:, None]
                pts = a + t * (b - a)
                i = np.floor((pts[:, 0] + 6.0) / 0.05).astype(int)
                j = np.floor((pts[:, 1] + 6.0) / 0.05).astype(int)
                assert not checker.blocked[j, i].any()
    res = plan(None, start, goal, PlannerParams(algorithm="visibility"), checker=checker)
    assert res.status is Status.INVALID_PARAMS


def test_nearest_index_equals_brute_force():
    from path_planning.planners.problem import NearestIndex
    rng = np.random.default_rng(0)
    targets = rng.uniform(-6, 6, (3000, 2))
    idx = NearestIndex(capacity=16, batch=64, targets=targets)
    pts = []
    for k in range(3000):
        if k % 3 == 0:
            p = rng.uniform(-6, 6, 2)
            idx.add(p)
            pts.append(p)
        brute = int(np.argmin(np.hypot(*(np.array(pts) - targets[k]).T)))
        assert idx.nearest_target(k) == brute == idx.nearest(targets[k])
    assert np.allclose(idx.points, pts)
