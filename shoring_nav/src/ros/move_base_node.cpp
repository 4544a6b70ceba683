#include "shoring_nav/ros/move_base_node.h"

#include <geometry_msgs/Twist.h>

#include <algorithm>
#include <cmath>

#include "shoring_nav/ros/ros_glue.h"

namespace shoring_nav {

namespace {
CostmapParams readCostmapParams(const ros::NodeHandle& nh, const Polygon& footprint, bool rolling) {
  CostmapParams p;
  p.footprint = footprint;
  nh.param("rolling_window", p.rolling_window, rolling);
  nh.param("width", p.width_m, 3.0);
  nh.param("height", p.height_m, 3.0);
  nh.param("resolution", p.resolution_m, 0.05);
  nh.param("static_layer/enabled", p.use_static_layer, true);
  nh.param("track_unknown_space", p.track_unknown_space, false);
  nh.param("static_layer/lethal_cost_threshold", p.lethal_threshold, 100);
  nh.param("static_layer/trinary_costmap", p.trinary_costmap, true);
  nh.param("obstacle_layer/enabled", p.use_obstacle_layer, true);
  nh.param("obstacle_layer/obstacle_range", p.obstacle_range_m, 2.5);
  nh.param("obstacle_layer/raytrace_range", p.raytrace_range_m, 3.0);
  nh.param("inflation_layer/enabled", p.use_inflation_layer, true);
  nh.param("inflation_layer/inflation_radius", p.inflation_radius_m, 0.55);
  nh.param("inflation_layer/cost_scaling_factor", p.cost_scaling_factor, 10.0);
  nh.param("inflation_layer/inflate_unknown", p.inflate_unknown, false);
  return p;
}
}  // namespace

MoveBaseNode::MoveBaseNode()
    : pnh_("~"),
      tf_listener_(tf_buffer_),
      server_(nh_, "move_base", false),
      self_client_(nh_, "move_base", true) {
  pnh_.param<std::string>("global_frame", global_frame_, "map");
  pnh_.param<std::string>("robot_base_frame", base_frame_, "base_link");
  pnh_.param("controller_frequency", controller_frequency_, 20.0);
  pnh_.param("publish_frequency", publish_frequency_, 2.0);
  pnh_.param("transform_tolerance", transform_tolerance_, 0.3);
  const Polygon footprint = readFootprint(pnh_, "footprint", 0.3);
  global_ = std::make_unique<LayeredCostmap>(
      readCostmapParams(ros::NodeHandle(pnh_, "global_costmap"), footprint, false));
  local_ = std::make_unique<LayeredCostmap>(
      readCostmapParams(ros::NodeHandle(pnh_, "local_costmap"), footprint, true));
  readPlannerParams();
  NavigatorParams n;
  pnh_.param("planner_frequency", n.planner_frequency, 0.0);
  pnh_.param("planner_patience", n.planner_patience, 5.0);
  pnh_.param("max_planning_retries", n.max_planning_retries, -1);
  pnh_.param("controller_patience", n.controller_patience, 15.0);
  pnh_.param("oscillation_timeout", n.oscillation_timeout, 0.0);
  pnh_.param("oscillation_distance", n.oscillation_distance, 0.5);
  pnh_.param("recovery_behavior_enabled", n.recovery_behavior_enabled, true);
  pnh_.param("clearing_rotation_allowed", n.clearing_rotation_allowed, true);
  pnh_.param("conservative_reset_dist", n.conservative_reset_dist, 3.0);
  pnh_.param("aggressive_reset_dist", n.aggressive_reset_dist, -1.0);
  n.controller_period = 1.0 / controller_frequency_;
  navigator_ = std::make_unique<Navigator>(n, *global_, *local_, planner_, *controller_);
  ROS_INFO("move_base: footprint with inscribed radius %.3f m, circumscribed %.3f m",
           global_->inscribedRadius(), global_->circumscribedRadius());

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  plan_pub_ = pnh_.advertise<nav_msgs::Path>("global_plan", 1, true);
  global_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("global_costmap/costmap", 1, true);
  local_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("local_costmap/costmap", 1);
  map_sub_ = nh_.subscribe("map", 1, &MoveBaseNode::onMap, this);
  scan_sub_ = nh_.subscribe("scan", 5, &MoveBaseNode::onScan, this);
  odom_sub_ = nh_.subscribe("odom", 5, &MoveBaseNode::onOdom, this);
  objects_sub_ = nh_.subscribe("known_objects", 1, &MoveBaseNode::onKnownObjects, this);
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &MoveBaseNode::onSimpleGoal, this);
  make_plan_srv_ = pnh_.advertiseService("make_plan", &MoveBaseNode::onMakePlan, this);
  clear_srv_ = pnh_.advertiseService("clear_costmaps", &MoveBaseNode::onClearCostmaps, this);
  server_.registerGoalCallback([this] { onGoal(); });
  server_.registerPreemptCallback([this] { onPreempt(); });
  server_.start();
  control_timer_ = nh_.createTimer(ros::Duration(1.0 / controller_frequency_),
                                   [this](const ros::TimerEvent&) { controlCycle(); });
  publish_timer_ = nh_.createTimer(ros::Duration(1.0 / std::max(0.1, publish_frequency_)),
                                   [this](const ros::TimerEvent&) { publishCostmaps(); });
}

