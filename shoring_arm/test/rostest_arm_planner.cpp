// rostest of the arm_planner node: pick/place and move actions over a real master and tf2,
// with this test serving the FollowJointTrajectory controller.
#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <shoring_msgs/CheckArmConfiguration.h>
#include <shoring_msgs/FollowJointTrajectoryAction.h>
#include <shoring_msgs/MoveArmToAction.h>
#include <shoring_msgs/PlanPickPlaceAction.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <cmath>
#include <functional>
#include <limits>
#include <mutex>

#include "shoring_arm/ros/parameters.h"
#include "shoring_arm/scene.h"

namespace {

using PickPlaceClient = actionlib::SimpleActionClient<shoring_msgs::PlanPickPlaceAction>;
using MoveClient = actionlib::SimpleActionClient<shoring_msgs::MoveArmToAction>;
using ControllerServer = actionlib::SimpleActionServer<shoring_msgs::FollowJointTrajectoryAction>;

const std::vector<double> kTransport{0.0, -0.3, 2.0, 0.0, 1.44, 0.0};

geometry_msgs::PoseStamped poseAt(double x, double y, double z, double yaw) {
  geometry_msgs::PoseStamped pose;
  pose.header.frame_id = "base_link";
  pose.pose.position.x = x;
  pose.pose.position.y = y;
  pose.pose.position.z = z;
  pose.pose.orientation.z = std::sin(yaw / 2);
  pose.pose.orientation.w = std::cos(yaw / 2);
  return pose;
}

shoring_msgs::CollisionBox boxAt(const std::string& id, double x, double y, double z, double yaw,
                                 double sx, double sy, double sz) {
  shoring_msgs::CollisionBox box;
  box.id = id;
  box.pose = poseAt(x, y, z, yaw);
  box.size_m.x = sx;
  box.size_m.y = sy;
  box.size_m.z = sz;
  return box;
}

// What the node asked of the controller and the gripper, in order: "motion", "open", "grasp".
struct Log {
  std::mutex mutex;
  std::vector<std::string> events;
  std::vector<trajectory_msgs::JointTrajectory> received;
  void add(const std::string& event) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back(event);
  }
};

// The controller: records every trajectory and reports success.
struct FakeController {
  Log& log;
  std::unique_ptr<ControllerServer> server;
  FakeController(ros::NodeHandle& nh, Log& log_) : log(log_) {
    server = std::make_unique<ControllerServer>(
        nh, "test_controller/follow_joint_trajectory",
        [this](const shoring_msgs::FollowJointTrajectoryGoalConstPtr& goal) {
          {
            std::lock_guard<std::mutex> lock(log.mutex);
            log.received.push_back(goal->trajectory);
            log.events.push_back("motion");
          }
          shoring_msgs::FollowJointTrajectoryResult result;
          result.error_code = shoring_msgs::FollowJointTrajectoryResult::SUCCESSFUL;
          server->setSucceeded(result);
        },
        false);
    server->start();
  }
};

// The gripper's open and grasp services (std_srvs/Trigger, as gripper_driver offers them); the
// grasp finds a part unless told otherwise.
struct FakeGripper {
  Log& log;
  bool part = true;
  ros::ServiceServer open, grasp;
  FakeGripper(ros::NodeHandle& nh, Log& log_) : log(log_) {
    using Request = std_srvs::Trigger::Request;
    using Response = std_srvs::Trigger::Response;
    open = nh.advertiseService<Request, Response>("test_gripper/open",
                                                  [this](Request&, Response& response) {
                                                    log.add("open");
                                                    response.success = true;
                                                    response.message = "open at 110 mm";
                                                    return true;
                                                  });
    grasp = nh.advertiseService<Request, Response>(
        "test_gripper/grasp", [this](Request&, Response& response) {
          log.add("grasp");
          response.success = part;
          response.message = part ? "holding a part" : "grasp failed: no part between the fingers";
          return true;
        });
  }
};

