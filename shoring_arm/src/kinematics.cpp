#include "shoring_arm/kinematics.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace shoring_arm {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPositionTolerance_m = 1e-6;
constexpr double kRotationTolerance = 1e-6;
constexpr double kWristSingularity = 1e-9;

double wrapToPi(double angle) { return std::remainder(angle, 2.0 * kPi); }

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

// The variant of `angle` (+- 2 pi) within [lower, upper] nearest to `seed`; false if none.
bool fitLimits(double angle, double seed, const JointLimit& limit, double& out) {
  bool found = false;
  double best = 0.0;
  for (int k = -1; k <= 1; ++k) {
    const double candidate = angle + 2.0 * kPi * k;
    if (candidate < limit.lower_rad - 1e-12 || candidate > limit.upper_rad + 1e-12) continue;
    if (!found || std::abs(candidate - seed) < std::abs(best - seed)) best = candidate;
    found = true;
  }
  if (found) out = std::clamp(best, limit.lower_rad, limit.upper_rad);
  return found;
}

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() < kPositionTolerance_m &&
         (a.linear() - b.linear()).norm() < kRotationTolerance;
}

}  // namespace

ArmKinematics::ArmKinematics(std::shared_ptr<const RobotModel> model) : model_(std::move(model)) {
  const RobotModel& robot = *model_;
  // Frames at zero configuration: the links carrying joints 1 (foot side), 2, 3, 5 and the tool.
  JointValues zero{};
  std::array<int, kArmDof> joint_link{};
  joint_link.fill(-1);
  for (size_t i = 0; i < robot.links().size(); ++i) {
    if (robot.links()[i].arm_joint >= 0) joint_link[robot.links()[i].arm_joint] = i;
  }
  const Eigen::Isometry3d foot = robot.linkPose(zero, robot.links()[joint_link[0]].parent);
  auto inFoot = [&](int link) { return foot.inverse() * robot.linkPose(zero, link); };
  const Eigen::Vector3d shoulder = inFoot(joint_link[1]).translation();
  const Eigen::Vector3d elbow = inFoot(joint_link[2]).translation();
  const Eigen::Vector3d wrist = inFoot(joint_link[4]).translation();
  const Eigen::Isometry3d tool = inFoot(robot.tipIndex());

  geometry_.base_to_arm = foot;
  geometry_.shoulder_height_m = shoulder.z();
  geometry_.upper_arm_m = (elbow - shoulder).norm();
  geometry_.forearm_m = (wrist - elbow).norm();
  geometry_.tool_rotation_at_zero = tool.linear();
  geometry_.wrist_to_tool_m = tool.linear().transpose() * (tool.translation() - wrist);

  // Round trips over random configurations: the closed form must match the URDF's kinematics.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    JointValues q;
    for (int i = 0; i < kArmDof; ++i) {
      std::uniform_real_distribution<double> dist(robot.limits()[i].lower_rad,
                                                  robot.limits()[i].upper_rad);
      q[i] = dist(rng);
    }
    const auto solutions = inverse(forward(q), q);
    if (solutions.empty() || jointDistance(solutions.front(), q) > 1e-5) {
      throw InputError(
          "the arm of the URDF is not a yaw / pitch / pitch / spherical-wrist arm whose joints "
          "meet the analytic inverse kinematics (round trip failed)");
    }
  }
}

