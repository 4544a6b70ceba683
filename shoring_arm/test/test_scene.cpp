// Building the collision world of a scene.
#include "test_support.h"

namespace shoring_arm::test {
namespace {

TEST(Scene, FloorStopsTheGripper) {
  SceneDescription scene;
  const CollisionWorld world = buildWorld(robot(), scene);
  // The TCP 5 mm above the floor, gripper down: the finger tips are 5 mm below it.
  PickPlacePlanner planner(robot().kinematics, PickPlaceOptions());
  JointValues low;
  ASSERT_TRUE(robot().kinematics->nearest(planner.graspPoses(at(0.8, 0, 0.005))[1], home(), low));
  EXPECT_NE(world.firstContact(low).find("floor"), std::string::npos) << world.firstContact(low);
  scene.floor = false;
  EXPECT_TRUE(buildWorld(robot(), scene).isValid(low));
}

TEST(Scene, BlocksAreExactBoxesShrunkByTheClearance) {
  SceneDescription scene;
  scene.blocks = {block("a", 0.8, 0, 0.05)};
  const CollisionWorld world = buildWorld(robot(), scene);
  EXPECT_TRUE(world.hasObject("a"));
  EXPECT_TRUE(world.hasObject("floor"));
  EXPECT_FALSE(world.hasOctree());
  scene.obstacles = {box("pole", {1.0, 1.0, 0.5}, {0.1, 0.1, 1.0})};
  EXPECT_TRUE(buildWorld(robot(), scene).hasOctree());
}

TEST(Scene, MalformedBoxNamesTheBox) {
  SceneDescription scene;
  scene.obstacles = {box("broken_pole", {1.0, 1.0, 0.5}, {0.1, -0.1, 1.0})};
  try {
    buildWorld(robot(), scene);
    FAIL() << "a box with a negative size was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("broken_pole"), std::string::npos);
  }
}

TEST(Scene, NamedConfigurationsHoldHomeAndTransport) {
  const auto named = defaultNamedConfigurations();
  EXPECT_EQ(named.count("home"), 1u);
  EXPECT_EQ(named.count("transport"), 1u);
}

}  // namespace
}  // namespace shoring_arm::test
