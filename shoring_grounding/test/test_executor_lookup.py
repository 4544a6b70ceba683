"""The executor sees gripper and base at the block poses' stamp, not at the latest tf."""

import pytest
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from shoring_grounding.ros.executor import TF_ERRORS, lookup_matrix


@pytest.fixture
def buffer():
    rospy.rostime.set_rostime_initialized(True)  # wall time; no master, no node
    buf = tf2_ros.Buffer(rospy.Duration(10.0), debug=False)  # no ~tf2_frames service
    for secs, z_m in ((100, 0.10), (101, 0.25)):  # the gripper lifting a block
        t = TransformStamped()
        t.header.stamp = rospy.Time(secs)
        t.header.frame_id = "map"
        t.child_frame_id = "gripper"
        t.transform.translation.z = z_m
        t.transform.rotation.w = 1.0
        buf.set_transform(t, "test")
    return buf


def test_the_transform_at_the_stamp_not_the_latest(buffer):
    at_stamp = lookup_matrix(buffer, "map", "gripper", rospy.Time(100), 0.0)
    assert at_stamp[2][3] == pytest.approx(0.10)
    between = lookup_matrix(buffer, "map", "gripper", rospy.Time(100, 500_000_000), 0.0)
    assert between[2][3] == pytest.approx(0.175)


def test_a_stamp_beyond_the_buffer_takes_the_latest(buffer):
    later = lookup_matrix(buffer, "map", "gripper", rospy.Time(105), 0.0)
    assert later[2][3] == pytest.approx(0.25)
    earlier = lookup_matrix(buffer, "map", "gripper", rospy.Time(50), 0.0)
    assert earlier[2][3] == pytest.approx(0.25)


def test_an_unknown_frame_raises_a_tf_error(buffer):
    with pytest.raises(TF_ERRORS):
        lookup_matrix(buffer, "map", "base_link", rospy.Time(100), 0.0)
