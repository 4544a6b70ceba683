// The plan_query command line: exit codes, JSON, messages.
#include <sstream>

#include "shoring_arm/plan_query.h"
#include "test_support.h"

namespace shoring_arm::test {
namespace {

struct QueryRun {
  int code;
  std::string out, err;
};

QueryRun run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = planQueryMain(args, SHORING_URDF, SHORING_ARM_CONFIG, out, err);
  return {code, out.str(), err.str()};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PlanQuery, PlansAPickAsJson) {
  const QueryRun r = run({"--pick", "0.8", "0", "0.05", "0", "--json"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "\"success\": true")) << r.out;
  EXPECT_TRUE(has(r.out, "\"reason\": \"\"")) << r.out;
  EXPECT_TRUE(has(r.out, "\"seconds\": ")) << r.out;
  EXPECT_TRUE(has(r.out, "\"name\": \"approach\"")) << r.out;
  EXPECT_FALSE(has(r.out, "\"waypoints\": 0,")) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one object on one line";
}

TEST(PlanQuery, UnreachableBlockIsNoPlan) {
  const QueryRun r = run({"--pick", "1.5", "0", "0.05", "0", "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.out, "\"success\": false")) << r.out;
  EXPECT_TRUE(has(r.out, "\"reason\": \"no_ik_solution\"")) << r.out;
}

TEST(PlanQuery, PlaceIntoAnObstacleBoxIsGoalInCollision) {
  const QueryRun r = run({"--place", "0.65", "0", "0.05", "0", "--obstacle-box", "0.65", "0.3",
                          "0.1", "0.2", "0.2", "0.2"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "goal_in_collision")) << r.out;
}

TEST(PlanQuery, PlaceOnATowerBlock) {
  const QueryRun r =
      run({"--place", "0.65",   "0",       "0.15", "0",     "--block", "0.9",    "0.25",
           "0.05",    "1.5708", "--block", "0.9",  "-0.25", "0.05",    "1.5708", "--start",
           "0",       "-0.3",   "2.0",     "0",    "1.44",  "0"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "descend")) << r.out;
}

TEST(PlanQuery, BadInputExitsWithTwo) {
  QueryRun r = run({});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--pick")) << r.err;
  r = run({"--pick", "0.8", "0", "0.05", "abc"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'abc' is not a number")) << r.err;
  r = run({"--pick", "0.8", "0", "0.05", "0", "--planner", "Nope"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "unknown OMPL planner 'Nope' (one of RRTConnect,")) << r.out;
  r = run({"--pick", "0.8", "0", "0.05", "0", "--obstacle-box", "1", "1", "1", "0", "1", "1"});
  EXPECT_EQ(r.code, 2);
  r = run({"--pick", "0.8", "0", "0.05", "0", "--urdf", "/no/such/robot.urdf"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "/no/such/robot.urdf")) << r.err;
  r = run({"--pick", "0.8", "0", "0.05", "0", "--start", "0", "0", "3.0", "0", "0", "0"});
  EXPECT_EQ(r.code, 2) << r.out;
  r = run({"--pick", "0.8", "0", "0.05", "0", "--config", "/no/such/arm.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "/no/such/arm.yaml")) << r.err;
  EXPECT_EQ(run({"--help"}).code, 0);
}

TEST(PlanQuery, DirectoriesAndFarNumbersAreBadInput) {
  // A directory opens as a stream and used to throw out of the reader (abort).
  QueryRun r = run({"--pick", "0.8", "0", "0.05", "0", "--config", "/tmp"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'/tmp': not a regular file")) << r.err;
  r = run({"--pick", "0.8", "0", "0.05", "0", "--urdf", "/tmp"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "'/tmp' (missing or not a regular file)")) << r.err;
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--pick", "1e300", "0", "0.05", "0"},
           {"--pick", "0.8", "0", "0.05", "1e9"},
           {"--pick", "0.8", "0", "0.05", "0", "--block-size", "1e6", "0.6", "0.1"},
           {"--pick", "0.8", "0", "0.05", "0", "--start", "1e300", "0", "0", "0", "0", "0"}}) {
    r = run(args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(has(r.err, "is beyond +-100")) << r.err;
  }
}

}  // namespace
}  // namespace shoring_arm::test
