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
  # The whole mission in simulation (sim.launch): environment 4 of thesis 6.2 (the one
  # `make demo` runs) and the block-slip fault, each a mission of a few simulated minutes. The
  # other environments and faults run with `make test-missions` (see test/README.md).
  add_rostest(mission/mission_env4.test)
  add_rostest(mission/mission_block_slip.test)
  # --- end of rostest system tests ------------------------------------------------------
endif()
