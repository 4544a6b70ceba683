#!/usr/bin/python3
"""world_model against its library: tf2 frames read back through a real tf2 listener.

~world_file (str): the world the node was started with.
"""

import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from shoring_common.ros.conversions import atom_to_msg, msg_to_atoms
from shoring_common.terms import parse_atom
from visualization_msgs.msg import MarkerArray

from shoring_grounding.grounding import Grounding
from shoring_grounding.transforms import matrix_of
from shoring_grounding.world import load_world
from shoring_msgs.msg import AbstractState
from shoring_msgs.srv import GetAbstractState, SetAbstractState

TOLERANCE_M = 1e-6
TIMEOUT_S = 20.0


def _state(*texts):
    return AbstractState(atoms=[atom_to_msg(parse_atom(t)) for t in texts])


class WorldModelTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.grounding = Grounding(load_world(rospy.get_param("~world_file")))
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        rospy.wait_for_service("/world_model/set_state", TIMEOUT_S)
        cls.set_state = rospy.ServiceProxy("/world_model/set_state", SetAbstractState)
        cls.get_state = rospy.ServiceProxy("/world_model/get_state", GetAbstractState)

    def lookup(self, frame, expect_parent_slot=None):
        stamped = self.buffer.lookup_transform(
            "world", frame, rospy.Time(0), rospy.Duration(TIMEOUT_S)
        )
        t, q = stamped.transform.translation, stamped.transform.rotation
        return matrix_of((t.x, t.y, t.z), (q.x, q.y, q.z, q.w))

    def assert_frame(self, frame, expected):
        np.testing.assert_allclose(self.lookup(frame)[:3, 3], expected[:3, 3], atol=TOLERANCE_M)
        np.testing.assert_allclose(self.lookup(frame)[:3, :3], expected[:3, :3], atol=TOLERANCE_M)

    def test_1_robot_position_frames_match_the_library(self):
        for n in range(1, 5):
            frame = f"mpos_t1_{n}"
            self.assert_frame(frame, self.grounding.world_matrix(frame))
        for block in ("d", "e"):
            for i in (1, 2):
                frame = f"mpos_{block}_{i}"
                self.assert_frame(frame, self.grounding.world_matrix(frame))

    def test_2_block_a_is_at_the_worked_example(self):
        # the launch file's initial state puts a at tpos(t1,1,east,1): (13.1768, 4.8232)
        matrix = self.lookup("block_a")
        self.assertAlmostEqual(matrix[0, 3], 13.1768, places=4)
        self.assertAlmostEqual(matrix[1, 3], 4.8232, places=4)
        self.assert_frame("block_a", self.grounding.world_matrix("t1_l1_east_1"))
        self.assert_frame("block_d", self.grounding.world_matrix("h1_slot_4"))

    def test_3_a_new_state_moves_the_block_frames(self):
        answer = self.set_state(
            _state(
                "position(tower,n,3)",
                "block(a,tower,1,1)",
                "block(b,tower,1,2)",
                "block(c,heap,0,0)",
                "block(d,heap,0,0)",
                "block(e,heap,0,0)",
                "direction(1,2)",
            )
        )
        self.assertTrue(answer.success, answer.message)
        expected = self.grounding.world_matrix("t1_l1_north_2")
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT_S)
        while rospy.Time.now() < deadline:
            if np.allclose(self.lookup("block_b")[:3, 3], expected[:3, 3], atol=TOLERANCE_M):
                break
            rospy.sleep(0.1)
        self.assert_frame("block_b", expected)
        stored = msg_to_atoms(self.get_state().state)
        self.assertIn(("position", "tower", "n", 3), stored)

    def test_4_a_state_that_cannot_be_grounded_is_refused_and_the_old_one_kept(self):
        before = msg_to_atoms(self.get_state().state)
        answer = self.set_state(_state("block(a,tower,2,1)"))
        self.assertFalse(answer.success)
        self.assertIn("level 2 has no direction", answer.message)
        self.assertEqual(msg_to_atoms(self.get_state().state), before)

    def test_5_markers_show_every_block_and_the_robot_positions(self):
        msg = rospy.wait_for_message("/world_model/markers", MarkerArray, TIMEOUT_S)
        namespaces = [m.ns for m in msg.markers]
        self.assertEqual(namespaces.count("blocks"), 5)
        self.assertEqual(namespaces.count("robot_positions"), 4 + 5 * 2)
        self.assertGreater(namespaces.count("tower_slots"), 0)


if __name__ == "__main__":
    rospy.init_node("world_model_test")
    rostest.rosrun("shoring_grounding", "world_model", WorldModelTest)