void MoveBaseNode::readPlannerParams() {
  GlobalPlannerParams g;
  ros::NodeHandle gp(pnh_, "GlobalPlanner");
  gp.param("use_dijkstra", g.use_dijkstra, true);
  gp.param("neutral_cost", g.neutral_cost, 50.0);
  gp.param("cost_factor", g.cost_factor, 3.0);
  int lethal = g.lethal_cost;
  gp.param("lethal_cost", lethal, lethal);
  g.lethal_cost = static_cast<uint8_t>(std::clamp(lethal, 1, 255));
  gp.param("allow_unknown", g.allow_unknown, true);
  gp.param("default_tolerance", g.default_tolerance_m, 0.0);
  gp.param("smooth_path", g.smooth_path, true);
  planner_.setParams(g);
  LocalPlannerParams l;
  ros::NodeHandle dp(pnh_, "DWAPlannerROS");
  dp.param("max_vel_x", l.max_vel_x, l.max_vel_x);
  dp.param("min_vel_x", l.min_vel_x, l.min_vel_x);
  dp.param("max_vel_theta", l.max_vel_theta, l.max_vel_theta);
  dp.param("min_vel_trans", l.min_vel_trans, l.min_vel_trans);
  dp.param("min_vel_theta", l.min_vel_theta, l.min_vel_theta);
  dp.param("acc_lim_x", l.acc_lim_x, l.acc_lim_x);
  dp.param("acc_lim_theta", l.acc_lim_theta, l.acc_lim_theta);
  dp.param("sim_time", l.sim_time, l.sim_time);
  dp.param("sim_granularity", l.sim_granularity, l.sim_granularity);
  dp.param("vx_samples", l.vx_samples, l.vx_samples);
  dp.param("vth_samples", l.vth_samples, l.vth_samples);
  dp.param("path_distance_bias", l.path_distance_bias, l.path_distance_bias);
  dp.param("goal_distance_bias", l.goal_distance_bias, l.goal_distance_bias);
  dp.param("occdist_scale", l.occdist_scale, l.occdist_scale);
  dp.param("forward_point_distance", l.forward_point_distance, l.forward_point_distance);
  dp.param("xy_goal_tolerance", l.xy_goal_tolerance, l.xy_goal_tolerance);
  dp.param("yaw_goal_tolerance", l.yaw_goal_tolerance, l.yaw_goal_tolerance);
  dp.param("oscillation_reset_dist", l.oscillation_reset_dist, l.oscillation_reset_dist);
  dp.param("oscillation_reset_angle", l.oscillation_reset_angle, l.oscillation_reset_angle);
  l.sim_period = 1.0 / controller_frequency_;
  controller_ = std::make_unique<LocalPlanner>(l);
}

