cmake_minimum_required(VERSION 3.0.2)
project(shoring_task_planner)

find_package(catkin REQUIRED)

# Python library in src/shoring_task_planner (see setup.py).
catkin_python_setup()

catkin_package()

# shoring_lmcut: LM-cut as a Python extension module (src_cpp/lmcut_module.cpp, the Python C
# API only), put beside the workspace's Python packages. heuristics.py falls back to its Python
# LM-cut, the reference, when the module is not built (package README, "Beyond the thesis").
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE "${PYTHON_EXECUTABLE}")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
Python3_add_library(shoring_lmcut MODULE src_cpp/lmcut_module.cpp)
# The Python C API's type and module structs are filled field by field.
target_compile_options(shoring_lmcut PRIVATE -Wall -Wextra -Wno-missing-field-initializers -O2)
set_target_properties(shoring_lmcut PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
install(TARGETS shoring_lmcut LIBRARY DESTINATION "${CATKIN_GLOBAL_PYTHON_DESTINATION}")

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
