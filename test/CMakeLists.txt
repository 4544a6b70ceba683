cmake_minimum_required(VERSION 3.0.2)
project(shoring_tests)

find_package(catkin REQUIRED)

catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  # --- rostest system tests -------------------------------------------------------------
  # One line per launch file, relative to this directory; results land in catkin's test
  # results dir and are counted by `make test`. Example:
  add_rostest(system/plan_grounds_to_frames.test)
  # --- end of rostest system tests ------------------------------------------------------
endif()