bool MoveBaseNode::robotPose(Pose2D& pose) {
  try {
    const auto t = tf_buffer_.lookupTransform(global_frame_, base_frame_, ros::Time(0));
    if ((ros::Time::now() - t.header.stamp).toSec() > transform_tolerance_ &&
        !t.header.stamp.isZero()) {
      ROS_WARN_THROTTLE(2.0, "move_base: %s -> %s is %.2f s old (transform_tolerance %.2f)",
                        global_frame_.c_str(), base_frame_.c_str(),
                        (ros::Time::now() - t.header.stamp).toSec(), transform_tolerance_);
    }
    pose = toPose2D(t.transform);
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(2.0, "move_base: no robot pose: %s", e.what());
    return false;
  }
}

void MoveBaseNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const OccupancyMap map = fromGridMsg(*msg);
  global_->setStaticMap(map);
  local_->setStaticMap(map);
  global_->update();
  have_map_ = true;
  ROS_INFO("move_base: map %u x %u at %.3f m", map.width, map.height, map.resolution_m);
  global_costmap_pub_.publish(toGridMsg(global_->costmap(), global_frame_));
}

void MoveBaseNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  LaserScanData scan;
  try {
    const auto t = tf_buffer_.lookupTransform(global_frame_, msg->header.frame_id,
                                              msg->header.stamp, ros::Duration(0.1));
    scan.sensor_pose = toPose2D(t.transform);
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(2.0, "move_base: scan dropped, no transform: %s", e.what());
    return;
  }
  scan.angle_min_rad = msg->angle_min;
  scan.angle_increment_rad = msg->angle_increment;
  scan.range_min_m = msg->range_min;
  scan.range_max_m = msg->range_max;
  scan.ranges_m = msg->ranges;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_) return;
  local_->updateOrigin(scan.sensor_pose.x, scan.sensor_pose.y);
  global_->addScan(scan);
  local_->addScan(scan);
}

void MoveBaseNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  velocity_ = {msg->twist.twist.linear.x, msg->twist.twist.angular.z};
  have_odom_ = true;
}

void MoveBaseNode::onKnownObjects(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  std::vector<KnownObject> objects;
  for (const auto& m : msg->markers) {
    if (m.action == visualization_msgs::Marker::DELETEALL) objects.clear();
    if (m.action != visualization_msgs::Marker::ADD || m.type != visualization_msgs::Marker::CUBE)
      continue;
    if (!m.header.frame_id.empty() && m.header.frame_id != global_frame_) {
      ROS_WARN("move_base: known object %s/%d in frame %s, expected %s; ignored", m.ns.c_str(),
               m.id, m.header.frame_id.c_str(), global_frame_.c_str());
      continue;
    }
    objects.push_back({m.ns + "/" + std::to_string(m.id), toPose2D(m.pose), m.scale.x, m.scale.y});
  }
  std::lock_guard<std::mutex> lock(mutex_);
  global_->setKnownObjects(objects);
  local_->setKnownObjects(objects);
  ROS_INFO("move_base: %zu known objects", objects.size());
}

void MoveBaseNode::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  ROS_INFO("move_base: goal from move_base_simple/goal, sent to the action");
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose = *msg;
  self_client_.sendGoal(goal);
}

bool MoveBaseNode::goalInGlobalFrame(const geometry_msgs::PoseStamped& in, Pose2D& out,
                                     std::string& error) {
  if (in.header.frame_id.empty() || in.header.frame_id == global_frame_) {
    out = toPose2D(in.pose);
  } else {
    try {
      const auto t = tf_buffer_.lookupTransform(global_frame_, in.header.frame_id, ros::Time(0));
      const Pose2D frame = toPose2D(t.transform), p = toPose2D(in.pose);
      out = {frame.x + std::cos(frame.yaw) * p.x - std::sin(frame.yaw) * p.y,
             frame.y + std::sin(frame.yaw) * p.x + std::cos(frame.yaw) * p.y,
             normalizeAngle(frame.yaw + p.yaw)};
    } catch (const tf2::TransformException& e) {
      error = std::string("cannot transform the goal into ") + global_frame_ + ": " + e.what();
      return false;
    }
  }
  const auto& q = in.pose.orientation;
  if (std::abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) > 1e-2) {
    error = "the goal's orientation is not a unit quaternion";
    return false;
  }
  return true;
}

