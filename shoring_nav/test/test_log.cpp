// The library's log lines reach shoring_common's facade as component "shoring_nav", where the
// nodes' rosout bridge and the tests' sinks pick them up.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "shoring_common/log.h"
#include "shoring_nav/log.h"

namespace {

struct Line {
  shoring_common::LogLevel level;
  std::string component;
  std::string message;
};

TEST(NavLog, ForwardsLevelComponentAndMessageToTheSharedFacade) {
  std::vector<Line> lines;
  shoring_common::setLogSink([&](shoring_common::LogLevel level, const std::string& component,
                                 const std::string& message) {
    lines.push_back({level, component, message});
  });
  shoring_nav::log(shoring_nav::LogLevel::kWarn, "navigator: blocked");
  shoring_nav::log(shoring_nav::LogLevel::kDebug, "navigator: step");
  shoring_common::setLogSink({});
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].level, shoring_common::LogLevel::kWarn);
  EXPECT_EQ(lines[0].component, "shoring_nav");
  EXPECT_EQ(lines[0].message, "navigator: blocked");
  EXPECT_EQ(lines[1].level, shoring_common::LogLevel::kDebug);
}

}  // namespace
