#!/usr/bin/python3
"""rostest: with drivers:=can, scan is published by the lms100 driver and carries the
simulator's ray-cast ranges (sim/laser_scan) to the millimetre, +inf where the ray hits nothing."""

import math
import threading
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import LaserScan

TIMEOUT_S = 180.0


class SimLaserTest(unittest.TestCase):
    def test_scan_through_the_driver(self):
        rospy.init_node("rostest_robot_sim_laser")
        lock = threading.Lock()
        got = {"scan": [], "sim/laser_scan": []}

        def keep(topic):
            def callback(msg):
                with lock:
                    got[topic].append((msg._connection_header["callerid"], msg))

            return callback

        for topic in got:
            rospy.Subscriber(topic, LaserScan, keep(topic), queue_size=20)
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            with lock:
                if len(got["scan"]) >= 20 and len(got["sim/laser_scan"]) >= 20:
                    break
            time.sleep(0.1)
        with lock:
            scans, raw = list(got["scan"]), list(got["sim/laser_scan"])
        self.assertGreaterEqual(len(scans), 20, "too few scans from the driver")
        self.assertGreaterEqual(len(raw), 20, "too few ray-cast scans")
        self.assertEqual({c for c, _ in scans}, {"/lms100"})  # only the driver publishes scan
        self.assertEqual({c for c, _ in raw}, {"/shoring_sim"})
        # the robot stands still: the last scans of both agree reading by reading
        driver, sim = scans[-1][1], raw[-1][1]
        self.assertEqual(driver.header.frame_id, "laser_link")
        self.assertEqual(len(driver.ranges), len(sim.ranges))
        self.assertAlmostEqual(driver.angle_min, sim.angle_min, places=5)
        self.assertAlmostEqual(driver.angle_increment, sim.angle_increment, places=6)
        finite = 0
        for i, (d, s) in enumerate(zip(driver.ranges, sim.ranges)):
            if math.isfinite(s) and s < driver.range_max:
                finite += 1
                self.assertAlmostEqual(d, s, delta=0.0006, msg=f"reading {i}")
            else:
                self.assertTrue(math.isinf(d) and d > 0, f"reading {i}: {d} for {s}")
        self.assertGreater(finite, 100, "the test room's walls should be seen")


if __name__ == "__main__":
    rostest.rosrun("shoring_bringup", "robot_sim_laser", SimLaserTest)