class ArmPlannerNode : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(pick_place.waitForServer(ros::Duration(60.0))) << "arm_planner/pick_place";
    ASSERT_TRUE(move.waitForServer(ros::Duration(10.0))) << "arm_planner/move_to";
  }
  shoring_msgs::PlanPickPlaceResult send(const shoring_msgs::PlanPickPlaceGoal& goal) {
    pick_place.sendGoal(goal);
    EXPECT_TRUE(pick_place.waitForResult(ros::Duration(60.0)));
    EXPECT_EQ(pick_place.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
    return *pick_place.getResult();
  }
  // Level 1 of the tower: two blocks along the robot's x, at y = +-0.25.
  static std::vector<shoring_msgs::CollisionBox> levelOne() {
    return {boxAt("l1_1", 0.90, 0.25, 0.05, M_PI / 2, 0.10, 0.60, 0.10),
            boxAt("l1_2", 0.90, -0.25, 0.05, M_PI / 2, 0.10, 0.60, 0.10)};
  }
  PickPlaceClient pick_place{"arm_planner/pick_place", true};
  MoveClient move{"arm_planner/move_to", true};
};

TEST_F(ArmPlannerNode, PlacesOntoATwoLevelTowerWithABlockHeld) {
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PLACE;
  goal.block_pose = poseAt(0.65, 0.0, 0.15, 0.0);
  goal.world_blocks = levelOne();
  goal.start_positions = kTransport;
  const auto result = send(goal);
  ASSERT_TRUE(result.success) << result.reason << ": " << result.message;
  EXPECT_EQ(result.reason, "");
  ASSERT_EQ(result.segment_names.size(), 3u);
  EXPECT_EQ(result.segment_names[1], "descend");
  EXPECT_EQ(result.segments.size(), 3u);
  EXPECT_DOUBLE_EQ(result.gripper_widths_m[1], 0.110);  // opened at the bottom
  ASSERT_FALSE(result.trajectory.points.empty());
  EXPECT_EQ(result.trajectory.joint_names[0], "arm_1_joint");
  EXPECT_GT(result.trajectory.points.back().time_from_start.toSec(), 1.0);
  EXPECT_GT(result.planning_time_s, 0.0);
}

TEST_F(ArmPlannerNode, RefusesAPlaceIntoAnObstacleWithTheReason) {
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PLACE;
  goal.block_pose = poseAt(0.65, 0.0, 0.15, 0.0);
  goal.world_blocks = levelOne();
  goal.obstacles = {boxAt("crate", 0.65, 0.25, 0.25, 0.0, 0.3, 0.2, 0.2)};
  goal.start_positions = kTransport;
  const auto result = send(goal);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.reason, "goal_in_collision") << result.message;
  EXPECT_NE(result.message.find("octree"), std::string::npos) << result.message;
  EXPECT_TRUE(result.trajectory.points.empty());
}

// A cloud of points on a 1 cm grid filling an axis-aligned box (centre, size), in base_link.
sensor_msgs::PointCloud2 boxCloud(double cx, double cy, double cz, double sx, double sy,
                                  double sz) {
  std::vector<std::array<float, 3>> points;
  for (double x = cx - sx / 2; x <= cx + sx / 2; x += 0.01) {
    for (double y = cy - sy / 2; y <= cy + sy / 2; y += 0.01) {
      for (double z = cz - sz / 2; z <= cz + sz / 2; z += 0.01) {
        points.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
      }
    }
  }
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "base_link";
  cloud.header.stamp = ros::Time::now();
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (const auto& p : points) {
    *x = p[0], *y = p[1], *z = p[2];
    ++x, ++y, ++z;
  }
  return cloud;
}

TEST_F(ArmPlannerNode, PointCloudObstaclesGoIntoTheOctree) {
  ros::NodeHandle nh;
  ros::Publisher cloud = nh.advertise<sensor_msgs::PointCloud2>("cloud", 1, true);
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PLACE;
  goal.block_pose = poseAt(0.65, 0.0, 0.05, 0.0);
  goal.start_positions = kTransport;
  cloud.publish(boxCloud(0.65, 0.2, 0.1, 0.1, 0.1, 0.2));  // where the block's end goes
  ros::Duration(1.0).sleep();
  auto result = send(goal);
  EXPECT_EQ(result.reason, "goal_in_collision") << result.message;
  EXPECT_NE(result.message.find("octree"), std::string::npos) << result.message;
  cloud.publish(boxCloud(1.5, 1.5, 0.1, 0.05, 0.05, 0.05));  // far away
  ros::Duration(1.0).sleep();
  result = send(goal);
  EXPECT_TRUE(result.success) << result.reason << ": " << result.message;
}

