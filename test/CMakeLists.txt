cmake_minimum_required(VERSION 3.0.2)
project(shoring_tests)

find_package(catkin REQUIRED)

catkin_package()

if(CATKIN_ENABLE_TESTING)
  # pytest: consistency checks across packages' files (consistency/test_*.py)
  include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
  shoring_add_pytest(DIRECTORY consistency)

  # pytest: the bad-input tier (bad_input/test_*.py): every command-line tool and node start-up
  # against malformed input, table-driven (issue 14). The tools come from the devel space.
  find_program(PYTEST_EXECUTABLE NAMES pytest py.test pytest-3 DOC "pytest used for the unit tests")
  set(_bad_input_results "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}")
  if(PYTEST_EXECUTABLE)
    set(_bad_input_cmd
      "SHORING_DEVEL_PREFIX=${CATKIN_DEVEL_PREFIX}"
      " ${PYTEST_EXECUTABLE} -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini"
      " -o cache_dir=${CMAKE_CURRENT_BINARY_DIR}/pytest_cache"
      " -o junit_suite_name=${PROJECT_NAME}_bad_input"
      " --timeout=${SHORING_PYTEST_TIMEOUT_S}"
      " --junitxml=${_bad_input_results}/pytest-bad_input.xml"
      " ${CMAKE_CURRENT_SOURCE_DIR}/bad_input")
    string(CONCAT _bad_input_cmd ${_bad_input_cmd})
  else()
    set(_bad_input_cmd "echo 'pytest not found (set PYTEST_EXECUTABLE)' >&2; false")
  endif()
  catkin_run_tests_target(pytest bad_input "pytest-bad_input.xml"
    COMMAND "${CMAKE_COMMAND} -E make_directory ${_bad_input_results}" "${_bad_input_cmd}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")

  find_package(rostest REQUIRED)

  # --- rostest system tests -------------------------------------------------------------
  # One line per launch file, relative to this directory; results land in catkin's test
  # results dir and are counted by `make test`. Example:
  add_rostest(system/plan_grounds_to_frames.test)
  add_rostest(sim/sim_world_tf.test)
  # Faults of the geometric check end the planning with their cause (bad-input tier).
  add_rostest(bad_input/planner_server_abort.test)
  add_rostest(bad_input/planner_server_freeze.test)
  add_rostest(bad_input/planner_server_kill.test)
  add_rostest(bad_input/move_base_frozen.test)
  # The whole mission in simulation (test/mission/): the four environments of thesis 6.2 and
  # the block-slip, arm-goal and obstacle faults, 2-5 minutes of wall time each on a 2-core
  # machine (see test/README.md).
  add_rostest(mission/mission_env1.test)
  add_rostest(mission/mission_env2.test)
  add_rostest(mission/mission_env3.test)
  add_rostest(mission/mission_env4.test)
  add_rostest(mission/mission_block_slip.test)
  add_rostest(mission/mission_arm_goal_fails.test)
  add_rostest(mission/mission_obstacle.test)
  # --- end of rostest system tests ------------------------------------------------------
endif()
