cmake_minimum_required(VERSION 3.0.2)
project(path_planning)

find_package(catkin REQUIRED)

# The Python core and ROS layer live in src/path_planning (setup.py).
catkin_python_setup()

catkin_package()

# Nodes run by /usr/bin/python3 see pybullet from the package's venv (see the hook).
catkin_add_env_hooks(50.${PROJECT_NAME}_venv SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

# Every executable in scripts/ (test/unit/test_package.py checks that none is missing).
catkin_install_python(PROGRAMS
  scripts/explorer
  scripts/map_saver
  scripts/map_server
  scripts/mapper
  scripts/plan
  scripts/planner_node
  scripts/pruebas
  scripts/run_monitor
  scripts/sim_node
  scripts/world_markers
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch maps models params rviz urdf worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(PROGRAMS menuTesis.sh
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Every test/*.test (test/unit/test_package.py checks that none is missing).
  add_rostest(test/bad_params.test)
  add_rostest(test/bag_record.test)
  add_rostest(test/crossing.test)
  add_rostest(test/goal_topic.test)
  add_rostest(test/map_planning.test)
  add_rostest(test/mapping.test)
  add_rostest(test/move_base.test)
  add_rostest(test/prueba1_prm.test)
  add_rostest(test/prueba1_rrt.test)
  add_rostest(test/sim_bad_input.test)
  add_rostest(test/sim_clock.test)
  add_rostest(test/sim_motion.test)
  add_rostest(test/sim_multi.test)
  add_rostest(test/sim_sensors.test)
  add_rostest(test/world_markers.test)
endif()
