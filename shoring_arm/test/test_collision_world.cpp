// Self-collision and environment collision on known configurations; octree; held block;
// isValid from several threads.
#include <future>
#include <random>

#include "test_support.h"

namespace shoring_arm::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool mentions(const std::string& text, const std::string& word) {
  return text.find(word) != std::string::npos;
}

TEST(CollisionWorld, NamedConfigurationsAreFree) {
  const CollisionWorld& world = *robot().robot_world;
  EXPECT_TRUE(world.isValid(home())) << world.firstContact(home());
  EXPECT_TRUE(world.isValid(transport())) << world.firstContact(transport());
}

TEST(CollisionWorld, AllowedCollisionMatrixHoldsAdjacentAndFixedLinks) {
  const RobotModel& model = *robot().model;
  const auto& acm = robot().robot_world->acm();
  const auto idx = [&](const char* name) { return model.linkIndex(name); };
  EXPECT_TRUE(acm.allowed(idx("arm_2_link"), idx("arm_3_link")));
  EXPECT_TRUE(acm.allowed(idx("arm_6_link"), idx("gripper_base_link")));  // via a fixed joint
  EXPECT_TRUE(acm.allowed(idx("forbot_body"), idx("wheel_front_left")));  // both on the base
  EXPECT_TRUE(acm.allowed(idx("gripper_finger_left"), AllowedCollisionMatrix::kAttached));
  EXPECT_FALSE(acm.allowed(idx("arm_2_link"), idx("arm_4_link")));
  EXPECT_FALSE(acm.allowed(idx("gripper_base_link"), idx("forbot_body")));
  EXPECT_FALSE(acm.allowed(idx("arm_4_link"), AllowedCollisionMatrix::kAttached));
}

TEST(CollisionWorld, FoldedElbowCollidesWithTheUpperArm) {
  const CollisionWorld& world = *robot().robot_world;
  const JointValues folded{0.0, 0.0, 2.69, 0.0, 0.0, 0.0};
  const std::string contact = world.firstContact(folded);
  EXPECT_FALSE(world.isValid(folded));
  EXPECT_TRUE(mentions(contact, "arm_2_link")) << contact;
}

TEST(CollisionWorld, ArmBentBackwardsHitsTheBase) {
  const CollisionWorld& world = *robot().robot_world;
  const JointValues backwards{kPi - 0.2, 2.5, 0.0, 0.0, 0.0, 0.0};
  const std::string contact = world.firstContact(backwards);
  EXPECT_TRUE(mentions(contact, "forbot_body")) << contact;
  // Only a little less bent, the same arm is free.
  EXPECT_TRUE(world.isValid({kPi - 0.2, 1.2, 0.0, 0.0, 0.0, 0.0}));
}

TEST(CollisionWorld, ExactBoxBlocksTheArmUntilRemoved) {
  CollisionWorld world = *robot().robot_world;
  const JointValues forward{0.0, kPi / 2, 0.0, 0.0, 0.0, 0.0};  // arm horizontal at z 0.565
  ASSERT_TRUE(world.isValid(forward));
  world.addBox(box("obstacle", {0.8, 0.0, 0.565}, {0.1, 0.1, 0.1}));
  const std::string contact = world.firstContact(forward);
  EXPECT_TRUE(mentions(contact, "obstacle")) << contact;
  EXPECT_TRUE(world.removeObject("obstacle"));
  EXPECT_TRUE(world.isValid(forward));
  EXPECT_FALSE(world.removeObject("obstacle"));
}

TEST(CollisionWorld, OctreeObstacleCollides) {
  CollisionWorld world = *robot().robot_world;
  const JointValues forward{0.0, kPi / 2, 0.0, 0.0, 0.0, 0.0};
  world.setOctree(makeOctree({box("pole", {0.8, 0.0, 0.565}, {0.1, 0.1, 0.1})}, {}, 0.02));
  EXPECT_TRUE(mentions(world.firstContact(forward), "octree")) << world.firstContact(forward);
  // Turned away from the pole, the arm is free.
  EXPECT_TRUE(world.isValid({kPi / 2, kPi / 2, 0.0, 0.0, 0.0, 0.0}));
}

