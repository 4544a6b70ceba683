cmake_minimum_required(VERSION 3.0.2)
project(shoring_lms100)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs roscpp sensor_msgs shoring_common)
find_package(Threads REQUIRED)

# The simulated scanner (Python package shoring_lms100, src/shoring_lms100/).
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES shoring_lms100
  CATKIN_DEPENDS diagnostic_msgs roscpp sensor_msgs shoring_common
)

# --- ROS-free library: CoLa-A framing, telegrams, TCP transport, the session ------------------
add_library(shoring_lms100
  src/cola.cpp
  src/telegrams.cpp
  src/laser_scan.cpp
  src/transport.cpp
  src/driver.cpp
)
# Only shoring_common's own include and library (it is ROS-free), no catkin include paths.
target_include_directories(shoring_lms100 PUBLIC include ${shoring_common_INCLUDE_DIRS})
target_link_libraries(shoring_lms100 ${shoring_common_LIBRARIES} Threads::Threads)

# Benchmark of the parser (prints a table): rosrun shoring_lms100 lms100_bench [repeats].
add_executable(lms100_bench bench/parse_bench.cpp)
target_link_libraries(lms100_bench shoring_lms100)

# --- ROS glue and node ---------------------------------------------------------------------
add_library(shoring_lms100_ros src/ros/lms100_node.cpp)
target_include_directories(shoring_lms100_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(shoring_lms100_ros shoring_lms100 ${catkin_LIBRARIES})
add_dependencies(shoring_lms100_ros ${catkin_EXPORTED_TARGETS})

add_executable(lms100 src/nodes/lms100.cpp)
target_link_libraries(lms100 shoring_lms100_ros)

catkin_install_python(PROGRAMS scripts/lms100_simulator
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS shoring_lms100 shoring_lms100_ros lms100 lms100_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # gtest of the library (no ROS master): telegrams written from the LMS1xx listing, and the
  # session against a fake transport.
  catkin_add_gtest(test_telegrams test/test_telegrams.cpp)
  target_link_libraries(test_telegrams shoring_lms100 gtest_main)
  catkin_add_gtest(test_driver test/test_driver.cpp)
  target_link_libraries(test_driver shoring_lms100 gtest_main)
  # pytest of the simulator's telegram encoder and server (test/test_*.py, no ROS master),
  # see ../../cmake/shoring_pytest.cmake
  include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/shoring_pytest.cmake")
  shoring_add_pytest()
  # rostest of the node against the simulated scanner on loopback.
  find_package(rostest REQUIRED)
  add_rostest(test/lms100.test)
endif()
