cmake_minimum_required(VERSION 3.0.2)
project(path_planning)

find_package(catkin REQUIRED)

# The Python core and ROS layer live in src/path_planning (setup.py).
catkin_python_setup()

catkin_package()

# Every executable in scripts/ (test/unit/test_package.py checks that none is missing).
catkin_install_python(PROGRAMS
  scripts/plan
  scripts/planner_node
  scripts/sim_node
  scripts/world_markers
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch params rviz urdf worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Every test/*.test (test/unit/test_package.py checks that none is missing).
  add_rostest(test/world_markers.test)
endif()
