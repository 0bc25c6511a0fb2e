"""pybullet simulator standing in for Gazebo: TurtleBot3 Burgers among the ``.world`` walls.

ROS-free (the ROS node is ``path_planning.ros.sim_node``). pybullet is imported only by
``path_planning.sim.simulator``; ``params``, ``robot`` and ``lidar`` need numpy alone.
"""
from path_planning.errors import ParamError, SimError, SpawnError
from path_planning.sim.params import DEFAULT_ROBOTS, RobotSpec, SimParams, resolve_paths
from path_planning.sim.robot import Pose2D

__all__ = ["DEFAULT_ROBOTS", "ParamError", "Pose2D", "RobotSpec", "SimError", "SimParams", "SpawnError",
           "resolve_paths", "Simulator", "SimState", "RobotState", "Contact"]


def __getattr__(name):
    """``Simulator`` and its state types load pybullet on first use."""
    if name in ("Simulator", "SimState", "RobotState", "Contact", "OdomSample", "TruthSample"):
        from path_planning.sim import simulator
        return getattr(simulator, name)
    raise AttributeError(name)
