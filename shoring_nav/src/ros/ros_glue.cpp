#include "shoring_nav/ros/ros_glue.h"

#include <tf2/utils.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>

namespace shoring_nav {

Pose2D toPose2D(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, tf2::getYaw(pose.orientation)};
}

Pose2D toPose2D(const geometry_msgs::Transform& t) {
  return {t.translation.x, t.translation.y, tf2::getYaw(t.rotation)};
}

geometry_msgs::Pose toPoseMsg(const Pose2D& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation.z = std::sin(pose.yaw / 2);
  msg.orientation.w = std::cos(pose.yaw / 2);
  return msg;
}

nav_msgs::OccupancyGrid toGridMsg(const OccupancyMap& map, const std::string& frame) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame;
  msg.header.stamp = ros::Time::now();
  msg.info.map_load_time = msg.header.stamp;
  msg.info.resolution = map.resolution_m;
  msg.info.width = map.width;
  msg.info.height = map.height;
  msg.info.origin = toPoseMsg({map.origin_x_m, map.origin_y_m, map.origin_yaw_rad});
  msg.data = map.data;
  return msg;
}

OccupancyMap fromGridMsg(const nav_msgs::OccupancyGrid& msg) {
  OccupancyMap map;
  map.width = msg.info.width;
  map.height = msg.info.height;
  map.resolution_m = msg.info.resolution;
  const Pose2D origin = toPose2D(msg.info.origin);
  map.origin_x_m = origin.x;
  map.origin_y_m = origin.y;
  map.origin_yaw_rad = origin.yaw;
  map.data = msg.data;
  return map;
}

nav_msgs::OccupancyGrid toGridMsg(const Costmap2D& costmap, const std::string& frame) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame;
  msg.header.stamp = ros::Time::now();
  msg.info.resolution = costmap.resolution();
  msg.info.width = costmap.width();
  msg.info.height = costmap.height();
  msg.info.origin = toPoseMsg({costmap.originX(), costmap.originY(), 0.0});
  msg.data.resize(costmap.data().size());
  for (std::size_t i = 0; i < msg.data.size(); ++i) {
    msg.data[i] = costToOccupancy(costmap.data()[i]);
  }
  return msg;
}

YAML::Node toYaml(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue& v = const_cast<XmlRpc::XmlRpcValue&>(value);  // XmlRpc's accessors
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& kv : v) map[kv.first] = toYaml(kv.second);
      return map;
    }
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) list.push_back(toYaml(v[i]));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v) ? "true" : "false");
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(std::to_string(static_cast<int>(v)));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char buf[40];
      std::snprintf(buf, sizeof(buf), "%.17g", static_cast<double>(v));
      return YAML::Node(std::string(buf));
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    default:
      return YAML::Node(YAML::NodeType::Null);
  }
}

Polygon readFootprint(const ros::NodeHandle& nh, const std::string& name, double default_radius) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) {
    double radius = default_radius;
    nh.param("robot_radius", radius, default_radius);
    return circleFootprint(radius);
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    return parseFootprint(static_cast<std::string>(value));
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray || value.size() < 3) {
    throw std::invalid_argument(nh.resolveName(name) + ": expected a list of at least 3 [x, y]");
  }
  Polygon polygon;
  for (int i = 0; i < value.size(); ++i) {
    XmlRpc::XmlRpcValue& point = value[i];
    if (point.getType() != XmlRpc::XmlRpcValue::TypeArray || point.size() != 2) {
      throw std::invalid_argument(nh.resolveName(name) + ": point " + std::to_string(i) +
                                  " is not [x, y]");
    }
    auto number = [&](XmlRpc::XmlRpcValue& v) {
      if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return double(static_cast<int>(v));
      if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
      throw std::invalid_argument(nh.resolveName(name) + ": point " + std::to_string(i) +
                                  " has a non-number");
    };
    polygon.push_back({number(point[0]), number(point[1])});
  }
  return polygon;
}

}  // namespace shoring_nav
