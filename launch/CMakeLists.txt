cmake_minimum_required(VERSION 3.0.2)
project(shoring_bringup)

find_package(catkin REQUIRED)

catkin_package()

# Launch files are used from the source tree (roslaunch finds them by package name).
install(FILES planning.launch geometric_planning.launch sim.launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # One rostest per launch file: it includes the real file and checks what it promises.
  add_rostest(test/planning_launch.test)
  add_rostest(test/geometric_planning_launch.test)
  add_rostest(test/sim_launch.test)
endif()

# The real robot (robot.launch, record.launch, check_robot) and its rostest against simulated
# devices (device_simulator on udp: buses, the simulated LMS100 on loopback).
install(FILES robot.launch record.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/check_robot DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/robot_launch.test)
  add_rostest(test/robot_sim_laser.test)
  add_rostest(test/robot_record.test)
endif()
