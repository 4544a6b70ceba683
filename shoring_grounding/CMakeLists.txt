cmake_minimum_required(VERSION 3.0.2)
project(shoring_grounding)

find_package(catkin REQUIRED)

# Python library in src/shoring_grounding (see setup.py).
catkin_python_setup()

catkin_package()

catkin_install_python(
  PROGRAMS
    scripts/pose
    scripts/draw_world
    nodes/world_model
    nodes/dispatcher
    nodes/executor
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # pytest unit tests of the library (test/test_*.py), see ../cmake/shoring_pytest.cmake
  include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
  shoring_add_pytest()

  # --- rostest: tests of the nodes ------------------------------------------------------
  find_package(rostest REQUIRED)
  # One add_rostest() line per launch file in test/ (test/<name>.test); the test nodes it
  # starts are test/rostest_*.py (executable, never collected by pytest).
  add_rostest(test/world_model.test)
  add_rostest(test/dispatcher.test)
  add_rostest(test/dispatcher_unavailable.test)
  add_rostest(test/planner_dispatcher.test)
  add_rostest(test/dispatcher_late_planners.test)
  # --- end of rostest lines -------------------------------------------------------------
endif()
