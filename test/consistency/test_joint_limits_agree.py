"""The arm's joint limits agree everywhere: URDF (what the planner plans with) and CAN bus YAML.

A trajectory the planner finds must not be refused, or clipped, by the driver.
"""

import os
import xml.etree.ElementTree as ElementTree

import pytest
import yaml

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
URDF = os.path.join(ROOT, "src", "shoring_description", "urdf", "shoring_robot.urdf")
BUS = os.path.join(ROOT, "shoring_can_driver", "config", "lwa4p_bus.yaml")


def _urdf_arm_joints():
    joints = {}
    for joint in ElementTree.parse(URDF).getroot().iter("joint"):
        name = joint.get("name")
        if name.startswith("arm_") and joint.get("type") == "revolute":
            limit = joint.find("limit")
            joints[name] = tuple(float(limit.get(k)) for k in ("lower", "upper", "velocity"))
    return joints


def _bus():
    with open(BUS, encoding="utf-8") as stream:
        return yaml.safe_load(stream)


def test_the_bus_drives_the_urdfs_six_arm_joints():
    assert sorted(d["name"] for d in _bus()["drives"]) == sorted(_urdf_arm_joints())
    assert len(_urdf_arm_joints()) == 6


@pytest.mark.parametrize("index", range(6))
def test_position_limits_agree(index):
    drive = _bus()["drives"][index]
    lower, upper, _ = _urdf_arm_joints()[drive["name"]]
    assert (drive["min_position_rad"], drive["max_position_rad"]) == pytest.approx((lower, upper))


def test_speed_limit_agrees():
    bus_speed = _bus()["drive_defaults"]["max_velocity_rad_s"]
    for name, (_, _, speed) in _urdf_arm_joints().items():
        assert speed == pytest.approx(bus_speed), name
