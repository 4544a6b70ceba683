#include "shoring_nav/ros/move_base_node.h"

#include <geometry_msgs/Twist.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "shoring_nav/ros/ros_glue.h"

namespace shoring_nav {

namespace {
MoveBaseConfig readConfig(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue tree;
  if (!ros::param::get(pnh.getNamespace(), tree)) tree = XmlRpc::XmlRpcValue();
  std::vector<std::string> warnings;
  const YAML::Node params = tree.getType() == XmlRpc::XmlRpcValue::TypeStruct
                                ? toYaml(tree)
                                : YAML::Node(YAML::NodeType::Map);
  MoveBaseConfig config = readMoveBaseConfig(params, pnh.getNamespace() + "/", warnings);
  for (const std::string& w : warnings) ROS_WARN("move_base: %s", w.c_str());
  return config;
}

std::string describe(const CostmapConfig& c) {
  std::string layers;
  if (c.params.use_static_layer) layers += " static";
  if (c.params.use_obstacle_layer) layers += " obstacle";
  layers += " known_objects";
  if (c.params.use_inflation_layer) layers += " inflation";
  std::string sources;
  for (const ObservationSource& s : c.sources) sources += " " + s.name + "(" + s.topic + ")";
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "frame %s, %s, inflation %.2f m x %.1f, layers:", c.global_frame.c_str(),
                c.params.rolling_window ? "rolling window" : "the map's size",
                c.params.inflation_radius_m, c.params.cost_scaling_factor);
  return buf + layers + ", sources:" + (sources.empty() ? " none" : sources);
}
}  // namespace

MoveBaseNode::MoveBaseNode()
    : pnh_("~"),
      tf_listener_(tf_buffer_),
      server_(nh_, "move_base", false),
      self_client_(nh_, "move_base", true),
      config_(readConfig(pnh_)) {
  global_frame_ = config_.global_costmap.global_frame;
  local_frame_ = config_.local_costmap.global_frame;
  base_frame_ = config_.global_costmap.robot_base_frame;
  controller_frequency_ = config_.controller_frequency_hz;
  transform_tolerance_ = config_.global_costmap.transform_tolerance_s;
  global_ = std::make_unique<LayeredCostmap>(config_.global_costmap.params);
  local_ = std::make_unique<LayeredCostmap>(config_.local_costmap.params);
  planner_.setParams(config_.planner);
  controller_ = std::make_unique<LocalPlanner>(config_.controller);
  navigator_ =
      std::make_unique<Navigator>(config_.navigator, *global_, *local_, planner_, *controller_);
  ROS_INFO("move_base: %s, %s; footprint inscribed radius %.3f m, circumscribed %.3f m",
           config_.base_global_planner.c_str(), config_.base_local_planner.c_str(),
           global_->inscribedRadius(), global_->circumscribedRadius());
  ROS_INFO("move_base: global costmap: %s", describe(config_.global_costmap).c_str());
  ROS_INFO("move_base: local costmap: %s", describe(config_.local_costmap).c_str());

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  // Where navfn and global_planner publish their plan: ~<planner name>/plan.
  plan_pub_ = pnh_.advertise<nav_msgs::Path>(config_.global_planner_name + "/plan", 1, true);
  goal_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("current_goal", 1, true);
  global_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("global_costmap/costmap", 1, true);
  local_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("local_costmap/costmap", 1);
  map_sub_ = nh_.subscribe(config_.global_costmap.map_topic, 1, &MoveBaseNode::onMap, this);
  std::vector<std::string> topics;
  for (const CostmapConfig* c : {&config_.global_costmap, &config_.local_costmap}) {
    for (const ObservationSource& s : c->sources) {
      if (std::find(topics.begin(), topics.end(), s.topic) != topics.end()) continue;
      topics.push_back(s.topic);
      scan_subs_.push_back(nh_.subscribe<sensor_msgs::LaserScan>(
          s.topic, 5, [this, topic = s.topic](const sensor_msgs::LaserScan::ConstPtr& msg) {
            onScan(msg, topic);
          }));
    }
  }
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
  if (config_.global_costmap.publish_frequency_hz > 0.0) {
    global_publish_timer_ =
        nh_.createTimer(ros::Duration(1.0 / config_.global_costmap.publish_frequency_hz),
                        [this](const ros::TimerEvent&) { publishCostmap(true); });
  }
  if (config_.local_costmap.publish_frequency_hz > 0.0) {
    local_publish_timer_ =
        nh_.createTimer(ros::Duration(1.0 / config_.local_costmap.publish_frequency_hz),
                        [this](const ros::TimerEvent&) { publishCostmap(false); });
  }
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

bool MoveBaseNode::localFromGlobal(Pose2D& transform) {
  transform = {};
  if (local_frame_ == global_frame_) return true;
  try {
    transform =
        toPose2D(tf_buffer_.lookupTransform(local_frame_, global_frame_, ros::Time(0)).transform);
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(2.0, "move_base: no %s -> %s: %s", local_frame_.c_str(),
                      global_frame_.c_str(), e.what());
    return false;
  }
}

void MoveBaseNode::applyKnownObjects(const Pose2D& local_from_global) {
  // The boxes are in the global frame; the local costmap gets them in its own.
  if (distance(local_from_global, objects_frame_) < 0.01 &&
      std::abs(normalizeAngle(local_from_global.yaw - objects_frame_.yaw)) < 0.005) {
    return;
  }
  std::vector<KnownObject> local = objects_;
  for (KnownObject& o : local) o.pose = compose(local_from_global, o.pose);
  local_->setKnownObjects(local);
  objects_frame_ = local_from_global;
}

void MoveBaseNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const OccupancyMap map = fromGridMsg(*msg);
  try {
    checkMap(map);
  } catch (const std::invalid_argument& e) {
    ROS_ERROR("move_base: map on %s ignored: %s", map_sub_.getTopic().c_str(), e.what());
    return;
  }
  global_->setStaticMap(map);
  local_->setStaticMap(map);  // for its resolution; drawn only when both frames agree
  global_->update();
  have_map_ = true;
  ROS_INFO("move_base: map %u x %u at %.3f m", map.width, map.height, map.resolution_m);
  global_costmap_pub_.publish(toGridMsg(global_->costmap(), global_frame_));
}

void MoveBaseNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg, const std::string& topic) {
  LaserScan scan;
  scan.angle_min_rad = msg->angle_min;
  scan.angle_increment_rad = msg->angle_increment;
  scan.range_min_m = msg->range_min;
  scan.range_max_m = msg->range_max;
  scan.ranges_m = msg->ranges;
  if (!std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      !std::isfinite(scan.range_max_m) || !(scan.range_max_m > 0.0)) {
    ROS_WARN_THROTTLE(2.0, "move_base: scan on %s dropped: non-finite angles or range_max",
                      topic.c_str());
    return;
  }
  struct Target {
    LayeredCostmap* costmap;
    const CostmapConfig* config;
  };
  for (const Target& t : {Target{global_.get(), &config_.global_costmap},
                          Target{local_.get(), &config_.local_costmap}}) {
    for (const ObservationSource& s : t.config->sources) {
      if (s.topic != topic) continue;
      const std::string& frame = s.sensor_frame.empty() ? msg->header.frame_id : s.sensor_frame;
      try {
        scan.sensor_pose = toPose2D(tf_buffer_
                                        .lookupTransform(t.config->global_frame, frame,
                                                         msg->header.stamp, ros::Duration(0.1))
                                        .transform);
      } catch (const tf2::TransformException& e) {
        ROS_WARN_THROTTLE(2.0, "move_base: scan on %s dropped, no transform: %s", topic.c_str(),
                          e.what());
        continue;
      }
      ScanUse use;
      use.marking = s.marking;
      use.clearing = s.clearing;
      use.obstacle_range_m = s.obstacle_range_m;
      use.raytrace_range_m = s.raytrace_range_m;
      use.inf_is_valid = s.inf_is_valid;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!have_map_) return;
      if (t.costmap == local_.get()) local_->updateOrigin(scan.sensor_pose.x, scan.sensor_pose.y);
      t.costmap->addScan(scan, use);
    }
  }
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
  objects_ = objects;
  global_->setKnownObjects(objects);
  Pose2D local_from_global;
  objects_frame_ = {1e9, 1e9, 0.0};
  if (localFromGlobal(local_from_global)) applyKnownObjects(local_from_global);
  ROS_INFO("move_base: %zu known objects", objects.size());
}

void MoveBaseNode::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  ROS_INFO("move_base: goal from move_base_simple/goal, sent to the action");
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose = *msg;
  self_client_.sendGoal(goal);
}

