#!/usr/bin/python3
"""The whole mission in simulation: sim.launch runs, this test watches and checks the result.

Checks, independently of the executor's own verdict:
- the first plan: found, ~plan_length actions (18 for 4 blocks);
- the executor ends `succeeded`, with at least ~min_replans and at most ~max_replans replans;
- the tower stands in the simulator: every block of the world located by the grounding's
  inverse in a tower slot (2 cm, 3 degrees), two per level on levels 1 and 2, and
  shoring_sim/check_tower with those grounded poses says ok (within 2 cm and 3 degrees);
- ~first_level_direction (0: any; 2: turned, North) is level 1's direction;
- ~lost_blocks (list) are not on the tower; ~outcome_contains: some action's outcome contains it;
- no moveTo fails twice (a failed move is left out of later plans).

Parameters: ~world_file, ~timeout_s (wall seconds for the whole mission).
"""

import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose as PoseMsg

from shoring_grounding.grounding import Grounding
from shoring_grounding.ros.messages import pose_msg
from shoring_grounding.transforms import Pose, matrix_of
from shoring_grounding.world import load_world
from shoring_msgs.msg import BlockStates, MissionProgress, Plan
from shoring_msgs.srv import CheckTower, CheckTowerRequest

POSITION_TOLERANCE_M = 0.02
YAW_TOLERANCE_RAD = math.radians(3.0)


class Mission(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_mission")
        cls.lock = threading.Lock()
        cls.first_plan = None
        cls.progress = []
        cls.blocks = None
        rospy.Subscriber("/planner/plan", Plan, cls._on_plan, queue_size=5)
        rospy.Subscriber("/executor/progress", MissionProgress, cls._on_progress, queue_size=50)
        rospy.Subscriber("/sim/blocks", BlockStates, cls._on_blocks, queue_size=1)
        cls.grounding = Grounding(load_world(rospy.get_param("~world_file")))
        timeout_s = float(rospy.get_param("~timeout_s", 1500.0))
        deadline = time.monotonic() + timeout_s
        cls.final = None
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with cls.lock:
                done = [p for p in cls.progress if p.mission_state in ("succeeded", "failed")]
            if done:
                cls.final = done[-1]
                break
            time.sleep(0.5)

    @classmethod
    def _on_plan(cls, msg):
        with cls.lock:
            if cls.first_plan is None:
                cls.first_plan = msg

    @classmethod
    def _on_progress(cls, msg):
        with cls.lock:
            cls.progress.append(msg)
            if msg.action:
                rospy.loginfo(
                    "mission: %-26s %-12s %6.1f s %s",
                    msg.action,
                    msg.outcome,
                    msg.seconds,
                    "" if msg.matches_expected else "; ".join(msg.differences),
                )

    @classmethod
    def _on_blocks(cls, msg):
        with cls.lock:
            cls.blocks = msg

    def test_1_first_plan_has_the_ideal_length(self):
        self.assertIsNotNone(self.first_plan, "no plan on /planner/plan")
        self.assertTrue(self.first_plan.found, self.first_plan.message)
        self.assertEqual(self.first_plan.length, int(rospy.get_param("~plan_length", 18)))

    def test_2_mission_succeeds(self):
        self.assertIsNotNone(self.final, "the executor did not finish in time")
        self.assertEqual(self.final.mission_state, "succeeded", self.final.message)
        low = int(rospy.get_param("~min_replans", 0))
        high = int(rospy.get_param("~max_replans", 8))
        self.assertGreaterEqual(self.final.replans, low, self.final.message)
        self.assertLessEqual(self.final.replans, high, self.final.message)
        wanted = rospy.get_param("~outcome_contains", "")
        if wanted:
            outcomes = [p.outcome for p in self.progress if p.action]
            self.assertTrue(any(wanted in o for o in outcomes), f"{wanted!r} not in {outcomes}")

    def test_4_a_failed_move_is_not_chosen_again(self):
        """Replanning learns: a moveTo that failed is left out of every later plan."""
        self.assertIsNotNone(self.final, "the executor did not finish in time")
        with self.lock:
            done = [p for p in self.progress if p.action and p.mission_state != "executing"]
        failed_moves = []
        for p in done:
            if p.action.startswith("moveTo(") and p.outcome.startswith("move_base"):
                self.assertNotIn(p.action, failed_moves, f"{p.action} failed twice")
                failed_moves.append(p.action)

    def _tower(self):
        with self.lock:
            msg = self.blocks
        self.assertIsNotNone(msg, "no /sim/blocks")
        tower = {}
        for name, pose in zip(msg.names, msg.poses):
            p, q = pose.position, pose.orientation
            matrix = matrix_of((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
            place = self.grounding.locate_block(matrix, POSITION_TOLERANCE_M, YAW_TOLERANCE_RAD)
            if place is not None and place[0] == "tpos":
                tower[name] = place
        return tower

    def test_3_tower_stands_in_the_simulator(self):
        self.assertIsNotNone(self.final, "the executor did not finish in time")
        tower = self._tower()
        levels = {}
        for _name, (_t, _tower, level, direction, slot) in tower.items():
            levels.setdefault(level, set()).add((direction, slot))
        self.assertEqual(sorted(levels), [1, 2], f"tower blocks: {tower}")
        self.assertTrue(all(len(v) == 2 for v in levels.values()), f"tower blocks: {tower}")
        self.assertEqual({d for d, _ in levels[1]} & {d for d, _ in levels[2]}, set())
        wanted = int(rospy.get_param("~first_level_direction", 0))
        if wanted:
            self.assertEqual({d for d, _ in levels[1]}, {wanted}, f"tower blocks: {tower}")
        for lost in rospy.get_param("~lost_blocks", []):
            self.assertNotIn(lost, tower)
        rospy.wait_for_service("/shoring_sim/check_tower", timeout=30.0)
        request = CheckTowerRequest()
        for name, (_t, _tower, level, direction, slot) in sorted(tower.items()):
            frame = self.grounding.tower_slot_frame(level, direction, slot)
            request.names.append(name)
            request.expected_poses.append(
                pose_msg(Pose(self.grounding.world_matrix(frame)), PoseMsg())
            )
        request.position_tolerance_m = POSITION_TOLERANCE_M
        request.yaw_tolerance_rad = YAW_TOLERANCE_RAD
        response = rospy.ServiceProxy("/shoring_sim/check_tower", CheckTower)(request)
        self.assertTrue(response.ok, response.message)


if __name__ == "__main__":
    rostest.rosrun("shoring_tests", "mission", Mission)
