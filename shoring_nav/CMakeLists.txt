cmake_minimum_required(VERSION 3.0.2)
project(shoring_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  roscpp
  actionlib
  geometry_msgs
  move_base_msgs
  nav_msgs
  sensor_msgs
  std_srvs
  tf2
  tf2_ros
  tf2_geometry_msgs
  visualization_msgs
  std_msgs
  shoring_common
)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED yaml-cpp)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS geometry_msgs move_base_msgs nav_msgs sensor_msgs shoring_common
)

include_directories(include ${catkin_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIRS})

# --- ROS-free library ---------------------------------------------------------------------
add_library(${PROJECT_NAME}
  src/map.cpp
  src/geometry.cpp
  src/costmap.cpp
  src/move_base_config.cpp
  src/global_planner.cpp
  src/local_planner.cpp
  src/navigator.cpp
  src/diff_drive_sim.cpp
  src/particle_filter.cpp
)
# The library links no ROS: only yaml-cpp and shoring_common's ROS-free log facade.
target_link_libraries(${PROJECT_NAME} ${YAML_CPP_LIBRARIES} ${shoring_common_LIBRARIES})

# --- command-line tools and nodes -----------------------------------------------------------
add_executable(plan_path src/nodes/plan_path.cpp)
target_link_libraries(plan_path ${PROJECT_NAME})
# Measurements for bench/global_planner (not a test).
add_executable(nav_bench src/tools/nav_bench.cpp)
target_link_libraries(nav_bench ${PROJECT_NAME})
# --- ROS glue: message conversions, log bridge and the node classes --------------------------
add_library(${PROJECT_NAME}_ros
  src/ros/ros_glue.cpp
  src/ros/move_base_node.cpp
  src/ros/localization_node.cpp
  src/ros/diff_drive_sim_node.cpp
)
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME} ${catkin_LIBRARIES})
# The mains: init, construct, spin.
foreach(_node map_server move_base localization diff_drive_sim)
  add_executable(${_node} src/nodes/${_node}.cpp)
  target_link_libraries(${_node} ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
endforeach()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_map test/test_map.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(test_map ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_map PRIVATE TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_bad_input test/test_bad_input.cpp)
  target_link_libraries(test_bad_input ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_costmap test/test_costmap.cpp)
  target_link_libraries(test_costmap ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_global_planner test/test_global_planner.cpp)
  target_link_libraries(test_global_planner ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_local_planner test/test_local_planner.cpp)
  target_link_libraries(test_local_planner ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_move_base_config test/test_move_base_config.cpp)
  target_link_libraries(test_move_base_config ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_move_base_config PRIVATE TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  catkin_add_gtest(test_nav_log test/test_log.cpp)
  target_link_libraries(test_nav_log ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_particle_filter test/test_particle_filter.cpp)
  target_link_libraries(test_particle_filter ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})

  # pytest: the plan_path CLI (pytest from the workspace's venv, see shoring_task_planner).
  find_program(PYTEST_EXECUTABLE NAMES pytest py.test pytest-3 DOC "pytest used for the CLI tests")
  set(_results_dir "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}")
  if(PYTEST_EXECUTABLE)
    set(_pytest_cmd "PLAN_PATH=${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/plan_path"
      " ${PYTEST_EXECUTABLE} -p no:cacheprovider -o junit_suite_name=${PROJECT_NAME}_cli"
      " --rootdir ${CMAKE_CURRENT_SOURCE_DIR}/test"
      " --junitxml=${_results_dir}/pytest-cli.xml ${CMAKE_CURRENT_SOURCE_DIR}/test/test_plan_path_cli.py")
    string(CONCAT _pytest_cmd ${_pytest_cmd})
  else()
    message(WARNING "pytest not found: the CLI tests of ${PROJECT_NAME} will be reported as failed.")
    set(_pytest_cmd "echo 'pytest not found (set PYTEST_EXECUTABLE)' >&2; false")
  endif()
  catkin_run_tests_target(pytest cli "pytest-cli.xml"
    COMMAND "${CMAKE_COMMAND} -E make_directory ${_results_dir}" "${_pytest_cmd}"
    DEPENDENCIES plan_path
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")

  # rostest: the nodes with a real master (test/<name>.test, test scripts test/rostest_*.py).
  find_package(rostest REQUIRED)
  add_rostest(test/make_plan_willow.test DEPENDENCIES map_server move_base)
  add_rostest(test/user_config.test DEPENDENCIES map_server move_base)
  add_rostest(test/move_base_drive.test DEPENDENCIES map_server move_base diff_drive_sim)
  add_rostest(test/localization.test DEPENDENCIES map_server localization diff_drive_sim)
  add_rostest(test/move_base_faults.test DEPENDENCIES map_server move_base)
endif()
