"""One error hierarchy: every input error is a PathPlanningError, reported the one way."""
import pytest

from path_planning import errors
from path_planning.errors import PathPlanningError, report


def test_every_error_kind_shares_the_base_and_stays_a_value_error():
    from path_planning.mapio import MapError
    from path_planning.params import ParamError
    from path_planning.sim import SimError, SpawnError
    from path_planning.sim.params import ParamError as SimParamError
    from path_planning.world import WorldError
    assert ParamError is SimParamError is errors.ParamError          # one ParamError, not two
    for cls in (ParamError, WorldError, MapError, SimError, SpawnError, errors.GoalError, errors.UsageError):
        assert issubclass(cls, PathPlanningError) and issubclass(cls, ValueError)
    assert issubclass(SpawnError, SimError)


def test_bad_inputs_raise_the_base():
    from path_planning.control import ControllerParams
    from path_planning.experiments import prueba_queries
    from path_planning.mapping.grid import GridSpec
    from path_planning.params import PlannerParams
    from path_planning.world import build_world
    for bad in (lambda: PlannerParams.from_dict({"sigmaa": 1}), lambda: build_world(obstacles="nope"),
                lambda: ControllerParams.from_dict({"v_max": -1}), lambda: GridSpec(resolution=0),
                lambda: prueba_queries(4, "rrt")):
        with pytest.raises(PathPlanningError):
            bad()


def test_report_prints_prog_and_message(capsys):
    assert report("plan", errors.ParamError("sigma=5 is outside [0.1, 0.9]")) == errors.EXIT_INPUT == 2
    assert capsys.readouterr().err == "plan: sigma=5 is outside [0.1, 0.9]\n"
    got = []
    assert report("r1 planner", errors.WorldError("no such set"), got.append) == 2
    assert got == ["r1 planner: no such set"]
