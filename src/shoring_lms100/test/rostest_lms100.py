#!/usr/bin/python3
"""rostest: lms100 against lms100_simulator on loopback: scans at the configured rate with the
right angles and +inf for no return; reconnect after the simulator drops the connection; a
malformed telegram skipped with a warning, the node still publishing."""

import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from shoring_common.polling import wait_until
from std_srvs.srv import Trigger

TIMEOUT_S = 60.0


class Lms100NodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_lms100")
        cls.lock = threading.Lock()
        cls.scans = []
        cls.diagnostics = {}
        cls.warnings = []
        rospy.Subscriber("scan", LaserScan, cls._on_scan, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls._on_diagnostics, queue_size=10)
        rospy.Subscriber("/rosout", Log, cls._on_log, queue_size=100)

    @classmethod
    def _on_scan(cls, msg):
        with cls.lock:
            cls.scans.append((time.monotonic(), msg))

    @classmethod
    def _on_diagnostics(cls, msg):
        for status in msg.status:
            if status.name.endswith(": laser"):
                with cls.lock:
                    cls.diagnostics = {kv.key: kv.value for kv in status.values}

    @classmethod
    def _on_log(cls, msg):
        if msg.level >= Log.WARN and msg.name == "/lms100":
            with cls.lock:
                cls.warnings.append(msg.msg)

    def wait_for(self, condition, what, timeout_s=TIMEOUT_S):
        if not wait_until(condition, timeout_s, lock=self.lock, stop=rospy.is_shutdown):
            self.fail(f"timed out waiting for {what}")

    def scan_count(self):
        with self.lock:
            return len(self.scans)

    def test_1_scans_rate_and_angles(self):
        self.wait_for(lambda: len(self.scans) >= 1, "a first scan")
        with self.lock:
            start = len(self.scans)
        self.wait_for(lambda: len(self.scans) >= start + 50, "50 more scans")
        with self.lock:
            window = self.scans[start : start + 50]
        msg = window[-1][1]
        self.assertEqual(msg.header.frame_id, "laser_link")
        self.assertAlmostEqual(msg.angle_min, math.radians(-135.0), places=5)
        self.assertAlmostEqual(msg.angle_increment, math.radians(0.5), places=6)
        self.assertAlmostEqual(msg.angle_max, math.radians(135.0), places=5)
        self.assertAlmostEqual(msg.scan_time, 0.04, places=6)
        self.assertAlmostEqual(msg.time_increment, 0.04 * 0.5 / 360.0, places=9)
        self.assertEqual(len(msg.ranges), 541)
        self.assertAlmostEqual(msg.range_min, 0.05, places=6)
        self.assertAlmostEqual(msg.range_max, 20.0, places=6)
        # the ring at 2 m, the last 10 degrees without a return: +inf (REP 117)
        self.assertTrue(all(abs(r - 2.0) < 1e-6 for r in msg.ranges[:521]))
        self.assertTrue(all(math.isinf(r) and r > 0 for r in msg.ranges[521:]))
        # rate: the scan counters of the telegrams are not in the message, so the rate is read
        # from the stamps (sim time = wall time here); 25 Hz within a generous band
        stamps = [m.header.stamp.to_sec() for _, m in window]
        rate_hz = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        self.assertGreater(rate_hz, 25.0 * 0.5, rate_hz)
        self.assertLess(rate_hz, 25.0 * 1.5, rate_hz)

    def test_2_reconnects_after_the_connection_drops(self):
        self.wait_for(lambda: self.diagnostics.get("state") == "streaming", "streaming")
        with self.lock:
            sessions = int(self.diagnostics["sessions"])
        rospy.wait_for_service("lms100_simulator/drop_connection", TIMEOUT_S)
        result = rospy.ServiceProxy("lms100_simulator/drop_connection", Trigger)()
        self.assertTrue(result.success, result.message)
        self.wait_for(lambda: int(self.diagnostics.get("sessions", 0)) > sessions, "a new session")
        self.wait_for(
            lambda: "connection_lost" in self.diagnostics.get("last_error", ""), "the error named"
        )
        after = self.scan_count()
        self.wait_for(lambda: len(self.scans) >= after + 10, "scans after the reconnect")

    def test_3_malformed_telegram_is_skipped(self):
        self.wait_for(lambda: self.diagnostics.get("state") == "streaming", "streaming")
        rospy.wait_for_service("lms100_simulator/send_malformed", TIMEOUT_S)
        self.assertTrue(rospy.ServiceProxy("lms100_simulator/send_malformed", Trigger)().success)
        self.wait_for(
            lambda: int(self.diagnostics.get("malformed", 0)) >= 1, "the malformed telegram counted"
        )
        self.assertIn("bad_number", self.diagnostics.get("last_malformed", ""))
        self.wait_for(
            lambda: any("does not parse" in w for w in self.warnings), "a warning on rosout"
        )
        after = self.scan_count()
        self.wait_for(lambda: len(self.scans) >= after + 10, "scans after the malformed telegram")
        # every published scan is whole: no scan was made of the malformed telegram
        with self.lock:
            self.assertTrue(all(len(m.ranges) == 541 for _, m in self.scans))


if __name__ == "__main__":
    rostest.rosrun("shoring_lms100", "lms100_node", Lms100NodeTest)
