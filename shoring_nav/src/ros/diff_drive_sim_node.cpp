#include "shoring_nav/ros/diff_drive_sim_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "shoring_common/ros_param.h"
#include "shoring_nav/ros/ros_glue.h"

namespace shoring_nav {

// A NaN or zero rate would make a timer that never fires: every number is checked.
using shoring_common::numberParam;

void DiffDriveSimNode::readBoxes() {
  XmlRpc::XmlRpcValue boxes;
  if (!pnh_.getParam("boxes", boxes)) return;
  // XmlRpcValue's conversions throw XmlRpcException, no std::exception, on a value of another
  // type: every type is checked before a value is taken.
  const std::string form = pnh_.resolveName("boxes") + ": give [[x, y, yaw, size_x, size_y], ...]";
  if (boxes.getType() != XmlRpc::XmlRpcValue::TypeArray) throw std::invalid_argument(form);
  for (int i = 0; i < boxes.size(); ++i) {
    XmlRpc::XmlRpcValue& box = boxes[i];
    if (box.getType() != XmlRpc::XmlRpcValue::TypeArray || box.size() != 5) {
      throw std::invalid_argument(form + "; box " + std::to_string(i) + " is not 5 numbers");
    }
    double v[5];
    for (int k = 0; k < 5; ++k) {
      const auto type = box[k].getType();
      if (type == XmlRpc::XmlRpcValue::TypeInt) {
        v[k] = int(box[k]);
      } else if (type == XmlRpc::XmlRpcValue::TypeDouble) {
        v[k] = double(box[k]);
      } else {
        throw std::invalid_argument(form + "; box " + std::to_string(i) + " holds no number");
      }
    }
    // within the start pose's bounds, and a box of some size
    const bool placed = std::abs(v[0]) <= 1e6 && std::abs(v[1]) <= 1e6 && std::abs(v[2]) <= 100;
    if (!placed || !(v[3] > 0 && v[3] <= 1e6) || !(v[4] > 0 && v[4] <= 1e6)) {
      throw std::invalid_argument(form + "; box " + std::to_string(i) +
                                  " is out of range or not finite (|x|, |y| <= 1e6 m, |yaw| <= "
                                  "100 rad, sizes in (0, 1e6] m)");
    }
    sim_->addBox({"box" + std::to_string(i), {v[0], v[1], v[2]}, v[3], v[4]});
  }
}

DiffDriveSimNode::DiffDriveSimNode(const OccupancyMap& world, const ros::NodeHandle& pnh)
    : pnh_(pnh) {
  LaserParams laser;
  laser.mount.x = numberParam(pnh_, "laser_x", 0.43, -10.0, 10.0);  // the URDF's laser_joint
  laser.beams = shoring_common::integerParam(pnh_, "laser_beams", 541, 2, 100000);
  laser.range_max_m = numberParam(pnh_, "laser_range_max", 20.0, 0.01, 1000.0);
  laser.noise_stddev_m = numberParam(pnh_, "laser_noise", 0.0, 0.0, 10.0);
  DiffDriveParams params;
  params.footprint = readFootprint(pnh_, "footprint", 0.3);
  sim_ = std::make_unique<DiffDriveSim>(world, params, laser);
  Pose2D start;
  start.x = numberParam(pnh_, "x", 1.0, -1e6, 1e6);
  start.y = numberParam(pnh_, "y", 1.0, -1e6, 1e6);
  start.yaw = numberParam(pnh_, "yaw", 0.0, -100.0, 100.0);
  sim_->setPose(start);
  readBoxes();
  odom_frame_ = shoring_common::typedParam(pnh_, "odom_frame", "odom");
  base_frame_ = shoring_common::typedParam(pnh_, "base_frame", "base_link");
  laser_frame_ = shoring_common::typedParam(pnh_, "laser_frame", "laser_link");  // the URDF's
  // off when robot_state_publisher sends the URDF's mount
  const bool publish_laser_tf = shoring_common::typedParam<bool>(pnh_, "publish_laser_tf", true);
  const double rate = numberParam(pnh_, "rate", 50.0, 0.1, 1000.0);
  const double scan_rate = numberParam(pnh_, "scan_rate", 10.0, 0.1, 1000.0);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  truth_pub_ = pnh_.advertise<nav_msgs::Odometry>("ground_truth", 10);
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
  collision_pub_ = pnh_.advertise<std_msgs::Bool>("in_collision", 10);
  cmd_sub_ = nh_.subscribe("cmd_vel", 5, &DiffDriveSimNode::onCmd, this);
  geometry_msgs::TransformStamped mount;
  mount.header.stamp = ros::Time::now();
  mount.header.frame_id = base_frame_;
  mount.child_frame_id = laser_frame_;
  mount.transform.translation.x = laser.mount.x;
  mount.transform.translation.z = 0.20;  // the URDF's laser_joint height
  mount.transform.rotation.w = 1.0;
  if (publish_laser_tf) static_broadcaster_.sendTransform(mount);
  last_step_ = ros::Time::now();
  step_timer_ =
      nh_.createTimer(ros::Duration(1.0 / rate), [this](const ros::TimerEvent&) { step(); });
  scan_timer_ = nh_.createTimer(ros::Duration(1.0 / scan_rate),
                                [this](const ros::TimerEvent&) { publishScan(); });
}

void DiffDriveSimNode::onCmd(const geometry_msgs::Twist::ConstPtr& msg) {
  sim_->setCommand({msg->linear.x, msg->angular.z}, ros::Time::now().toSec());
}

void DiffDriveSimNode::step() {
  const ros::Time now = ros::Time::now();
  const double dt = (now - last_step_).toSec();
  last_step_ = now;
  if (dt <= 0.0 || dt > 1.0) return;
  sim_->step(now.toSec(), dt);
  const Pose2D& p = sim_->pose();
  nav_msgs::Odometry odom;
  odom.header.stamp = now;
  odom.header.frame_id = odom_frame_;
  odom.child_frame_id = base_frame_;
  odom.pose.pose = toPoseMsg(p);
  odom.twist.twist.linear.x = sim_->velocity().v;
  odom.twist.twist.angular.z = sim_->velocity().w;
  odom_pub_.publish(odom);
  truth_pub_.publish(odom);
  geometry_msgs::TransformStamped t;
  t.header = odom.header;
  t.child_frame_id = base_frame_;
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.rotation = odom.pose.pose.orientation;
  broadcaster_.sendTransform(t);
  std_msgs::Bool collision;
  collision.data = sim_->inCollision();
  if (collision.data) ROS_WARN_THROTTLE(1.0, "diff_drive_sim: the robot is in collision");
  collision_pub_.publish(collision);
}

void DiffDriveSimNode::publishScan() {
  const LaserParams& l = sim_->laser();
  sensor_msgs::LaserScan scan;
  scan.header.stamp = last_step_;
  scan.header.frame_id = laser_frame_;
  scan.angle_min = l.angle_min_rad;
  scan.angle_max = l.angle_max_rad;
  scan.angle_increment = (l.angle_max_rad - l.angle_min_rad) / std::max(1, l.beams - 1);
  scan.range_min = l.range_min_m;
  scan.range_max = l.range_max_m;
  scan.ranges = sim_->scan();
  for (float& r : scan.ranges) {
    if (r > l.range_max_m) r = std::numeric_limits<float>::infinity();  // REP 117: no return
  }
  scan_pub_.publish(scan);
}

}  // namespace shoring_nav
