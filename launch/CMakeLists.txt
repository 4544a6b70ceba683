cmake_minimum_required(VERSION 3.0.2)
project(shoring_bringup)

find_package(catkin REQUIRED)

catkin_package()

# Launch files are used from the source tree (roslaunch finds them by package name).
install(FILES planning.launch geometric_planning.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
