// Conversions between ROS messages and the library's types, shared by the nodes, and the
// bridge from the library's logging hook to rosout.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"
#include "shoring_nav/map.h"

namespace shoring_nav {

Pose2D toPose2D(const geometry_msgs::Pose& pose);
Pose2D toPose2D(const geometry_msgs::Transform& t);
geometry_msgs::Pose toPoseMsg(const Pose2D& pose);

// The map as map_server publishes it, stamped now.
nav_msgs::OccupancyGrid toGridMsg(const OccupancyMap& map, const std::string& frame);
OccupancyMap fromGridMsg(const nav_msgs::OccupancyGrid& msg);
// The costmap with costmap_2d's cost-to-occupancy translation, stamped now.
nav_msgs::OccupancyGrid toGridMsg(const Costmap2D& costmap, const std::string& frame);

// A parameter tree (ros::param::get of a namespace) as YAML: structs become maps, arrays
// sequences, and every scalar its text (so the library's reader checks types itself).
YAML::Node toYaml(const XmlRpc::XmlRpcValue& value);

// A footprint parameter: a string "[[x, y], ...]" or an XmlRpc list of pairs; else a circle
// of ~robot_radius. Throws std::invalid_argument naming the parameter.
Polygon readFootprint(const ros::NodeHandle& nh, const std::string& name, double default_radius);

}  // namespace shoring_nav
