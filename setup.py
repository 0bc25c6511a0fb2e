"""Installs the ROS-free core and the thin ROS layer of path_planning (``src/path_planning``)."""
from setuptools import find_packages, setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=find_packages("src"),
    package_dir={"": "src"},
))
