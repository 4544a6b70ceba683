cmake_minimum_required(VERSION 3.0.2)
project(shoring_description)

find_package(catkin REQUIRED)

catkin_package()

install(DIRECTORY urdf launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # pytest: check_urdf (liburdfdom-tools) accepts the URDF and rejects broken copies of it.
  include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/shoring_pytest.cmake")
  shoring_add_pytest()
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
endif()
