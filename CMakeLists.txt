cmake_minimum_required(VERSION 3.0.2)
project(path_planning)

find_package(catkin REQUIRED COMPONENTS message_generation)

# The Python core and ROS layer live in src/path_planning (setup.py).
catkin_python_setup()

# The simulator's ~add_box service (primitive fields only: no message dependencies).
add_service_files(FILES AddBox.srv)
generate_messages()

catkin_package(CATKIN_DEPENDS message_runtime)

# Nodes run by /usr/bin/python3 see pybullet from the package's venv (see the hook).
catkin_add_env_hooks(50.${PROJECT_NAME}_venv SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

# Every executable in scripts/ (test/unit/test_package.py checks that none is missing).
catkin_install_python(PROGRAMS
  scripts/explorer
  scripts/fleet
  scripts/frontier_explorer
  scripts/map_saver
  scripts/map_server
  scripts/mapper
  scripts/plan
  scripts/planner_node
  scripts/pruebas
  scripts/run_monitor
  scripts/sim_node
  scripts/world_markers
  scripts/world_info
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
  add_rostest(test/fault_box.test)
  add_rostest(test/fault_cpu_load.test)
  add_rostest(test/fault_explorer_planner.test)
  add_rostest(test/fault_killed_planner.test)
  add_rostest(test/fault_exploration.test)
  add_rostest(test/fault_sim_restart.test)
  add_rostest(test/fault_unknown_wall.test)
  add_rostest(test/fleet_corners.test)
  add_rostest(test/fleet_corridor.test)
  add_rostest(test/fleet_three.test)
  add_rostest(test/goal_topic.test)
  add_rostest(test/map_planning.test)
  add_rostest(test/mapping.test)
  add_rostest(test/mapping_fleet.test)
  add_rostest(test/mapping_lockstep.test)
  add_rostest(test/move_base.test)
  add_rostest(test/prueba1_prm.test)
  add_rostest(test/real_robot.test)
  add_rostest(test/prueba1_rrt.test)
  add_rostest(test/sim_bad_input.test)
  add_rostest(test/sim_clock.test)
  add_rostest(test/sim_held.test)
  add_rostest(test/sim_lockstep.test)
  add_rostest(test/sim_motion.test)
  add_rostest(test/sim_multi.test)
  add_rostest(test/sim_sensors.test)
  add_rostest(test/two_hosts.test)
  add_rostest(test/world_markers.test)
  # The stock TurtleBot3 worlds are third-party test data outside the package: where they are found
  # (-Dpath_planning_SHARED=..., which setup passes from the environment, /work/shared, the repo's
  # ../shared), their rostest runs; elsewhere it reports a skip (tb3:=none).
  set(${PROJECT_NAME}_SHARED "" CACHE PATH "shared/ folder holding testdata/turtlebot3 (optional)")
  set(TB3_DATA "")
  foreach(dir "${${PROJECT_NAME}_SHARED}" "/work/shared" "${CMAKE_CURRENT_SOURCE_DIR}/../shared")
    if(NOT TB3_DATA AND NOT dir STREQUAL "" AND EXISTS "${dir}/testdata/turtlebot3/worlds/turtlebot3_world.world")
      get_filename_component(TB3_DATA "${dir}/testdata/turtlebot3" ABSOLUTE)
    endif()
  endforeach()
  if(TB3_DATA)
    add_rostest(test/tb3_map.test ARGS tb3:=${TB3_DATA})
  else()
    set(TB3_DATA "none")
    message(STATUS "shared/testdata/turtlebot3 not found: test/tb3_world.test will skip, test/tb3_map.test is not run")
  endif()
  add_rostest(test/tb3_world.test ARGS tb3:=${TB3_DATA})
endif()
