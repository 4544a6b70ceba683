cmake_minimum_required(VERSION 3.0.2)
project(shoring_sim)

find_package(catkin REQUIRED)

# Python library in src/shoring_sim (see setup.py).
catkin_python_setup()

catkin_package()

catkin_install_python(
  PROGRAMS
    nodes/sim_node
    scripts/check_scenario
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch maps scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # pytest unit tests of the library (test/test_*.py), see ../../cmake/shoring_pytest.cmake
  include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/shoring_pytest.cmake")
  shoring_add_pytest()

  # --- rostest: tests of the node -------------------------------------------------------
  find_package(rostest REQUIRED)
  # One add_rostest() line per launch file in test/ (test/<name>.test); the test nodes it
  # starts are test/rostest_*.py (executable, never collected by pytest).
  add_rostest(test/base_laser.test)
  add_rostest(test/arm_gripper.test)
  add_rostest(test/navigation.test)
  add_rostest(test/navigation_localization.test)
  add_rostest(test/faults.test)
  add_rostest(test/pick_place_can.test)
  add_rostest(test/bad_parameters.test)
  # --- end of rostest lines -------------------------------------------------------------
endif()
