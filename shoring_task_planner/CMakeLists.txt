cmake_minimum_required(VERSION 3.0.2)
project(shoring_task_planner)

find_package(catkin REQUIRED)

# Python library in src/shoring_task_planner (see setup.py).
catkin_python_setup()

catkin_package()

catkin_install_python(
  PROGRAMS
    scripts/plan
    nodes/planner_node
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # --- pytest: unit tests of the library (test/test_*.py) -------------------------------
  # pytest comes from the workspace's virtual environment: the Makefile passes
  # -DPYTEST_EXECUTABLE=<repo>/.venv/bin/pytest; otherwise the first pytest on PATH is used.
  # pytest.ini makes pytest collect only test_*.py and put src/ on sys.path. A test file that
  # fails to import counts as an error, and the other files still run.
  # The JUnit XML lands in catkin's test results dir, so catkin_test_results counts it.
  # Run alone with: catkin test --workspace .catkin_ws shoring_task_planner
  find_program(PYTEST_EXECUTABLE NAMES pytest py.test pytest-3 DOC "pytest used for the unit tests")
  set(_pytest_results_dir "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}")
  set(_pytest_xml "pytest-test.xml")
  if(PYTEST_EXECUTABLE)
    message(STATUS "Using pytest: ${PYTEST_EXECUTABLE}")
    set(_pytest_cmd
      "${PYTEST_EXECUTABLE} -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini"
      " -o cache_dir=${CMAKE_CURRENT_BINARY_DIR}/pytest_cache"
      " -o junit_suite_name=${PROJECT_NAME}"
      " --continue-on-collection-errors"
      " --junitxml=${_pytest_results_dir}/${_pytest_xml}"
      " ${CMAKE_CURRENT_SOURCE_DIR}/test")
    string(CONCAT _pytest_cmd ${_pytest_cmd})
  else()
    # No pytest: the build still works, but the test run reports a failure (missing results).
    message(WARNING "pytest not found: the unit tests of ${PROJECT_NAME} will be reported as failed. "
      "Run `make test`, or pass -DPYTEST_EXECUTABLE=/path/to/pytest.")
    set(_pytest_cmd "echo 'pytest not found (set PYTEST_EXECUTABLE)' >&2; false")
  endif()
  # Each COMMAND element is one shell command.
  catkin_run_tests_target(pytest test "${_pytest_xml}"
    COMMAND
      "${CMAKE_COMMAND} -E make_directory ${_pytest_results_dir}"
      "${_pytest_cmd}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  )

  # --- rostest: tests of the nodes ------------------------------------------------------
  find_package(rostest REQUIRED)
  # One add_rostest() line per launch file in test/ (test/<name>.test); the test nodes it
  # starts are test/rostest_*.py (executable, never collected by pytest).
  add_rostest(test/planner_offline.test)
  add_rostest(test/planner_geometric_check.test)
  add_rostest(test/planner_dead_server.test)
  # --- end of rostest lines -------------------------------------------------------------
endif()
