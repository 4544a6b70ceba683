// The plan_queries batch tool: file format and result lines.
#include <fstream>
#include <sstream>

#include "shoring_arm/plan_queries.h"
#include "test_support.h"

namespace shoring_arm::test {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PlanQueries, AnswersEveryQueryOnItsOwnLine) {
  const std::string path = writeFile("queries.txt",
                                     "# two queries\n"
                                     "query heap pick 0.8 0 0.05 0 0 0 0 0 0 0\n"
                                     "end\n"
                                     "query far pick 1.5 0 0.05 0 0 0 0 0 0 0\n"
                                     "obstacle 0.8 0.5 0.4 0 0.2 0.2 0.8\n"
                                     "end\n"
                                     "query blocked place 0.65 0 0.05 0 0 -0.3 2.0 0 1.44 0\n"
                                     "block 0.65 0 0.05 0 0.1 0.6 0.1\n"
                                     "end\n");
  std::ostringstream out, err;
  ASSERT_EQ(planQueriesMain({path}, SHORING_URDF, out, err), 0) << err.str();
  std::istringstream lines(out.str());
  std::string id, reason;
  int success;
  double seconds;
  size_t waypoints;
  ASSERT_TRUE(lines >> id >> success >> reason >> seconds >> waypoints);
  EXPECT_EQ(id, "heap");
  EXPECT_EQ(success, 1);
  EXPECT_GT(waypoints, 3u);
  ASSERT_TRUE(lines >> id >> success >> reason >> seconds >> waypoints);
  EXPECT_EQ(reason, "no_ik_solution");
  ASSERT_TRUE(lines >> id >> success >> reason >> seconds >> waypoints);
  EXPECT_EQ(id, "blocked");
  EXPECT_EQ(reason, "goal_in_collision");
}

TEST(PlanQueries, MalformedFileNamesTheLine) {
  const std::string path = writeFile("bad.txt", "query q pick 0.8 0 0.05\nend\n");
  std::ostringstream out, err;
  EXPECT_EQ(planQueriesMain({path}, SHORING_URDF, out, err), 2);
  EXPECT_NE(err.str().find("line 1"), std::string::npos) << err.str();
  EXPECT_EQ(planQueriesMain({"/no/such/file"}, SHORING_URDF, out, err), 2);
}

}  // namespace
}  // namespace shoring_arm::test
