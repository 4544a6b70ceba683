"""check_urdf (liburdfdom-tools) on the robot description, and on broken copies of it."""

import pathlib
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest

URDF = pathlib.Path(__file__).resolve().parent.parent / "urdf" / "shoring_robot.urdf"
CHECK_URDF = shutil.which("check_urdf")

pytestmark = pytest.mark.skipif(CHECK_URDF is None, reason="check_urdf is not installed")


def run_check_urdf(path):
    return subprocess.run([CHECK_URDF, str(path)], capture_output=True, text=True, check=False)


def test_check_urdf_accepts_the_robot():
    result = run_check_urdf(URDF)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "root Link: base_link" in result.stdout
    for link in ("arm_6_link", "gripper_tcp", "laser_link", "wheel_rear_right"):
        assert re.search(rf"child\(\d+\):\s+{link}\b", result.stdout), link


def test_check_urdf_rejects_a_joint_with_a_missing_parent(tmp_path):
    broken = tmp_path / "broken.urdf"
    broken.write_text(URDF.read_text().replace('<parent link="arm_3_link"/>', '<parent link="x"/>'))
    assert run_check_urdf(broken).returncode != 0


def test_check_urdf_rejects_truncated_xml(tmp_path):
    broken = tmp_path / "truncated.urdf"
    text = URDF.read_text()
    broken.write_text(text[: len(text) // 2])
    assert run_check_urdf(broken).returncode != 0


def test_arm_joints_follow_the_lwa4p_data():
    robot = ET.parse(URDF).getroot()
    joints = {j.get("name"): j for j in robot.findall("joint")}
    for i in range(1, 7):
        joint = joints[f"arm_{i}_joint"]
        assert joint.get("type") == "revolute"
        assert joint.find("axis").get("xyz") == "0 0 1"
        limit = joint.find("limit")
        expected = 2.69 if i == 3 else 2.95
        assert float(limit.get("upper")) == pytest.approx(expected)
        assert float(limit.get("lower")) == pytest.approx(-expected)
        assert float(limit.get("velocity")) == pytest.approx(1.26)
    assert joints["arm_3_joint"].find("origin").get("xyz") == "0 -0.350 0"
    assert joints["arm_5_joint"].find("origin").get("xyz") == "0 0 0.305"
    stroke = float(joints["gripper_finger_left_joint"].find("limit").get("upper"))
    assert 2 * stroke == pytest.approx(0.110)
