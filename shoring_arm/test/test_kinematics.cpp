// Forward kinematics against hand-computed poses, IK round trips, bad URDFs.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "test_support.h"

namespace shoring_arm::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Foot at (0.30, 0, 0.36); shoulder 0.205 above it; upper arm 0.350; forearm 0.305; wrist
// centre to TCP 0.232.
constexpr double kFootX = 0.30, kShoulderZ = 0.36 + 0.205, kUpper = 0.350, kFore = 0.305,
                 kTool = 0.232;

void expectPose(const Eigen::Isometry3d& pose, const Eigen::Vector3d& position,
                const Eigen::Vector3d& tool_z) {
  EXPECT_NEAR((pose.translation() - position).norm(), 0.0, 1e-9) << pose.translation().transpose();
  EXPECT_NEAR((pose.linear().col(2) - tool_z).norm(), 0.0, 1e-9) << pose.linear();
}

TEST(ForwardKinematics, ZeroPointsStraightUp) {
  const Eigen::Isometry3d tool = robot().kinematics->forward(home());
  expectPose(tool, {kFootX, 0.0, kShoulderZ + kUpper + kFore + kTool}, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR((tool.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
}

TEST(ForwardKinematics, ShoulderAtRightAngleReachesForward) {
  const Eigen::Isometry3d tool = robot().kinematics->forward({0, kPi / 2, 0, 0, 0, 0});
  expectPose(tool, {kFootX + kUpper + kFore + kTool, 0.0, kShoulderZ}, Eigen::Vector3d::UnitX());
}

TEST(ForwardKinematics, BaseYawTurnsTheArmToTheLeft) {
  const Eigen::Isometry3d tool = robot().kinematics->forward({kPi / 2, kPi / 2, 0, 0, 0, 0});
  expectPose(tool, {kFootX, kUpper + kFore + kTool, kShoulderZ}, Eigen::Vector3d::UnitY());
}

TEST(ForwardKinematics, ElbowAndWristBends) {
  // Upper arm up, forearm forward, wrist bent down: the tool points at the floor.
  const Eigen::Isometry3d tool = robot().kinematics->forward({0, 0, kPi / 2, 0, kPi / 2, 0});
  expectPose(tool, {kFootX + kFore, 0.0, kShoulderZ + kUpper - kTool}, -Eigen::Vector3d::UnitZ());
  // The forearm roll (joint 4) turns the bent wrist to the side.
  const Eigen::Isometry3d rolled =
      robot().kinematics->forward({0, 0, kPi / 2, kPi / 2, kPi / 2, 0});
  expectPose(rolled, {kFootX + kFore, kTool, kShoulderZ + kUpper}, Eigen::Vector3d::UnitY());
}

TEST(ForwardKinematics, AgreesWithKdlsChainSolver) {
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(robotUrdf(), tree));
  KDL::Chain arm, finger;
  ASSERT_TRUE(tree.getChain("base_link", "gripper_tcp", arm));
  ASSERT_TRUE(tree.getChain("base_link", "gripper_finger_right", finger));
  KDL::ChainFkSolverPos_recursive arm_solver(arm), finger_solver(finger);
  const RobotModel& model = *robot().model;
  std::mt19937 rng(5);
  std::vector<Eigen::Isometry3d> poses;
  for (int trial = 0; trial < 100; ++trial) {
    JointValues q;
    KDL::JntArray arm_q(6), finger_q(7);
    for (int i = 0; i < kArmDof; ++i) {
      q[i] = std::uniform_real_distribution<double>(-2.6, 2.6)(rng);
      arm_q(i) = finger_q(i) = q[i];
    }
    const double opening_m = 0.08;
    finger_q(6) = opening_m / 2;
    KDL::Frame tool, right;
    ASSERT_GE(arm_solver.JntToCart(arm_q, tool), 0);
    ASSERT_GE(finger_solver.JntToCart(finger_q, right), 0);
    model.linkPoses(q, opening_m, poses);
    const Eigen::Isometry3d& mine = poses[model.linkIndex("gripper_finger_right")];
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(model.toolPose(q).translation()[r], tool.p[r], 1e-9);
      EXPECT_NEAR(mine.translation()[r], right.p[r], 1e-9);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mine.linear()(r, c), right.M(r, c), 1e-9);
    }
  }
}

