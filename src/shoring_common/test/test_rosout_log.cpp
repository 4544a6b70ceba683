// The rosout bridge against the real rosconsole: messages reach the logger ros.<component>
// and follow its level.
#include <gtest/gtest.h>

#include "shoring_common/rosout_log.h"

using shoring_common::LogLevel;

TEST(RosoutLog, ForwardsToTheComponentsLoggerAndFollowsItsLevel) {
  shoring_common::bridgeLogToRosout();
  testing::internal::CaptureStderr();
  SHORING_LOG_WARN("shoring_bridge_test", "bridged warning " << 42);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("bridged warning 42"), std::string::npos) << err;
  EXPECT_NE(err.find("WARN"), std::string::npos) << err;

  // Debug is below rosconsole's default level (info): dropped until the logger asks for it.
  testing::internal::CaptureStdout();
  SHORING_LOG_DEBUG("shoring_bridge_test", "hidden detail");
  EXPECT_EQ(testing::internal::GetCapturedStdout().find("hidden detail"), std::string::npos);
  ASSERT_TRUE(
      ros::console::set_logger_level("ros.shoring_bridge_test", ros::console::levels::Debug));
  ros::console::notifyLoggerLevelsChanged();
  testing::internal::CaptureStdout();
  SHORING_LOG_DEBUG("shoring_bridge_test", "shown detail");
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("shown detail"), std::string::npos) << out;
  // Another component's logger keeps the default level.
  testing::internal::CaptureStdout();
  SHORING_LOG_DEBUG("shoring_other_test", "other detail");
  EXPECT_EQ(testing::internal::GetCapturedStdout().find("other detail"), std::string::npos);
  shoring_common::setLogSink({});
}
