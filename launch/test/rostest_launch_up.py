#!/usr/bin/python3
"""A launch file comes up: every action server, service and topic it promises is there.

Parameters (private): ~actions (list of action names: their status topic is published and their
goal topic subscribed), ~services (list of service names), ~topics (list of topic names that
must carry at least one message), ~timeout_s (wall seconds, default 120).
"""

import time
import unittest

import rosgraph
import rospy
import rosservice
import rostest
import rostopic


def _publishers_and_subscribers():
    master = rosgraph.Master("/rostest_launch_up")
    publishers, subscribers, _services = master.getSystemState()
    return {t for t, _ in publishers}, {t for t, _ in subscribers}


class LaunchComesUp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_launch_up")
        cls.timeout_s = float(rospy.get_param("~timeout_s", 120.0))
        cls.actions = list(rospy.get_param("~actions", []))
        cls.services = list(rospy.get_param("~services", []))
        cls.topics = list(rospy.get_param("~topics", []))

    def _wait(self, missing_of, what):
        deadline = time.monotonic() + self.timeout_s
        missing = missing_of()
        while missing and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
            missing = missing_of()
        self.assertEqual(missing, [], f"{what} not up within {self.timeout_s:g} s: {missing}")

    def test_action_servers_come_up(self):
        def missing():
            publishers, subscribers = _publishers_and_subscribers()
            return [
                a
                for a in self.actions
                if f"{a}/status" not in publishers or f"{a}/goal" not in subscribers
            ]

        self._wait(missing, "action servers")

    def test_services_come_up(self):
        def missing():
            known = set(rosservice.get_service_list())
            return [s for s in self.services if s not in known]

        self._wait(missing, "services")

    def test_topics_carry_messages(self):
        seen = set()
        subscribers = []
        for topic in self.topics:
            deadline = time.monotonic() + self.timeout_s
            msg_class = None
            while msg_class is None and time.monotonic() < deadline:
                msg_class, _real, _fn = rostopic.get_topic_class(topic)
                if msg_class is None:
                    time.sleep(0.5)
            if msg_class is None:
                continue
            subscribers.append(
                rospy.Subscriber(topic, msg_class, lambda _m, t=topic: seen.add(t), queue_size=1)
            )
        self._wait(lambda: [t for t in self.topics if t not in seen], "topics")


if __name__ == "__main__":
    rostest.rosrun("shoring_bringup", "launch_comes_up", LaunchComesUp)
