"""Shared fixtures: paths inside the package, and the thesis reference (shared/reference)."""
import os
import sys

import pytest
import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def reference():
    """The thesis's transcribed facts, copied into the tests so that CI does not need shared/."""
    with open(os.path.join(ROOT, "test", "data", "thesis_world.yaml")) as f:
        return yaml.safe_load(f)