TEST(CollisionWorld, PointCloudCellsCollide) {
  CollisionWorld world = *robot().robot_world;
  const JointValues forward{0.0, kPi / 2, 0.0, 0.0, 0.0, 0.0};
  std::vector<Eigen::Vector3d> points{{1.0, 0.0, 0.565}, {1.0, 0.01, 0.57}};
  world.setOctree(makeOctree({}, points, 0.02));
  EXPECT_FALSE(world.isValid(forward));
  world.setOctree(nullptr);
  EXPECT_TRUE(world.isValid(forward));
}

TEST(CollisionWorld, HeldBlockCollidesWithTheTower) {
  const Arm& arm = robot();
  PickPlacePlanner planner(arm.kinematics, PickPlaceOptions());
  CollisionWorld world = *arm.robot_world;
  world.addBox(planner.clearedBox(block("tower_l1", 0.65, 0.0, 0.05)));
  Box held = planner.clearedBox(block("held", 0, 0, 0));
  held.pose = planner.nominalGraspInTool();
  world.attachBox(held);
  world.setGripperOpening(0.10);
  // The held block half inside the level-1 block: collision; resting on it: free.
  JointValues inside, resting;
  ASSERT_TRUE(arm.kinematics->nearest(planner.graspPoses(at(0.65, 0, 0.10))[1], home(), inside));
  ASSERT_TRUE(arm.kinematics->nearest(planner.graspPoses(at(0.65, 0, 0.15))[1], home(), resting));
  EXPECT_EQ(world.firstContact(inside), "held block with tower_l1");
  EXPECT_TRUE(world.isValid(resting)) << world.firstContact(resting);
  world.detach();
  world.setGripperOpening(0.11);
  EXPECT_TRUE(world.isValid(inside)) << "without the block the gripper is above the tower";
}

TEST(CollisionWorld, RobotPointsAreRemovedFromACloud) {
  const RobotModel& model = *robot().model;
  const JointValues forward{0.0, kPi / 2, 0.0, 0.0, 0.0, 0.0};  // arm horizontal at z 0.565
  const std::vector<Eigen::Vector3d> points{
      {0.30, 0.0, 0.20},   // inside the base body
      {0.80, 0.0, 0.60},   // on the forearm's top (radius 0.04, within 3 cm padding)
      {0.80, 0.0, 0.70},   // 0.135 m above the forearm axis: not on the robot
      {1.50, 0.5, 0.30}};  // far away
  const auto kept = removeRobotPoints(model, forward, 0.11, points, 0.03);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], points[2]);
  EXPECT_EQ(kept[1], points[3]);
  // Folded straight up, the arm no longer covers the forearm point.
  EXPECT_EQ(removeRobotPoints(model, home(), 0.11, points, 0.03).size(), 3u);
}

TEST(CollisionWorld, MalformedBoxIsRejected) {
  CollisionWorld world = *robot().robot_world;
  EXPECT_THROW(world.addBox(box("flat", {1, 0, 0}, {0.1, 0.0, 0.1})), InputError);
  EXPECT_THROW(makeOctree({}, {}, 0.0), InputError);
}

TEST(CollisionWorld, IsValidIsThreadSafe) {
  CollisionWorld world = *robot().robot_world;
  world.setOctree(makeOctree({box("pole", {0.8, 0.0, 0.6}, {0.1, 0.1, 1.2})}, {}, 0.02));
  world.addBox(block("tower_l1", 0.65, 0.0, 0.05));
  std::vector<JointValues> samples;
  std::mt19937 rng(3);
  const auto& limits = robot().model->limits();
  for (int s = 0; s < 400; ++s) {
    JointValues q;
    for (int i = 0; i < kArmDof; ++i) {
      q[i] = std::uniform_real_distribution<double>(limits[i].lower_rad, limits[i].upper_rad)(rng);
    }
    samples.push_back(q);
  }
  std::vector<bool> expected;
  for (const auto& q : samples) expected.push_back(world.isValid(q));
  const int valid = std::count(expected.begin(), expected.end(), true);
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 400);
  std::vector<std::future<std::vector<bool>>> workers;
  for (int t = 0; t < 4; ++t) {
    workers.push_back(std::async(std::launch::async, [&] {
      std::vector<bool> out;
      for (const auto& q : samples) out.push_back(world.isValid(q));
      return out;
    }));
  }
  for (auto& worker : workers) EXPECT_EQ(worker.get(), expected);
}

}  // namespace
}  // namespace shoring_arm::test
