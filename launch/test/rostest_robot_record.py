#!/usr/bin/python3
"""rostest: record.launch splits the bag by size and keeps every file: after the recorder is
stopped, the files are closed, readable, and hold every scan published while it listened."""

import glob
import os
import subprocess
import time
import unittest

import rosbag
import rospy
import rostest
from sensor_msgs.msg import LaserScan

TIMEOUT_S = 60.0
SCANS = 120  # 120 x 20000 floats = 9.6 MB: about 9 files of 1 MB


class RecordTest(unittest.TestCase):
    def test_split_and_kept(self):
        rospy.init_node("rostest_robot_record")
        prefix = rospy.get_param("~bag_prefix")
        self.addCleanup(lambda: [os.remove(f) for f in glob.glob(prefix + "*.bag*")])
        pub = rospy.Publisher("/scan", LaserScan, queue_size=SCANS)
        deadline = time.monotonic() + TIMEOUT_S
        while pub.get_num_connections() == 0:
            self.assertLess(time.monotonic(), deadline, "the recorder never subscribed to /scan")
            time.sleep(0.1)
        time.sleep(1.0)
        msg = LaserScan()
        msg.header.frame_id = "laser_link"
        msg.ranges = [1.0] * 20000
        for i in range(SCANS):
            msg.scan_time = float(i)  # rospy numbers header.seq itself
            msg.header.stamp = rospy.Time.now()
            pub.publish(msg)
            time.sleep(0.02)
        time.sleep(3.0)
        # stop the recorder as roslaunch does when a mission ends or fails
        subprocess.run(["rosnode", "kill", "/record"], check=True, capture_output=True, timeout=60)
        deadline = time.monotonic() + TIMEOUT_S
        while glob.glob(prefix + "*.bag.active"):
            self.assertLess(time.monotonic(), deadline, "a bag file stayed .active")
            time.sleep(0.2)
        files = sorted(glob.glob(prefix + "*.bag"))
        self.assertGreaterEqual(len(files), 3, f"not split by size: {files}")
        for f in files[:-1]:
            self.assertLess(os.path.getsize(f), 3 * 1024 * 1024, f)
        seqs = []
        for f in files:
            with rosbag.Bag(f) as bag:
                seqs += [int(m.scan_time) for _, m, _ in bag.read_messages(topics=["/scan"])]
        self.assertEqual(sorted(seqs), list(range(SCANS)))


if __name__ == "__main__":
    rostest.rosrun("shoring_bringup", "robot_record", RecordTest)
