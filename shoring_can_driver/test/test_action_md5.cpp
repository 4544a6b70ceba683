// shoring_msgs/FollowJointTrajectory is wire-identical to control_msgs/FollowJointTrajectory:
// ROS connects a publisher and a subscriber only when their md5 sums agree, so a client built
// with control_msgs (MoveIt's controller manager, rqt_joint_trajectory_controller) talks to
// arm_driver only if every sum below matches. The expected sums are control_msgs' published
// ones (control_msgs 1.5, ROS 1: the same in its generated C++, Python and rosserial code);
// control_msgs is not in Debian, so they are written here.
#include <gtest/gtest.h>
#include <ros/message_traits.h>
#include <shoring_msgs/FollowJointTrajectoryAction.h>

#include <string>

namespace {
template <typename M>
std::string md5() {
  return ros::message_traits::MD5Sum<M>::value();
}
}  // namespace

TEST(FollowJointTrajectory, Md5SumsAreControlMsgs) {
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryGoal>(), "69636787b6ecbde4d61d711979bc7ecb");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryResult>(), "493383b18409bfb604b4e26c676401d2");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryFeedback>(), "10817c60c2486ef6b33e97dcd87f4474");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryActionGoal>(),
            "cff5c1d533bf2f82dd0138d57f4304bb");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryActionResult>(),
            "c4fb3b000dc9da4fd99699380efcc5d9");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryActionFeedback>(),
            "d8920dc4eae9fc107e00999cce4be641");
  EXPECT_EQ(md5<shoring_msgs::FollowJointTrajectoryAction>(), "bc4f9b743838566551c0390c65f1a248");
}

TEST(FollowJointTrajectory, ResultCodesAreControlMsgs) {
  using R = shoring_msgs::FollowJointTrajectoryResult;
  EXPECT_EQ(R::SUCCESSFUL, 0);
  EXPECT_EQ(R::INVALID_GOAL, -1);
  EXPECT_EQ(R::INVALID_JOINTS, -2);
  EXPECT_EQ(R::OLD_HEADER_TIMESTAMP, -3);
  EXPECT_EQ(R::PATH_TOLERANCE_VIOLATED, -4);
  EXPECT_EQ(R::GOAL_TOLERANCE_VIOLATED, -5);
}
