cmake_minimum_required(VERSION 3.0.2)
project(shoring_task_planner)

find_package(catkin REQUIRED)

# Python library in src/shoring_task_planner (see setup.py).
catkin_python_setup()

catkin_package()

catkin_install_python(
  PROGRAMS
    scripts/plan
    scripts/make_problem
    nodes/planner_node
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # pytest unit tests of the library (test/test_*.py), see ../cmake/shoring_pytest.cmake
  include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
  shoring_add_pytest()

  # --- rostest: tests of the nodes ------------------------------------------------------
  find_package(rostest REQUIRED)
  # One add_rostest() line per launch file in test/ (test/<name>.test); the test nodes it
  # starts are test/rostest_*.py (executable, never collected by pytest).
  add_rostest(test/planner_offline.test)
  add_rostest(test/planner_geometric_check.test)
  add_rostest(test/planner_dead_server.test)
  add_rostest(test/planner_server_dies.test)
  add_rostest(test/planner_plan_from_state.test)
  add_rostest(test/planner_reach.test)
  add_rostest(test/planner_check_client_race.test)
  add_rostest(test/planner_pid_geometric_check.test)
  # --- end of rostest lines -------------------------------------------------------------
endif()
