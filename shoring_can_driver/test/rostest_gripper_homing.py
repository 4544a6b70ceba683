#!/usr/bin/python3
"""gripper_driver retries a failed homing with a back-off and reports it on diagnostics."""

import re
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from shoring_common.polling import wait_until
from std_srvs.srv import Trigger

WAIT_S = 30.0


class GripperHoming(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_gripper_homing")
        cls.lock = threading.Lock()
        cls.statuses = {"/gripper_recovers": [], "/gripper_silent": []}
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        for node in cls.statuses:
            rospy.wait_for_service(node + "/open", 30)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                node = status.name.split(":")[0]
                if node in cls.statuses:
                    cls.statuses[node].append(status)

    def seen(self, node):
        with self.lock:
            return list(self.statuses[node])

    def wait_for(self, node, predicate, what):
        found = wait_until(
            lambda: [s for s in self.seen(node) if predicate(s)],
            WAIT_S,
            0.1,
            clock=rospy.get_time,
            sleep=rospy.sleep,
            stop=rospy.is_shutdown,
        )
        if found:
            return found
        last = self.seen(node)[-1:] or ["nothing"]
        self.fail(f"{node}: {what} not reported within {WAIT_S} s; last: {last}")

    @staticmethod
    def value(status, key):
        return {kv.key: kv.value for kv in status.values}.get(key)

    def test_a_gripper_whose_homing_fails_three_times_homes_on_a_retry(self):
        node = "/gripper_recovers"
        homed = self.wait_for(node, lambda s: self.value(s, "homed") == "true", "homed")[0]
        self.assertEqual(homed.level, DiagnosticStatus.OK, homed.message)
        # Before that, the failures were reported: the third for 8 s at least (this test may
        # start too late for the first two), with the cause and the next attempt.
        failures = [s for s in self.seen(node) if self.value(s, "homed") == "false"]
        counts = sorted({int(self.value(s, "homing_failures")) for s in failures})
        self.assertIn(3, counts)
        self.assertLessEqual(max(counts), 3)
        for s in failures:
            self.assertEqual(s.level, DiagnosticStatus.ERROR)
            self.assertIn("homing failed: E_AXIS_BLOCKED", s.message)
            self.assertIn("next attempt in", s.message)
        self.assertEqual(self.value(homed, "homing_failures"), "0")
        res = rospy.ServiceProxy(node + "/open", Trigger)()
        self.assertTrue(res.success, res.message)

    def test_a_silent_gripper_is_retried_with_a_growing_delay_and_reported(self):
        node = "/gripper_silent"
        self.wait_for(node, lambda s: int(self.value(s, "homing_failures")) >= 4, "4 failures")
        delays = []
        for s in self.seen(node):
            self.assertEqual(self.value(s, "homed"), "false")
            self.assertEqual(s.level, DiagnosticStatus.ERROR)
            self.assertIn("no reply on the bus", s.message)
            match = re.search(r"attempt (\d+) failed.*next attempt in ([0-9.]+) s", s.message)
            self.assertIsNotNone(match, s.message)
            delays.append((int(match.group(1)), float(match.group(2))))
        by_attempt = dict(delays)
        # 0.2 s doubled per failure, at most 0.8 s
        expected = {1: 0.2, 2: 0.4, 3: 0.8, 4: 0.8}
        for attempt, delay in by_attempt.items():
            self.assertAlmostEqual(delay, expected.get(attempt, 0.8), places=6)
        # Motion is refused while not homed, with the reason.
        res = rospy.ServiceProxy(node + "/open", Trigger)()
        self.assertFalse(res.success)


if __name__ == "__main__":
    rostest.rosrun("shoring_can_driver", "gripper_driver_retries_homing", GripperHoming)
