// Building the collision world of a scene.
#include <cstdio>
#include <fstream>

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

TEST(Scene, NamedConfigurationsComeFromTheNodesYaml) {
  EXPECT_EQ(named().count("home"), 1u);
  EXPECT_EQ(named().count("transport"), 1u);
  for (double q : home()) EXPECT_EQ(q, 0.0);  // home: the arm straight up
  EXPECT_DOUBLE_EQ(transport()[2], 2.0);
}

// A YAML file with the given text, removed at the end of the test.
struct TempYaml {
  std::string path;
  explicit TempYaml(const std::string& text) : path(testing::TempDir() + "named_test.yaml") {
    std::ofstream(path) << text;
  }
  ~TempYaml() { std::remove(path.c_str()); }
};

std::string readError(const std::string& text) {
  TempYaml file(text);
  try {
    readNamedConfigurationsFile(file.path, *robot().model);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Scene, MalformedNamedConfigurationsNameTheFileAndKey) {
  EXPECT_NE(readError("planner: RRT\n").find("named_configurations"), std::string::npos);
  const std::string short_list = readError("named_configurations:\n  up: [0, 0, 0]\n");
  EXPECT_NE(short_list.find("named_test.yaml:2: named_configurations/up needs six"),
            std::string::npos)
      << short_list;
  const std::string not_number = readError("named_configurations:\n  up: [0, 0, zero, 0, 0, 0]\n");
  EXPECT_NE(not_number.find("'zero' is not a number"), std::string::npos) << not_number;
  const std::string nan = readError("named_configurations:\n  up: [0, 0, .nan, 0, 0, 0]\n");
  EXPECT_NE(nan.find("up[2] is not a finite number"), std::string::npos) << nan;
  const std::string limits = readError("named_configurations:\n  up: [0, 0, 3.0, 0, 0, 0]\n");
  EXPECT_NE(limits.find("outside the joint limits"), std::string::npos) << limits;
  EXPECT_NE(readError("named_configurations: [").find("cannot read"), std::string::npos);
  TempYaml good("named_configurations:\n  up: [0, 0, 0, 0, 0, 0.5]\n");
  EXPECT_DOUBLE_EQ(readNamedConfigurationsFile(good.path, *robot().model).at("up")[5], 0.5);
}

}  // namespace
}  // namespace shoring_arm::test