std::vector<JointValues> ArmKinematics::inverse(const Eigen::Isometry3d& tool_pose,
                                                const JointValues& seed) const {
  std::vector<JointValues> solutions;
  const auto& limits = model_->limits();
  const ArmGeometry& g = geometry_;
  const Eigen::Isometry3d target = g.base_to_arm.inverse() * tool_pose;
  // Tool rotation as the product Rz(q1) Ry(q2 + q3) Rz(q4) Ry(q5) Rz(q6) of the arm's joints.
  const Eigen::Matrix3d rotation = target.linear() * g.tool_rotation_at_zero.transpose();
  const Eigen::Vector3d wrist = target.translation() - target.linear() * g.wrist_to_tool_m;
  const double wx = wrist.x(), wy = wrist.y(), h = wrist.z() - g.shoulder_height_m;
  const double a2 = g.upper_arm_m, d4 = g.forearm_m;

  const double radial = std::hypot(wx, wy);
  const double base_yaw = radial < 1e-12 ? seed[0] : std::atan2(wy, wx);
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double q1_raw = base_yaw + (shoulder ? kPi : 0.0);
    const double r = shoulder ? -radial : radial;
    double q1;
    if (!fitLimits(wrapToPi(q1_raw), seed[0], limits[0], q1)) continue;
    const double cos_q3 = (r * r + h * h - a2 * a2 - d4 * d4) / (2.0 * a2 * d4);
    if (cos_q3 > 1.0 + 1e-9 || cos_q3 < -1.0 - 1e-9) continue;
    const double q3_abs = std::acos(std::clamp(cos_q3, -1.0, 1.0));
    for (int elbow = 0; elbow < 2; ++elbow) {
      if (elbow == 1 && q3_abs < 1e-12) break;
      const double q3_raw = elbow ? -q3_abs : q3_abs;
      const double q2_raw =
          std::atan2(r, h) - std::atan2(d4 * std::sin(q3_raw), a2 + d4 * std::cos(q3_raw));
      double q2, q3;
      if (!fitLimits(wrapToPi(q2_raw), seed[1], limits[1], q2)) continue;
      if (!fitLimits(wrapToPi(q3_raw), seed[2], limits[2], q3)) continue;
      const Eigen::Matrix3d wrist_rotation = (rotZ(q1) * rotY(q2 + q3)).transpose() * rotation;
      const double sin_q5 = std::hypot(wrist_rotation(0, 2), wrist_rotation(1, 2));
      // Wrist angles (q4, q5, q6): both signs of q5, or at the singularity q5 = 0 (only
      // q4 + q6 counts) q4 kept at the seed, or q6 kept at the seed, or the sum split evenly.
      std::vector<std::array<double, 3>> wrists;
      if (sin_q5 < kWristSingularity) {
        const double sum = std::atan2(wrist_rotation(1, 0), wrist_rotation(0, 0));
        wrists = {{seed[3], 0.0, sum - seed[3]},
                  {sum - seed[5], 0.0, seed[5]},
                  {0.5 * sum, 0.0, 0.5 * sum}};
      } else {
        const double q5 = std::atan2(sin_q5, wrist_rotation(2, 2));
        const double q4 = std::atan2(wrist_rotation(1, 2), wrist_rotation(0, 2));
        const double q6 = std::atan2(wrist_rotation(2, 1), -wrist_rotation(2, 0));
        wrists = {{q4, q5, q6}, {q4 + kPi, -q5, q6 + kPi}};
      }
      for (const auto& [q4_raw, q5_raw, q6_raw] : wrists) {
        JointValues q{q1, q2, q3, 0.0, 0.0, 0.0};
        if (!fitLimits(wrapToPi(q4_raw), seed[3], limits[3], q[3])) continue;
        if (!fitLimits(wrapToPi(q5_raw), seed[4], limits[4], q[4])) continue;
        if (!fitLimits(wrapToPi(q6_raw), seed[5], limits[5], q[5])) continue;
        if (!samePose(forward(q), tool_pose)) continue;  // guards the closed form with KDL
        const bool duplicate = std::any_of(solutions.begin(), solutions.end(), [&](const auto& s) {
          return jointDistance(s, q) < 1e-6;
        });
        if (!duplicate) solutions.push_back(q);
      }
    }
  }
  std::sort(solutions.begin(), solutions.end(), [&](const JointValues& a, const JointValues& b) {
    return jointDistance(a, seed) < jointDistance(b, seed);
  });
  return solutions;
}

bool ArmKinematics::nearest(const Eigen::Isometry3d& tool_pose, const JointValues& seed,
                            JointValues& solution) const {
  const auto solutions = inverse(tool_pose, seed);
  if (solutions.empty()) return false;
  solution = solutions.front();
  return true;
}

}  // namespace shoring_arm
