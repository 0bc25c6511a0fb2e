"""The registry's contract: every planner has its own test file, and answers through plan() with an
audited path or an honest status."""
import os

from path_planning.planners import registry

from planning_cases import ROOT


def test_every_registered_planner_has_a_test_file():
    missing = [n for n in registry.names()
               if not os.path.isfile(os.path.join(ROOT, "test", "unit", f"test_planner_{n}.py"))]
    assert not missing, f"registered planners without test/unit/test_planner_<name>.py: {missing}"
