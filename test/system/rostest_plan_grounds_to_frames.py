#!/usr/bin/python3
"""The planner's plan and the world model's frames agree: each put has a slot frame in tf2."""

import unittest

import rospy
import rostest
import tf2_ros

from shoring_msgs.msg import Plan

DIRECTION_NAMES = {"1": "east", "2": "north"}
TIMEOUT_S = 30.0


class PlanGroundsToFrames(unittest.TestCase):
    def test_every_put_has_a_slot_frame_and_every_move_a_robot_frame(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        plan = rospy.wait_for_message("/planner/plan", Plan, TIMEOUT_S)
        self.assertTrue(plan.found, plan.message)
        frames = []
        for action in plan.actions:
            if action.name == "putFirst":  # putFirst(A, LEVEL, POS, DIR)
                _, level, slot, direction = action.args
                frames.append(f"t1_l{level}_{DIRECTION_NAMES[direction]}_{slot}")
            elif action.name == "putParallel":  # putParallel(A, B, LEVEL, POS, DIR)
                _, _, level, slot, direction = action.args
                frames.append(f"t1_l{level}_{DIRECTION_NAMES[direction]}_{slot}")
            elif action.name == "moveTo":  # moveTo(PLACE, POS, ID)
                place, obj, n = action.args
                frames.append(f"mpos_t1_{n}" if place == "tower" else f"mpos_{obj}_{n}")
        self.assertEqual(len(frames), 4 + 8)  # 4 puts and 8 moves for the 4-block tower
        for frame in frames:
            self.assertTrue(
                buffer.can_transform("world", frame, rospy.Time(0), rospy.Duration(TIMEOUT_S)),
                f"no transform world -> {frame}",
            )


if __name__ == "__main__":
    rospy.init_node("plan_grounds_to_frames")
    rostest.rosrun("shoring_tests", "plan_grounds_to_frames", PlanGroundsToFrames)
