cmake_minimum_required(VERSION 3.0.2)
project(shoring_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED)
find_package(Threads REQUIRED)

# The Python package shoring_common (src/shoring_common/, see setup.py).
catkin_python_setup()

# No CATKIN_DEPENDS: the library links no ROS. include/shoring_common/rosout_log.h is
# header-only and compiles in the node that includes it (which depends on roscpp itself).
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES shoring_common
)

add_library(shoring_common
  src/log.cpp
  src/bus_uri.cpp
)
target_include_directories(shoring_common PUBLIC include)
target_link_libraries(shoring_common Threads::Threads)

install(TARGETS shoring_common
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_shoring_common test/test_log.cpp test/test_bus_uri.cpp)
  target_link_libraries(test_shoring_common shoring_common gtest_main)
  # The rosout bridge against real rosconsole (no master needed to log).
  find_package(rosconsole QUIET)
  if(rosconsole_FOUND)
    catkin_add_gtest(test_rosout_log test/test_rosout_log.cpp)
    target_include_directories(test_rosout_log PRIVATE ${rosconsole_INCLUDE_DIRS})
    target_link_libraries(test_rosout_log shoring_common ${rosconsole_LIBRARIES} gtest_main)
  endif()
  # The typed parameters (ros_param.h) against a real rosmaster.
  find_package(roscpp QUIET)
  find_package(rostest QUIET)
  if(roscpp_FOUND AND rostest_FOUND)
    add_rostest_gtest(test_ros_param test/ros_param.test test/test_ros_param.cpp)
    target_include_directories(test_ros_param PRIVATE include)
    target_include_directories(test_ros_param SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS})
    target_link_libraries(test_ros_param ${roscpp_LIBRARIES} ${GTEST_LIBRARIES})
  endif()
  # pytest unit tests of the Python package (test/test_*.py), see ../../cmake/shoring_pytest.cmake
  include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/shoring_pytest.cmake")
  shoring_add_pytest()
endif()