namespace {
// The pose's numbers, checked before anything is computed from them: "" or the reason, naming
// the message field (`field` is its path, e.g. "target_pose.pose").
std::string poseError(const geometry_msgs::Pose& pose, const std::string& field) {
  const auto& p = pose.position;
  const auto& q = pose.orientation;
  char text[256];
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    std::snprintf(text, sizeof text, "%s.position (%g, %g, %g) is not finite", field.c_str(), p.x,
                  p.y, p.z);
    return text;
  }
  // Also true for NaN or infinite components.
  if (!(std::abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) <= 1e-2)) {
    std::snprintf(text, sizeof text, "%s.orientation (%g, %g, %g, %g) is not a unit quaternion",
                  field.c_str(), q.x, q.y, q.z, q.w);
    return text;
  }
  return "";
}
}  // namespace

bool MoveBaseNode::goalInGlobalFrame(const geometry_msgs::PoseStamped& in, Pose2D& out,
                                     std::string& error, const std::string& field) {
  error = poseError(in.pose, field + ".pose");
  if (!error.empty()) return false;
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
      error = std::string("cannot transform ") + field + " into " + global_frame_ + ": " + e.what();
      return false;
    }
  }
  if (!std::isfinite(out.x) || !std::isfinite(out.y) || !std::isfinite(out.yaw)) {
    error = field + " is not finite in " + global_frame_;
    return false;
  }
  return true;
}

void MoveBaseNode::onGoal() {
  const auto goal = server_.acceptNewGoal();
  Pose2D target;
  std::string error;
  if (!goalInGlobalFrame(goal->target_pose, target, error, "target_pose")) {
    ROS_ERROR("move_base: goal rejected: %s", error.c_str());
    server_.setAborted(move_base_msgs::MoveBaseResult(), error);
    return;
  }
  geometry_msgs::PoseStamped current;  // as move_base: the goal in the global frame
  current.header.frame_id = global_frame_;
  current.header.stamp = ros::Time::now();
  current.pose = toPoseMsg(target);
  goal_pub_.publish(current);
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
  Pose2D pose, local_from_global;
  if (!have_map_ || !robotPose(pose) || !localFromGlobal(local_from_global)) {
    cmd_pub_.publish(geometry_msgs::Twist());
    return;
  }
  applyKnownObjects(local_from_global);
  const NavOutput out = navigator_->step(ros::Time::now().toSec(), pose,
                                         have_odom_ ? velocity_ : last_cmd_, local_from_global);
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
  // Numbers that are no pose are the caller's error, not "no path": the call fails with the
  // reason (roscpp sends an exception's text to the client as the service's error).
  // An empty start frame means the robot's pose: the start's numbers are not read then.
  error = poseError(req.goal.pose, "goal.pose");
  if (error.empty() && !req.start.header.frame_id.empty())
    error = poseError(req.start.pose, "start.pose");
  // Any finite tolerance: the planner's search for a goal cell is bounded by the map.
  if (error.empty() && !std::isfinite(req.tolerance))
    error = "tolerance " + std::to_string(req.tolerance) + " m is not finite (< 0: the default)";
  if (!error.empty()) {
    ROS_ERROR("move_base: make_plan: %s", error.c_str());
    throw std::invalid_argument("make_plan: " + error);
  }
  if (!goalInGlobalFrame(req.goal, goal, error, "goal")) {
    ROS_ERROR("move_base: make_plan: %s", error.c_str());
    return true;  // an empty plan, as move_base answers
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_) {
    ROS_ERROR("move_base: make_plan: no map received yet on %s", map_sub_.getTopic().c_str());
    return true;
  }
  if (req.start.header.frame_id.empty()) {
    if (!robotPose(start)) return true;
  } else if (!goalInGlobalFrame(req.start, start, error, "start")) {
    ROS_ERROR("move_base: make_plan: %s", error.c_str());
    return true;
  }
  global_->update();
  const PlanResult result =
      planFromFreeStart(planner_, global_->costmap(), start, goal, req.tolerance);
  if (!result.found()) {
    ROS_WARN("move_base: make_plan: no path (%s): %s", planStatusName(result.status),
             result.reason.c_str());
    return true;
  }
  res.plan = toPath(result.poses);
  plan_pub_.publish(res.plan);  // as navfn and global_planner do for every plan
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

void MoveBaseNode::publishCostmap(bool global) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_) return;
  if (global) {
    if (global_costmap_pub_.getNumSubscribers() == 0) return;
    global_->update();
    global_costmap_pub_.publish(toGridMsg(global_->costmap(), global_frame_));
  } else {
    local_->update();
    local_costmap_pub_.publish(toGridMsg(local_->costmap(), local_frame_));
  }
}

}  // namespace shoring_nav
