"""Integration tests: the menu and Rviz driven as a person would (real ROS, real processes)."""
import os
import socket
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "src"))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def ros_env(tmp_path_factory):
    """The environment of env.sh with a private master port and results directory."""
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = f"http://localhost:{free_port()}"
    env["PATH_PLANNING_RESULTS"] = str(tmp_path_factory.mktemp("results"))
    env["ROS_HOME"] = str(tmp_path_factory.mktemp("ros_home"))
    return env
