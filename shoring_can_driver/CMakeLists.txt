cmake_minimum_required(VERSION 3.0.2)
project(shoring_can_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  actionlib
  diagnostic_msgs
  geometry_msgs
  nav_msgs
  roscpp
  roslib
  sensor_msgs
  shoring_common
  shoring_msgs
  std_srvs
  tf2_ros
  trajectory_msgs
)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED yaml-cpp)
find_package(urdfdom REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES shoring_can_driver shoring_can_driver_ros
  CATKIN_DEPENDS actionlib diagnostic_msgs geometry_msgs nav_msgs roscpp roslib sensor_msgs
    shoring_common shoring_msgs std_srvs tf2_ros trajectory_msgs
)

# --- ROS-free library: transports, CANopen master, CiA 402, devices, simulators -------------
add_library(shoring_can_driver
  src/can_frame.cpp
  src/virtual_bus.cpp
  src/socketcan_transport.cpp
  src/udp_bus_transport.cpp
  src/bus_bridge.cpp
  src/candump_log.cpp
  src/canopen.cpp
  src/canopen_master.cpp
  src/cia402.cpp
  src/sim_cia402_drive.cpp
  src/bus_config.cpp
  src/joint_limits.cpp
  src/drive_chain.cpp
  src/trajectory_executor.cpp
  src/wsg.cpp
  src/sim_wsg_gripper.cpp
  src/diff_drive.cpp
)
# shoring_common (logging facade, bus URI) is ROS-free: only its own include and library.
target_include_directories(shoring_can_driver PUBLIC include ${shoring_common_INCLUDE_DIRS}
  ${YAML_CPP_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(shoring_can_driver ${shoring_common_LIBRARIES} ${YAML_CPP_LIBRARIES}
  ${urdfdom_LIBRARIES} Threads::Threads)

# Benchmark (run through bench/can_master at the repository root).
add_executable(can_master_bench bench/can_master_bench.cpp)
target_link_libraries(can_master_bench shoring_can_driver)
target_compile_definitions(can_master_bench PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Command-line SDO client and NMT on any bus URI (ROS-free).
add_executable(canopen_tool src/tools/canopen_tool.cpp)
target_link_libraries(canopen_tool shoring_can_driver)

# --- ROS glue and nodes ------------------------------------------------------------------------
add_library(shoring_can_driver_ros
  src/ros/common.cpp
  src/ros/arm_driver_node.cpp
  src/ros/gripper_driver_node.cpp
  src/ros/base_driver_node.cpp
  src/ros/device_simulator_node.cpp
)
target_include_directories(shoring_can_driver_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(shoring_can_driver_ros shoring_can_driver ${catkin_LIBRARIES})
add_dependencies(shoring_can_driver_ros ${catkin_EXPORTED_TARGETS})

add_executable(arm_driver src/nodes/arm_driver.cpp)
target_link_libraries(arm_driver shoring_can_driver_ros)
add_executable(gripper_driver src/nodes/gripper_driver.cpp)
target_link_libraries(gripper_driver shoring_can_driver_ros)
add_executable(base_driver src/nodes/base_driver.cpp)
target_link_libraries(base_driver shoring_can_driver_ros)
add_executable(device_simulator src/nodes/device_simulator.cpp)
target_link_libraries(device_simulator shoring_can_driver_ros)

install(TARGETS shoring_can_driver shoring_can_driver_ros arm_driver gripper_driver base_driver
  device_simulator canopen_tool
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # gtest of the library, on the virtual bus against the simulators (no ROS master).
  catkin_add_gtest(test_can_transport test/test_can_transport.cpp)
  target_link_libraries(test_can_transport shoring_can_driver gtest_main)
  catkin_add_gtest(test_canopen_master test/test_canopen_master.cpp)
  target_link_libraries(test_canopen_master shoring_can_driver gtest_main)
  catkin_add_gtest(test_golden_frames test/test_golden_frames.cpp)
  target_link_libraries(test_golden_frames shoring_can_driver gtest_main)
  catkin_add_gtest(test_drive_chain test/test_drive_chain.cpp)
  target_link_libraries(test_drive_chain shoring_can_driver gtest_main)
  catkin_add_gtest(test_bad_input test/test_bad_input.cpp)
  target_link_libraries(test_bad_input shoring_can_driver gtest_main)
  target_compile_definitions(test_bad_input PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  catkin_add_gtest(test_wsg test/test_wsg.cpp)
  target_link_libraries(test_wsg shoring_can_driver gtest_main)
  catkin_add_gtest(test_diff_drive test/test_diff_drive.cpp)
  target_link_libraries(test_diff_drive shoring_can_driver gtest_main)
  target_compile_definitions(test_diff_drive PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # The action is wire-identical to control_msgs' (md5 sums).
  catkin_add_gtest(test_action_md5 test/test_action_md5.cpp)
  target_include_directories(test_action_md5 PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_action_md5 ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_action_md5 ${catkin_EXPORTED_TARGETS})
  # rostest of the nodes: test/<name>.test, test scripts test/rostest_*.py.
  find_package(rostest REQUIRED)
  add_rostest(test/arm_driver.test)
  add_rostest(test/arm_driver_replay.test)
  add_rostest(test/arm_driver_udp.test)
  add_rostest(test/gripper_driver.test)
  add_rostest(test/gripper_homing.test)
  add_rostest(test/base_driver.test)
  add_rostest(test/python_canopen.test)
  # The launch files parse and name existing packages and nodes.
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  target_compile_definitions(test_drive_chain PRIVATE PACKAGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
