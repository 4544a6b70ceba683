cmake_minimum_required(VERSION 3.0.2)
project(shoring_msgs)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  geometry_msgs
  message_generation
  std_msgs
  trajectory_msgs
)

add_message_files(
  FILES
  AbstractAction.msg
  AbstractState.msg
  Atom.msg
  BlockCheck.msg
  BlockStates.msg
  CollisionBox.msg
  JointTolerance.msg
  MissionProgress.msg
  Plan.msg
)

add_service_files(
  FILES
  CheckArmConfiguration.srv
  CheckTower.srv
  GetAbstractState.srv
  PlanFromState.srv
  Render.srv
  SetAbstractState.srv
  Settle.srv
)

add_action_files(
  FILES
  FollowJointTrajectory.action
  GeometricCheck.action
  MoveArmTo.action
  PlanPickPlace.action
)

generate_messages(
  DEPENDENCIES
  actionlib_msgs
  geometry_msgs
  std_msgs
  trajectory_msgs
)

catkin_package(
  CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime std_msgs trajectory_msgs
)
