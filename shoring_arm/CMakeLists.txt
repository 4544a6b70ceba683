cmake_minimum_required(VERSION 3.0.2)
project(shoring_arm)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# ROS only for the node, its conversions and the mains; the core links none of it.
find_package(catkin REQUIRED COMPONENTS
  actionlib
  actionlib_msgs
  geometry_msgs
  roscpp
  roslib
  sensor_msgs
  shoring_common
  shoring_msgs
  std_msgs
  std_srvs
  tf2_geometry_msgs
  tf2_ros
  trajectory_msgs
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES shoring_arm_core
  CATKIN_DEPENDS shoring_common
  DEPENDS EIGEN3 OMPL OCTOMAP orocos_kdl urdfdom
)

# ROS-free core: kinematics, collision world, planning, pick and place, the request planner.
# Include paths and libraries per target (no directory-wide catkin paths): `ldd` of the core
# shows no ROS library.
add_library(shoring_arm_core
  src/arm_planner.cpp
  src/collision_world.cpp
  src/kinematics.cpp
  src/motion_planner.cpp
  src/pick_place.cpp
  src/plan_queries.cpp
  src/plan_query.cpp
  src/robot_model.cpp
  src/scene.cpp
  src/trajectory.cpp
  src/types.cpp
)
target_include_directories(shoring_arm_core PUBLIC include ${shoring_common_INCLUDE_DIRS})
target_include_directories(shoring_arm_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS}
  ${OMPL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(shoring_arm_core
  ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
  yaml-cpp ${shoring_common_LIBRARIES})

# Command line: rosrun shoring_arm plan_query --pick|--place X Y Z YAW ... (the mains find the
# packages' files with roslib).
add_executable(plan_query src/nodes/plan_query_main.cpp)
target_include_directories(plan_query SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(plan_query shoring_arm_core ${catkin_LIBRARIES})
# Batch of queries from a file (bench/arm_planning).
add_executable(plan_queries src/nodes/plan_queries_main.cpp)
target_include_directories(plan_queries SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(plan_queries shoring_arm_core ${catkin_LIBRARIES})

# Node: arm_planner (pick/place and named-move actions, trajectory and gripper execution).
add_library(shoring_arm_ros src/ros/arm_planner_node.cpp src/ros/conversions.cpp
  src/ros/parameters.cpp)
target_include_directories(shoring_arm_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
add_dependencies(shoring_arm_ros ${catkin_EXPORTED_TARGETS})
target_link_libraries(shoring_arm_ros shoring_arm_core ${catkin_LIBRARIES})
add_executable(arm_planner src/nodes/arm_planner.cpp)
target_link_libraries(arm_planner shoring_arm_ros ${catkin_LIBRARIES})

# The reachability table of a tower's slots for the task planner (runs plan_queries).
catkin_install_python(PROGRAMS scripts/reach_table DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS shoring_arm_core shoring_arm_ros plan_query plan_queries arm_planner
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # gtest of the library: no master, the robot from shoring_description's URDF.
  catkin_add_gtest(test_arm_core
    test/test_main.cpp
    test/test_arm_planner.cpp
    test/test_kinematics.cpp
    test/test_collision_world.cpp
    test/test_motion_planner.cpp
    test/test_pick_place.cpp
    test/test_plan_queries.cpp
    test/test_plan_query.cpp
    test/test_scene.cpp
  )
  target_compile_definitions(test_arm_core PRIVATE
    SHORING_URDF="${CMAKE_CURRENT_SOURCE_DIR}/../src/shoring_description/urdf/shoring_robot.urdf"
    SHORING_ARM_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/arm_planner.yaml")
  # The test compares the core's forward kinematics with kdl_parser's chain (an independent
  # parser; it links roscpp, the core does not).
  find_package(kdl_parser REQUIRED)
  target_include_directories(test_arm_core SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS})
  target_link_libraries(test_arm_core shoring_arm_core ${kdl_parser_LIBRARIES})

  # pytest of reach_table (test/test_*.py): its table against direct plan_query calls.
  include("${CMAKE_CURRENT_SOURCE_DIR}/../cmake/shoring_pytest.cmake")
  shoring_add_pytest()

  # The launch files parse and name existing packages, nodes and files.
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  # --- rostest: tests of the nodes ------------------------------------------------------
  find_package(rostest REQUIRED)
  add_rostest_gtest(rostest_arm_planner test/arm_planner.test test/rostest_arm_planner.cpp)
  target_include_directories(rostest_arm_planner SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(rostest_arm_planner ${catkin_EXPORTED_TARGETS} arm_planner)
  target_link_libraries(rostest_arm_planner shoring_arm_ros ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  # End to end on shoring_can_driver's arm_driver and gripper_driver (simulated devices).
  add_rostest(test/arm_execution.test DEPENDENCIES arm_planner)
  # --- end of rostest lines -------------------------------------------------------------
endif()