void MoveBaseNode::onGoal() {
  const auto goal = server_.acceptNewGoal();
  Pose2D target;
  std::string error;
  if (!goalInGlobalFrame(goal->target_pose, target, error)) {
    ROS_ERROR("move_base: goal rejected: %s", error.c_str());
    server_.setAborted(move_base_msgs::MoveBaseResult(), error);
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ROS_INFO("move_base: new goal (%.2f, %.2f, %.2f)", target.x, target.y, target.yaw);
  navigator_->setGoal(target, ros::Time::now().toSec());
}

void MoveBaseNode::onPreempt() {
  std::lock_guard<std::mutex> lock(mutex_);
  navigator_->cancel();
  cmd_pub_.publish(geometry_msgs::Twist());
  server_.setPreempted();
}

void MoveBaseNode::controlCycle() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!server_.isActive()) return;
  Pose2D pose;
  if (!have_map_ || !robotPose(pose)) {
    cmd_pub_.publish(geometry_msgs::Twist());
    return;
  }
  const NavOutput out =
      navigator_->step(ros::Time::now().toSec(), pose, have_odom_ ? velocity_ : last_cmd_);
  geometry_msgs::Twist cmd;
  cmd.linear.x = out.cmd.v;
  cmd.angular.z = out.cmd.w;
  cmd_pub_.publish(cmd);
  last_cmd_ = out.cmd;
  if (out.new_plan) plan_pub_.publish(toPath(navigator_->plan()));
  move_base_msgs::MoveBaseFeedback feedback;
  feedback.base_position.header.frame_id = global_frame_;
  feedback.base_position.header.stamp = ros::Time::now();
  feedback.base_position.pose = toPoseMsg(pose);
  server_.publishFeedback(feedback);
  if (out.status == NavStatus::kSucceeded) {
    ROS_INFO("move_base: goal reached");
    server_.setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
  } else if (out.status == NavStatus::kAborted) {
    ROS_ERROR("move_base: %s", out.message.c_str());
    server_.setAborted(move_base_msgs::MoveBaseResult(), out.message);
  }
}

nav_msgs::Path MoveBaseNode::toPath(const std::vector<Pose2D>& poses) const {
  nav_msgs::Path path;
  path.header.frame_id = global_frame_;
  path.header.stamp = ros::Time::now();
  for (const Pose2D& p : poses) {
    geometry_msgs::PoseStamped s;
    s.header = path.header;
    s.pose = toPoseMsg(p);
    path.poses.push_back(s);
  }
  return path;
}

bool MoveBaseNode::onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
  Pose2D start, goal;
  std::string error;
  if (!goalInGlobalFrame(req.goal, goal, error)) {
    ROS_ERROR("move_base: make_plan: goal: %s", error.c_str());
    return true;  // an empty plan, as move_base answers
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_) {
    ROS_ERROR("move_base: make_plan: no map received yet on %s", map_sub_.getTopic().c_str());
    return true;
  }
  if (req.start.header.frame_id.empty()) {
    if (!robotPose(start)) return true;
  } else if (!goalInGlobalFrame(req.start, start, error)) {
    ROS_ERROR("move_base: make_plan: start: %s", error.c_str());
    return true;
  }
  global_->update();
  const PlanResult result = planner_.makePlan(global_->costmap(), start, goal, req.tolerance);
  if (!result.found()) {
    ROS_WARN("move_base: make_plan: no path (%s): %s", planStatusName(result.status),
             result.reason.c_str());
    return true;
  }
  res.plan = toPath(result.poses);
  ROS_INFO("move_base: make_plan: %zu poses, %.2f m", result.poses.size(), result.length_m);
  return true;
}

bool MoveBaseNode::onClearCostmaps(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  global_->clearAllObstacles();
  local_->clearAllObstacles();
  ROS_INFO("move_base: costmaps cleared");
  return true;
}

void MoveBaseNode::publishCostmaps() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_) return;
  global_->update();
  local_->update();
  if (global_costmap_pub_.getNumSubscribers() > 0) {
    global_costmap_pub_.publish(toGridMsg(global_->costmap(), global_frame_));
  }
  local_costmap_pub_.publish(toGridMsg(local_->costmap(), global_frame_));
}

}  // namespace shoring_nav
