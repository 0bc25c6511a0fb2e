"""path_planning: RRT and PRM for two TurtleBot3 robots, reproducing the 2022 ROS-Gazebo thesis.

Everything in this package is ROS-free except ``path_planning.ros``, the thin layer that converts
messages and calls the core.
"""
__version__ = "0.1.0"
