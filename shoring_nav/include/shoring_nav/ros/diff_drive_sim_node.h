// The diff_drive_sim node: a kinematic differential-drive robot with a ray-cast laser in a
// map_server world plus boxes, for node tests (the Bullet world replaces it later). Subscribes
// cmd_vel; publishes odom (nav_msgs/Odometry), tf odom -> base_link and base_link -> laser_link,
// scan (sensor_msgs/LaserScan), ~ground_truth (Odometry in the world frame) and ~in_collision.
// The odom frame coincides with the world frame.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <string>

#include "shoring_nav/diff_drive_sim.h"
#include "shoring_nav/map.h"

namespace shoring_nav {

class DiffDriveSimNode {
 public:
  // Simulates `world`; reads the parameters from `pnh`, throws std::invalid_argument naming a
  // bad one.
  DiffDriveSimNode(const OccupancyMap& world, const ros::NodeHandle& pnh);

 private:
  void readBoxes();  // ~boxes into the simulation, every number checked
  void onCmd(const geometry_msgs::Twist::ConstPtr& msg);
  void step();
  void publishScan();

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<DiffDriveSim> sim_;
  std::string odom_frame_, base_frame_, laser_frame_;
  ros::Publisher odom_pub_, truth_pub_, scan_pub_, collision_pub_;
  ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Time last_step_;
  ros::Timer step_timer_, scan_timer_;
};

}  // namespace shoring_nav
