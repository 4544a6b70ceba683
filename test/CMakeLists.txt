cmake_minimum_required(VERSION 3.0.2)
project(shoring_tests)

find_package(catkin REQUIRED)

catkin_package()

if(CATKIN_ENABLE_TESTING)
  # pytest: consistency checks across packages' files (consistency/test_*.py)
  include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
  shoring_add_pytest(DIRECTORY consistency)

  find_package(rostest REQUIRED)

  # --- rostest system tests -------------------------------------------------------------
  # One line per launch file, relative to this directory; results land in catkin's test
  # results dir and are counted by `make test`. Example:
  add_rostest(system/plan_grounds_to_frames.test)
  add_rostest(sim/sim_world_tf.test)
  # The whole-mission rostests (test/mission/: the four environments of thesis 6.2 and the
  # three faults) take 5-20 minutes each on a 2-core machine and do not pass reliably yet, so
  # they run with `make test-missions`, not here (see test/README.md).
  # --- end of rostest system tests ------------------------------------------------------
endif()