TEST_F(ArmPlannerNode, PicksABlockGivenAsATfFrameFromTheJointStates) {
  ros::NodeHandle nh;
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped frame;
  frame.header.stamp = ros::Time::now();
  frame.header.frame_id = "base_link";
  frame.child_frame_id = "block_a";
  frame.transform.translation.x = 0.8;
  frame.transform.translation.z = 0.05;
  frame.transform.rotation.w = 1.0;
  broadcaster.sendTransform(frame);
  // A driver publishes joint_states all the time; the planner takes the latest.
  ros::Publisher joints = nh.advertise<sensor_msgs::JointState>("joint_states", 1);
  const ros::WallTimer publisher = nh.createWallTimer(ros::WallDuration(0.05), [&](const auto&) {
    sensor_msgs::JointState state;
    state.header.stamp = ros::Time::now();
    state.name = {"arm_1_joint", "arm_2_joint", "arm_3_joint",
                  "arm_4_joint", "arm_5_joint", "arm_6_joint"};
    state.position = {0, 0, 0, 0, 0, 0};
    joints.publish(state);
  });
  ros::Duration(1.0).sleep();

  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PICK;
  goal.block_frame = "block_a";
  // The abstract state's blocks include the one to pick (given in its own frame).
  shoring_msgs::CollisionBox itself = boxAt("a", 0, 0, 0, 0, 0.1, 0.6, 0.1);
  itself.pose.header.frame_id = "block_a";
  goal.world_blocks = {itself};
  auto result = send(goal);
  ASSERT_TRUE(result.success) << result.reason << ": " << result.message;
  EXPECT_EQ(result.segment_names[2], "lift");
  // It started from the published joint state (home).
  for (double q : result.trajectory.points.front().positions) EXPECT_NEAR(q, 0.0, 1e-9);

  goal.block_frame = "no_such_block";
  goal.world_blocks.clear();
  result = send(goal);
  EXPECT_EQ(result.reason, "tf_lookup_failed") << result.message;
  EXPECT_NE(result.message.find("no_such_block"), std::string::npos);
}

TEST_F(ArmPlannerNode, UnreachableBlockIsNoIkSolution) {
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PICK;
  goal.block_pose = poseAt(1.6, 0.0, 0.05, 0.0);
  goal.start_positions = std::vector<double>(6, 0.0);
  const auto result = send(goal);
  EXPECT_EQ(result.reason, "no_ik_solution") << result.message;
  goal.start_positions = {0.0, 0.0};
  EXPECT_EQ(send(goal).reason, "invalid_input");
}

