# Top-level CMakeLists.txt of the catkin workspace whose source space is this repository.
#
# `catkin build` (catkin_tools, see the Makefile) builds each package on its own and does not
# read this file. It is here so that plain CMake / catkin_make can configure the whole
# workspace as one project: it includes catkin's toplevel.cmake, which finds every package
# below this directory and adds it in dependency order.
#
# toplevel.cmake is searched in this order:
#   1. -DCATKIN_TOPLEVEL_CMAKE=/path/to/toplevel.cmake
#   2. <prefix>/share/catkin/cmake for every prefix in CMAKE_PREFIX_PATH (CMake or environment)
#   3. /opt/ros/<distro>/share/catkin/cmake (ROS_DISTRO from the environment, then noetic)
#   4. /usr/share/catkin/cmake (Debian's catkin package)
cmake_minimum_required(VERSION 3.0.2)
# CMake wants a literal project() call here; toplevel.cmake repeats the same call.
project(Project)

if(NOT CATKIN_TOPLEVEL_CMAKE)
  set(_catkin_search_dirs "")
  set(_prefixes ${CMAKE_PREFIX_PATH})
  if(NOT "$ENV{CMAKE_PREFIX_PATH}" STREQUAL "")
    string(REPLACE ":" ";" _env_prefixes "$ENV{CMAKE_PREFIX_PATH}")
    list(APPEND _prefixes ${_env_prefixes})
  endif()
  foreach(_prefix ${_prefixes})
    list(APPEND _catkin_search_dirs "${_prefix}/share/catkin/cmake")
  endforeach()
  if(NOT "$ENV{ROS_DISTRO}" STREQUAL "")
    list(APPEND _catkin_search_dirs "/opt/ros/$ENV{ROS_DISTRO}/share/catkin/cmake")
  endif()
  list(APPEND _catkin_search_dirs "/opt/ros/noetic/share/catkin/cmake" "/usr/share/catkin/cmake")
  find_file(CATKIN_TOPLEVEL_CMAKE toplevel.cmake
    PATHS ${_catkin_search_dirs}
    NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
endif()

if(NOT CATKIN_TOPLEVEL_CMAKE OR NOT EXISTS "${CATKIN_TOPLEVEL_CMAKE}")
  message(FATAL_ERROR
    "catkin's toplevel.cmake was not found. Install catkin (Debian: `apt-get install catkin`, "
    "or run `make deps`) or pass -DCATKIN_TOPLEVEL_CMAKE=/path/to/toplevel.cmake.")
endif()
message(STATUS "Using catkin toplevel file: ${CATKIN_TOPLEVEL_CMAKE}")

# toplevel.cmake finds catkin and calls catkin_workspace(), which adds every package.
include("${CATKIN_TOPLEVEL_CMAKE}")
