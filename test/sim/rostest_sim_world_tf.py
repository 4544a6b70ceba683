#!/usr/bin/python3
"""Every link of robot_description has a transform to base_link over tf (sim_world.launch)."""

import unittest
import xml.etree.ElementTree as ET

import rospy
import rostest
import tf2_ros

TIMEOUT_S = 30.0


class SimWorldTfTest(unittest.TestCase):
    def test_every_urdf_link_has_a_transform(self):
        robot = ET.fromstring(rospy.get_param("robot_description"))
        links = [link.get("name") for link in robot.findall("link")]
        self.assertEqual(len(links), 20)  # base, body, 6 wheels, laser, arm 7, gripper 4
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        for link in links:
            # a moving joint's frame comes from the simulator's joint_states
            stamped = buffer.lookup_transform(
                "base_link", link, rospy.Time(0), rospy.Duration(TIMEOUT_S)
            )
            self.assertEqual(stamped.child_frame_id, link)
        stamped = buffer.lookup_transform(
            "odom", "gripper_tcp", rospy.Time(0), rospy.Duration(TIMEOUT_S)
        )
        # the arm starts straight up: the tool is 0.36 + 0.205 + 0.35 + 0.305 + 0.232 m high
        self.assertAlmostEqual(stamped.transform.translation.z, 1.452, delta=0.01)


if __name__ == "__main__":
    rospy.init_node("rostest_sim_world_tf")
    rostest.rosrun("shoring_tests", "sim_world_gives_every_link_a_frame", SimWorldTfTest)
