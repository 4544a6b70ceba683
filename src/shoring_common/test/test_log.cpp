#include <gtest/gtest.h>

#include <vector>

#include "shoring_common/log.h"

using shoring_common::LogLevel;

namespace {
struct Captured {
  LogLevel level;
  std::string component, message;
};
}  // namespace

TEST(Log, SinkGetsLevelComponentAndTheStreamedText) {
  std::vector<Captured> got;
  shoring_common::setLogSink([&](LogLevel l, const std::string& c, const std::string& m) {
    got.push_back({l, c, m});
  });
  SHORING_LOG_WARN("shoring_test", "node " << 5 << " lost after " << 0.3 << " s");
  SHORING_LOG_DEBUG("other", "detail");
  shoring_common::setLogSink({});
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].level, LogLevel::kWarn);
  EXPECT_EQ(got[0].component, "shoring_test");
  EXPECT_EQ(got[0].message, "node 5 lost after 0.3 s");
  EXPECT_EQ(got[1].level, LogLevel::kDebug);
  EXPECT_EQ(got[1].component, "other");
}

TEST(Log, DefaultSinkPrintsWarningsAndErrorsToStderrOnly) {
  shoring_common::setLogSink({});  // the default
  testing::internal::CaptureStderr();
  SHORING_LOG_INFO("shoring_test", "quiet info");
  SHORING_LOG_DEBUG("shoring_test", "quiet debug");
  SHORING_LOG_WARN("shoring_test", "loud warning");
  SHORING_LOG_ERROR("shoring_test", "loud error");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("quiet"), std::string::npos) << err;
  EXPECT_NE(err.find("[WARN] [shoring_test] loud warning"), std::string::npos) << err;
  EXPECT_NE(err.find("[ERROR] [shoring_test] loud error"), std::string::npos) << err;
}

TEST(Log, EmptySinkRestoresTheDefault) {
  int calls = 0;
  shoring_common::setLogSink([&](LogLevel, const std::string&, const std::string&) { calls++; });
  shoring_common::log(LogLevel::kError, "t", "to the capture");
  shoring_common::setLogSink({});
  testing::internal::CaptureStderr();
  shoring_common::log(LogLevel::kError, "t", "to stderr");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(calls, 1);
  EXPECT_NE(err.find("to stderr"), std::string::npos);
}

TEST(Log, LevelNames) {
  EXPECT_STREQ(shoring_common::logLevelName(LogLevel::kDebug), "DEBUG");
  EXPECT_STREQ(shoring_common::logLevelName(LogLevel::kError), "ERROR");
}
