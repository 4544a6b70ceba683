// The move_base node: the MoveBase action, ~make_plan, ~clear_costmaps and move_base_simple/goal
// over the library's navigator (global + local costmap, global planner, local planner,
// recoveries). Parameters in move_base's layout (shoring_nav/move_base_config.h); the local
// costmap lives in its own global_frame (odom in the usual setup), the global one in the map's.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shoring_nav/costmap.h"
#include "shoring_nav/geometry.h"
#include "shoring_nav/global_planner.h"
#include "shoring_nav/local_planner.h"
#include "shoring_nav/move_base_config.h"
#include "shoring_nav/navigator.h"

namespace shoring_nav {

class MoveBaseNode {
 public:
  // Reads the private parameters; throws std::invalid_argument naming a bad one.
  MoveBaseNode();

 private:
  bool robotPose(Pose2D& pose);
  bool localFromGlobal(Pose2D& transform);
  void applyKnownObjects(const Pose2D& local_from_global);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg, const std::string& topic);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onKnownObjects(const visualization_msgs::MarkerArray::ConstPtr& msg);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  // `field` names the message field in the error ("target_pose", "goal", "start").
  bool goalInGlobalFrame(const geometry_msgs::PoseStamped& in, Pose2D& out, std::string& error,
                         const std::string& field);
  void onGoal();
  void onPreempt();
  void controlCycle();
  nav_msgs::Path toPath(const std::vector<Pose2D>& poses) const;
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  bool onClearCostmaps(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void publishCostmap(bool global);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> server_;
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> self_client_;
  MoveBaseConfig config_;
  std::string global_frame_, local_frame_, base_frame_;
  double controller_frequency_ = 20.0, transform_tolerance_ = 0.3;
  std::vector<KnownObject> objects_;     // in the global frame
  Pose2D objects_frame_{1e9, 1e9, 0.0};  // local_from_global the local copy was made with
  std::unique_ptr<LayeredCostmap> global_, local_;
  GlobalPlanner planner_;
  std::unique_ptr<LocalPlanner> controller_;
  std::unique_ptr<Navigator> navigator_;
  std::mutex mutex_;
  bool have_map_ = false, have_odom_ = false;
  Twist2D velocity_, last_cmd_;
  ros::Publisher cmd_pub_, plan_pub_, goal_pub_, global_costmap_pub_, local_costmap_pub_;
  ros::Subscriber map_sub_, odom_sub_, objects_sub_, simple_goal_sub_;
  std::vector<ros::Subscriber> scan_subs_;
  ros::ServiceServer make_plan_srv_, clear_srv_;
  ros::Timer control_timer_, global_publish_timer_, local_publish_timer_;
};

}  // namespace shoring_nav
