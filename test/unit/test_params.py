"""Planner parameters: thesis defaults, the YAML file, and errors that name the value and the fix."""
import os

import pytest
import yaml

from path_planning.params import ParamError, PlannerParams, load_params
from path_planning.planners import prm, registry, rrt


def test_defaults_are_the_thesis_values(reference):
    t = reference["planner_parameters"]
    p = PlannerParams()
    assert p.clearance == t["clearance"]
    assert PlannerParams(algorithm="rrt").budget() == t["rrt"]["iterations"] == PlannerParams(algorithm="prm").budget() \
        == t["prm"]["iterations"]
    assert (p.rrt.sigma, p.rrt.goal_bias, p.rrt.goal_radius) == (t["rrt"]["sigma"], t["rrt"]["goal_bias"],
                                                                 t["rrt"]["goal_connect_radius"])
    assert (p.prm.sample_clearance, p.prm.neighbours, p.prm.goal_radius, p.prm.min_samples) == (
        t["prm"]["sample_clearance"], t["prm"]["neighbours"], t["prm"]["goal_radius"], t["prm"]["min_iterations"])
    assert p.extraction == "astar" and p.smooth is False and p.region is None and p.prm.expand is False


def test_params_file_equals_the_dataclass_defaults(root):
    path = os.path.join(root, "params", "planner.yaml")
    assert load_params(path) == PlannerParams()
    data = yaml.safe_load(open(path))
    assert set(data) == set(PlannerParams.shared_names()) | set(registry.THESIS)  # every shared field is in the file


@pytest.mark.parametrize("data, words", [
    ({"sigmaa": 0.5}, ["sigmaa"]),
    ({"rrt": {"sigam": 0.5}}, ["rrt.sigam", "rrt.sigma"]),
    ({"rrt": {"sigma": 1.2}}, ["rrt.sigma=1.2", "[0.1, 0.9]", "--sigma"]),
    ({"rrt": {"sigma": 0.05}}, ["0.05"]),
    ({"iterations": 0}, ["iterations=0"]),
    ({"iterations": 2.5}, ["iterations=2.5", "integer"]),
    ({"algorithm": "rrt*"}, ["rrt*", "rrt, prm"]),
    ({"time_limit": 0}, ["time_limit=0", "seconds"]),
    ({"clock": "gpu"}, ["clock='gpu'", "cpu, wall"]),
    ({"algorithm": "visibility", "extraction": "thesis"}, ["extraction=thesis", "rrt, prm", "not visibility"]),
    ({"extraction": "dijkstra"}, ["dijkstra"]),
    ({"clearance": -0.1}, ["clearance=-0.1"]),
    ({"region": [1, 0, 0, 1]}, ["x_min < x_max"]),
    ({"prm": {"neighbours": 0}}, ["prm.neighbours=0"]),
    ({"smooth": "yes"}, ["smooth"]),
])
def test_bad_values_name_the_key_and_value(data, words):
    with pytest.raises(ParamError) as e:
        PlannerParams.from_dict(data)
    for w in words:
        assert w in str(e.value)


def test_misuse_in_code_raises_and_overrides_nest():
    with pytest.raises(ParamError):
        rrt.Params(sigma=-0.5)
    with pytest.raises(ParamError):
        prm.Params(goal_radius=0)
    p = PlannerParams().with_overrides(neighbours=6, algorithm="prm", seed=3,
                                       region={"x_min": -5.5, "x_max": 5.5, "y_min": -2.5, "y_max": 5.5})
    assert (p.prm.neighbours, p.algorithm, p.seed, p.region) == (6, "prm", 3, (-5.5, 5.5, -2.5, 5.5))
    assert p.planner is p.prm and p.rrt == rrt.Params()
    assert PlannerParams.from_dict(p.to_dict()) == p


def test_an_override_goes_to_the_chosen_algorithm_only():
    """goal_radius exists in rrt and prm: with algorithm prm it is prm's (it used to set rrt's silently)."""
    p = PlannerParams(algorithm="prm").with_overrides(goal_radius=2.0)
    assert p.prm.goal_radius == 2.0 and p.rrt.goal_radius == rrt.Params().goal_radius
    with pytest.raises(ParamError) as e:       # sigma is RRT's: for PRM it is an error naming its owner
        PlannerParams(algorithm="prm").with_overrides(sigma=0.7)
    assert "'sigma' is not a parameter of prm" in str(e.value) and "rrt" in str(e.value)
    q, foreign = PlannerParams(algorithm="prm").split_overrides(sigma=0.7, neighbours=5)
    assert "rrt" in foreign["sigma"] and q.prm.neighbours == 5 and q.rrt.sigma == rrt.Params().sigma
    with pytest.raises(ParamError, match="did you mean 'neighbours'"):
        PlannerParams().with_overrides(neighbors=5)


def test_every_planner_declares_its_parameters_with_units_and_ranges():
    for m in registry.modules():
        assert m.Params.PREFIX == m.NAME and m.SUMMARY and isinstance(m.CAPABILITIES, frozenset)
        for d in m.Params.describe():
            assert d["doc"] and d["range"], (m.NAME, d)
        assert isinstance(getattr(PlannerParams(), m.NAME), m.Params)
    assert set(registry.THESIS) == {"rrt", "prm"} and registry.DEFAULT in registry.names()


def test_bad_params_file_names_the_file(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("rrt:\n  sigma: 2\n")
    with pytest.raises(ParamError) as e:
        load_params(str(f))
    assert str(f) in str(e.value) and "rrt.sigma=2" in str(e.value)