TEST(InverseKinematics, RoundTripsOverRandomConfigurations) {
  const auto& kinematics = *robot().kinematics;
  const auto& limits = robot().model->limits();
  std::mt19937 rng(42);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    JointValues q;
    for (int i = 0; i < kArmDof; ++i) {
      q[i] = std::uniform_real_distribution<double>(limits[i].lower_rad, limits[i].upper_rad)(rng);
    }
    if (std::abs(std::sin(q[4])) < 1e-3) continue;  // wrist singularity: q4 + q6 only
    const Eigen::Isometry3d pose = kinematics.forward(q);
    const auto solutions = kinematics.inverse(pose, q);
    ASSERT_FALSE(solutions.empty()) << "trial " << trial;
    EXPECT_LT(jointDistance(solutions.front(), q), 1e-6) << "the seed itself comes first";
    for (size_t k = 0; k < solutions.size(); ++k) {
      EXPECT_TRUE(robot().model->withinLimits(solutions[k]));
      const Eigen::Isometry3d back = kinematics.forward(solutions[k]);
      EXPECT_LT((back.translation() - pose.translation()).norm(), 1e-6);
      EXPECT_LT((back.linear() - pose.linear()).norm(), 1e-6);
      if (k > 0) {
        EXPECT_LE(jointDistance(solutions[k - 1], q), jointDistance(solutions[k], q) + 1e-12);
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 450);
}

TEST(InverseKinematics, FindsSeveralSolutionsAndSortsThemBySeed) {
  const auto& kinematics = *robot().kinematics;
  const JointValues q{0.3, 0.6, 1.0, 0.4, 0.8, -0.2};
  const auto from_q = kinematics.inverse(kinematics.forward(q), q);
  ASSERT_GE(from_q.size(), 4u);  // elbow up/down and both wrist flips at least
  const JointValues other = from_q.back();
  const auto from_other = kinematics.inverse(kinematics.forward(q), other);
  ASSERT_EQ(from_other.size(), from_q.size());
  EXPECT_LT(jointDistance(from_other.front(), other), 1e-6);
}

TEST(InverseKinematics, OutOfReachHasNoSolution) {
  EXPECT_TRUE(robot().kinematics->inverse(at(2.0, 0.0, 0.5), home()).empty());
  Eigen::Isometry3d down = at(1.15, 0.0, 0.05);
  down.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(robot().kinematics->inverse(down, home()).empty());
}

TEST(RobotModel, RejectsMalformedUrdfWithAReason) {
  EXPECT_THROW(RobotModel::fromUrdfString("<robot name='x'><link"), InputError);
  try {
    std::string urdf = robotUrdf();
    urdf.replace(urdf.find("<link name=\"gripper_tcp\"/>"), 26, "<link name=\"tcp\"/>");
    const auto pos = urdf.find("<child link=\"gripper_tcp\"/>");
    urdf.replace(pos, 27, "<child link=\"tcp\"/>");
    RobotModel::fromUrdfString(urdf);
    FAIL() << "a URDF without gripper_tcp was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("gripper_tcp"), std::string::npos) << error.what();
  }
}

TEST(RobotModel, ReadsTheLimitsOfTheUrdf) {
  const auto& limits = robot().model->limits();
  EXPECT_DOUBLE_EQ(limits[0].upper_rad, 2.95);
  EXPECT_DOUBLE_EQ(limits[2].lower_rad, -2.69);
  EXPECT_DOUBLE_EQ(limits[5].velocity_rad_s, 1.26);
  EXPECT_DOUBLE_EQ(limits[3].acceleration_rad_s2, 1.5);
  EXPECT_NEAR(robot().model->maxGripperOpeningM(), 0.110, 1e-12);
  EXPECT_EQ(robot().model->jointNames()[0], "arm_1_joint");
  EXPECT_FALSE(robot().model->withinLimits({0, 0, 2.8, 0, 0, 0}));
}

TEST(ArmKinematics, RejectsAnArmWithoutASphericalWrist) {
  std::string urdf = robotUrdf();
  const std::string wrist = "<origin xyz=\"0 0 0.305\" rpy=\"-1.5707963267948966 0 0\"/>";
  const auto pos = urdf.find(wrist);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, wrist.size(), "<origin xyz=\"0 0.04 0.305\" rpy=\"-1.5707963267948966 0 0\"/>");
  auto model = RobotModel::fromUrdfString(urdf);
  EXPECT_THROW(ArmKinematics kinematics(model), InputError);
}

}  // namespace
}  // namespace shoring_arm::test
