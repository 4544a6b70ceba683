# shoring_add_pytest([DIRECTORY dir]): run a package's pytest tests (dir/test_*.py, dir
# defaults to test) as a catkin test.
#
# Include from a package's CMakeLists.txt inside if(CATKIN_ENABLE_TESTING):
#   include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
#   shoring_add_pytest()
# The package needs a pytest.ini beside its CMakeLists.txt.

# Each test's wall-time limit (pytest-timeout): a test that hangs fails by name after this long
# instead of stalling `make test`. Generous on purpose (the slowest test
# takes ~25 s on 2 cores): a limit, not a timing assertion.
if(NOT DEFINED SHORING_PYTEST_TIMEOUT_S)
  set(SHORING_PYTEST_TIMEOUT_S 180) # -DSHORING_PYTEST_TIMEOUT_S=... to change
endif()

function(shoring_add_pytest)
  cmake_parse_arguments(ARG "" "DIRECTORY" "" ${ARGN})
  if(NOT ARG_DIRECTORY)
    set(ARG_DIRECTORY test)
  endif()
  # pytest comes from the workspace's virtual environment: the Makefile passes
  # -DPYTEST_EXECUTABLE=<repo>/.venv/bin/pytest; otherwise the first pytest on PATH is used.
  # pytest.ini makes pytest collect only test_*.py and put src/ on sys.path. A test file that
  # fails to import counts as an error, and the other files still run.
  # The JUnit XML lands in catkin's test results dir, so catkin_test_results counts it.
  # Run alone with: catkin test --workspace .catkin_ws <package>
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
      " --timeout=${SHORING_PYTEST_TIMEOUT_S}"
      " --junitxml=${_pytest_results_dir}/${_pytest_xml}"
      " ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIRECTORY}")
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
endfunction()
