#!/usr/bin/python3
"""Bad node parameters are named at start-up and the node exits with status 2."""

import os
import subprocess
import unittest

import rospkg
import rospy
import rostest

PACKAGE = rospkg.RosPack().get_path("shoring_sim")
URDF = os.path.join(rospkg.RosPack().get_path("shoring_description"), "urdf", "shoring_robot.urdf")
SCENARIO = os.path.join(PACKAGE, "scenarios", "test_room.yaml")
# (parameter, bad value as rosrun takes it); each is checked before the node runs
BAD = [
    ("solver_iterations", "0"),
    ("solver_iterations", "2.5"),
    ("block_sleep_threshold_m_s", "0.5"),
    ("block_sleep_threshold_m_s", ".nan"),
    ("clock_rate_hz", "0.0"),
    ("clock_rate_hz", ".inf"),
    ("scan_rate_hz", "-1.0"),
]


def start(name, parameter, value):
    return subprocess.run(
        [
            "rosrun",
            "shoring_sim",
            "sim_node",
            f"__name:={name}",
            f"_scenario:={SCENARIO}",
            f"_urdf_file:={URDF}",
            f"_{parameter}:={value}",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )


class BadParametersTest(unittest.TestCase):
    def test_each_bad_value_is_named_and_the_node_exits_2(self):
        for k, (parameter, value) in enumerate(BAD):
            with self.subTest(parameter=parameter, value=value):
                done = start(f"bad_sim_{k}", parameter, value)
                output = done.stdout + done.stderr
                self.assertEqual(done.returncode, 2, output)
                self.assertIn(f"~{parameter}", output)


if __name__ == "__main__":
    rospy.init_node("bad_parameters_test")
    rostest.rosrun("shoring_sim", "bad_parameters", BadParametersTest)
