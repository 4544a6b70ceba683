// map_server: loads a map_server-format YAML map, publishes it latched on `map` (and
// `map_metadata`) and serves `static_map`. Usage: map_server MAP.yaml (or ~yaml_filename).
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <ros/ros.h>

#include "shoring_nav/ros/ros_glue.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_server");
  ros::NodeHandle nh, pnh("~");
  std::string yaml = argc > 1 ? argv[1] : "";
  if (yaml.empty() && !pnh.getParam("yaml_filename", yaml)) {
    ROS_FATAL("map_server: no map; usage: map_server MAP.yaml (or set ~yaml_filename)");
    return 1;
  }
  std::string frame_id = "map";
  // a frame of the wrong type or an empty one is an error, never silently "map" or ""
  if (pnh.hasParam("frame_id") && (!pnh.getParam("frame_id", frame_id) || frame_id.empty())) {
    ROS_FATAL("map_server: %s must be a non-empty frame name", pnh.resolveName("frame_id").c_str());
    return 1;
  }
  nav_msgs::GetMap::Response map_response;
  try {
    map_response.map = shoring_nav::toGridMsg(shoring_nav::loadMap(yaml), frame_id);
  } catch (const shoring_nav::MapError& e) {
    ROS_FATAL_STREAM("map_server: cannot load the map: " << e.what());
    return 1;
  }
  ROS_INFO("map_server: %s: %u x %u cells at %.3f m/cell", yaml.c_str(),
           map_response.map.info.width, map_response.map.info.height,
           map_response.map.info.resolution);
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  ros::Publisher meta_pub = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  map_pub.publish(map_response.map);
  meta_pub.publish(map_response.map.info);
  ros::ServiceServer service =
      nh.advertiseService<nav_msgs::GetMap::Request, nav_msgs::GetMap::Response>(
          "static_map", [&](nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
            res = map_response;
            return true;
          });
  ros::spin();
  return 0;
}