TEST_F(ArmPlannerNode, ExecutesEverySegmentOnTheControllerAndDrivesTheGripper) {
  ros::NodeHandle nh;
  Log log;
  FakeController controller(nh, log);
  FakeGripper gripper(nh, log);
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PICK;
  goal.block_pose = poseAt(0.8, 0.0, 0.05, 0.0);
  goal.start_positions = std::vector<double>(6, 0.0);
  goal.execute = true;
  const auto result = send(goal);
  ASSERT_TRUE(result.success) << result.reason << ": " << result.message;
  std::unique_lock<std::mutex> lock(log.mutex);
  // Pick: open, transfer, approach, grasp, lift.
  EXPECT_EQ(log.events, (std::vector<std::string>{"open", "motion", "motion", "grasp", "motion"}));
  ASSERT_EQ(log.received.size(), 3u);
  for (const auto& trajectory : log.received) {
    ASSERT_EQ(trajectory.joint_names.size(), 6u);
    EXPECT_EQ(trajectory.joint_names[5], "arm_6_joint");
    ASSERT_FALSE(trajectory.points.empty());
  }
  // The last segment ends where the whole plan ends.
  const auto& last = log.received.back().points.back().positions;
  const auto& planned = result.trajectory.points.back().positions;
  const std::vector<double> planned_end = planned;
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(last[i], planned[i], 1e-9);
  log.events.clear();
  lock.unlock();  // the controller records the next goals under this lock

  // The executed pick left the block in the gripper: a named move now carries it, and a box
  // where the block's end would hang at transport (clear of the arm) blocks the move.
  shoring_msgs::MoveArmToGoal move_goal;
  move_goal.name = "transport";
  move_goal.start_positions = planned_end;
  move_goal.obstacles = {boxAt("ledge", 0.5, 0.28, 0.65, 0.0, 0.05, 0.05, 0.05)};
  move.sendGoal(move_goal);
  ASSERT_TRUE(move.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(move.getResult()->reason, "goal_in_collision") << move.getResult()->message;
  EXPECT_NE(move.getResult()->message.find("held block"), std::string::npos)
      << move.getResult()->message;

  goal.operation = shoring_msgs::PlanPickPlaceGoal::PLACE;
  // Placing it (executed): transfer, descend, open, retreat; it empties the gripper, and then
  // the same move is free.
  const auto placed = send(goal);
  ASSERT_TRUE(placed.success) << placed.reason << ": " << placed.message;
  lock.lock();
  EXPECT_EQ(log.events, (std::vector<std::string>{"motion", "motion", "open", "motion"}));
  lock.unlock();
  move_goal.start_positions = placed.trajectory.points.back().positions;
  move.sendGoal(move_goal);
  ASSERT_TRUE(move.waitForResult(ros::Duration(30.0)));
  EXPECT_TRUE(move.getResult()->success) << move.getResult()->message;
}

TEST_F(ArmPlannerNode, AFailedGraspStopsThePickAtTheBlock) {
  ros::NodeHandle nh;
  Log log;
  FakeController controller(nh, log);
  FakeGripper gripper(nh, log);
  gripper.part = false;
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PICK;
  goal.block_pose = poseAt(0.8, 0.0, 0.05, 0.0);
  goal.start_positions = std::vector<double>(6, 0.0);
  goal.execute = true;
  const auto result = send(goal);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.reason, "grasp_failed") << result.message;
  EXPECT_NE(result.message.find("no part"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("test_gripper/grasp"), std::string::npos) << result.message;
  std::lock_guard<std::mutex> lock(log.mutex);
  // No lift: the arm stays at the block.
  EXPECT_EQ(log.events, (std::vector<std::string>{"open", "motion", "motion", "grasp"}));
}

TEST_F(ArmPlannerNode, AMissingGripperServiceIsNamedBeforeTheArmMoves) {
  ros::NodeHandle nh;
  Log log;
  FakeController controller(nh, log);
  shoring_msgs::PlanPickPlaceGoal goal;
  goal.operation = shoring_msgs::PlanPickPlaceGoal::PICK;
  goal.block_pose = poseAt(0.8, 0.0, 0.05, 0.0);
  goal.start_positions = std::vector<double>(6, 0.0);
  goal.execute = true;
  const auto result = send(goal);
  EXPECT_EQ(result.reason, "gripper_unavailable") << result.message;
  EXPECT_NE(result.message.find("/test_gripper/open"), std::string::npos) << result.message;
  std::lock_guard<std::mutex> lock(log.mutex);
  EXPECT_TRUE(log.events.empty());
}

TEST_F(ArmPlannerNode, MovesToANamedConfiguration) {
  shoring_msgs::MoveArmToGoal goal;
  goal.name = "transport";
  goal.start_positions = std::vector<double>(6, 0.0);
  move.sendGoal(goal);
  ASSERT_TRUE(move.waitForResult(ros::Duration(30.0)));
  auto result = *move.getResult();
  ASSERT_TRUE(result.success) << result.reason << ": " << result.message;
  EXPECT_NEAR(result.trajectory.points.back().positions[2], 2.0, 1e-9);
  goal.name = "dance";
  move.sendGoal(goal);
  ASSERT_TRUE(move.waitForResult(ros::Duration(30.0)));
  result = *move.getResult();
  EXPECT_EQ(result.reason, "invalid_input");
  EXPECT_NE(result.message.find("home"), std::string::npos) << result.message;
}

TEST(CheckConfiguration, AnswersWithTheGivenHeldBlockAndNamesTheContact) {
  // A ledge where the held block's end hangs at transport, clear of the arm itself (the
  // library test's ANamedMoveCarriesTheHeldBlock): in the way only when a block is held.
  ros::NodeHandle nh;
  ros::ServiceClient check =
      nh.serviceClient<shoring_msgs::CheckArmConfiguration>("arm_planner/check_configuration");
  ASSERT_TRUE(check.waitForExistence(ros::Duration(60.0))) << check.getService();
  shoring_msgs::CheckArmConfiguration call;
  call.request.positions = kTransport;
  call.request.obstacles = {boxAt("ledge", 0.5, 0.28, 0.65, 0.0, 0.05, 0.05, 0.05)};
  ASSERT_TRUE(check.call(call));
  EXPECT_TRUE(call.response.collision_free) << call.response.message;
  EXPECT_EQ(call.response.reason, "");
  call.request.holding = true;  // the default block size
  ASSERT_TRUE(check.call(call));
  EXPECT_FALSE(call.response.collision_free);
  EXPECT_EQ(call.response.reason, "start_in_collision");
  // An obstacle is octree cells; the same box as a world block (an exact box) is named.
  EXPECT_NE(call.response.message.find("held block with the octree"), std::string::npos)
      << call.response.message;
  call.request.world_blocks = call.request.obstacles;
  call.request.obstacles.clear();
  ASSERT_TRUE(check.call(call));
  EXPECT_EQ(call.response.reason, "start_in_collision");
  EXPECT_NE(call.response.message.find("held block with ledge"), std::string::npos)
      << call.response.message;
  // A box in a frame tf2 does not know.
  call.request.world_blocks[0].pose.header.frame_id = "no_such_frame";
  ASSERT_TRUE(check.call(call));
  EXPECT_EQ(call.response.reason, "tf_lookup_failed") << call.response.message;
  call.request.world_blocks.clear();
  call.request.positions.pop_back();
  ASSERT_TRUE(check.call(call));
  EXPECT_EQ(call.response.reason, "invalid_input");
  EXPECT_NE(call.response.message.find("six values"), std::string::npos) << call.response.message;
}

// The node's parameter readers on a real parameter server: every number finite and in range,
// every error naming the parameter.
std::string parameterError(const std::function<void()>& read) {
  try {
    read();
  } catch (const shoring_arm::InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Parameters, AreCheckedAndNamed) {
  namespace p = shoring_arm::ros_parameters;
  ros::NodeHandle nh("~checked");
  EXPECT_DOUBLE_EQ(p::number(nh, "unset_s", 1.5, 0.0, 2.0), 1.5);
  nh.setParam("timeout_s", 3.0);
  EXPECT_DOUBLE_EQ(p::number(nh, "timeout_s", 1.0, 0.0, 5.0), 3.0);
  EXPECT_NE(parameterError([&] {
              p::number(nh, "timeout_s", 1.0, 0.0, 2.0);
            }).find("checked/timeout_s is 3: give a finite number in [0, 2]"),
            std::string::npos);
  nh.setParam("nan_s", std::numeric_limits<double>::quiet_NaN());
  EXPECT_NE(
      parameterError([&] { p::number(nh, "nan_s", 1.0, 0.0, 2.0); }).find("checked/nan_s is nan"),
      std::string::npos);
  nh.setParam("word_s", std::string("soon"));
  EXPECT_NE(parameterError([&] {
              p::number(nh, "word_s", 1.0, 0.0, 2.0);
            }).find("checked/word_s must be a number"),
            std::string::npos);
  nh.setParam("empty", std::string(""));
  EXPECT_NE(parameterError([&] { p::text(nh, "empty", "x"); }).find("~empty is empty"),
            std::string::npos);

  std::string urdf;
  ASSERT_TRUE(ros::NodeHandle().getParam("robot_description", urdf));
  const auto model = shoring_arm::RobotModel::fromUrdfString(urdf, "base_link", "gripper_tcp");
  nh.setParam("named_configurations/up", std::vector<double>{0, 0, 0, 0, 0, 0.5});
  EXPECT_DOUBLE_EQ(p::namedConfigurations(nh, *model).at("up")[5], 0.5);
  nh.setParam("named_configurations/short", std::vector<double>{0, 0, 0});
  EXPECT_NE(parameterError([&] {
              p::namedConfigurations(nh, *model);
            }).find("~named_configurations/short needs six joint positions"),
            std::string::npos);
  nh.deleteParam("named_configurations/short");
  nh.setParam("named_configurations/folded", std::vector<double>{0, 0, 3.0, 0, 0, 0});
  EXPECT_NE(parameterError([&] {
              p::namedConfigurations(nh, *model);
            }).find("~named_configurations/folded is outside the joint limits"),
            std::string::npos);
  nh.deleteParam("named_configurations");
  // Without the parameter: the package's YAML, put on the server.
  EXPECT_EQ(p::namedConfigurations(nh, *model).count("transport"), 1u);
  std::vector<double> transport;
  EXPECT_TRUE(nh.getParam("named_configurations/transport", transport));
  EXPECT_EQ(transport.size(), 6u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rostest_arm_planner");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
