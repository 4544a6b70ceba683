"""executor node: runs the planner's plan through the dispatcher, watches, replans (thesis 5.1).

The plan runner, the observation -> abstract state mapping and the replan decision are
:mod:`shoring_grounding.execution` (ROS-free); this module feeds it: GeometricCheck goals with
execute true on ``geometric_check``, block poses from ``sim/blocks``, robot and gripper poses
from tf, new plans from the planner's ``plan_from_state`` service, and at the end the
simulator's ``shoring_sim/check_tower``. Parameters and interfaces: see the package README.
"""

import json
import math
import os
import threading
import time

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose as PoseMsg
from shoring_common.ros.action_client import wait_for_result, wait_until_connected
from shoring_common.ros.conversions import (
    action_to_msg,
    msg_to_action,
    state_to_msg,
)
from shoring_common.terms import format_term
from visualization_msgs.msg import Marker

from shoring_msgs.msg import (
    BlockStates,
    GeometricCheckAction,
    GeometricCheckGoal,
    MissionProgress,
    Plan,
)
from shoring_msgs.srv import CheckTower, CheckTowerRequest, PlanFromState
from shoring_task_planner.problem_io import ProblemFileError
from shoring_task_planner.ros.planner_node import (
    PlannerConfigError,
    load_problem_from_parameters,
)

from .. import execution as ex
from ..grounding import Grounding
from ..transforms import Pose, matrix_of
from .messages import pose_msg
from .world_model import load_world_from_parameters


class ExecutorConfigError(ValueError):
    """A parameter is missing or wrong; the message names it."""


def _number(params, name, default, low=0.0, integer=False):
    value = params.get(name, default)
    try:
        number = int(value) if integer else float(value)
    except (TypeError, ValueError):
        number = math.nan
    if integer and (isinstance(value, bool) or number != value):
        number = math.nan
    if not (math.isfinite(number) and number >= low):
        kind = "an integer" if integer else "a finite number"
        raise ExecutorConfigError(f"~{name}: {kind} >= {low:g} expected, got {value!r}")
    return number


def _matrix(transform):
    t, q = transform.translation, transform.rotation
    return matrix_of((t.x, t.y, t.z), (q.x, q.y, q.z, q.w))


TF_ERRORS = (
    tf2_ros.LookupException,
    tf2_ros.ConnectivityException,
    tf2_ros.ExtrapolationException,
    tf2_ros.TimeoutException,
)


def lookup_matrix(buffer, target, source, stamp, timeout_s):
    """The transform ``target`` <- ``source`` at ``stamp`` as a matrix.

    The observation compares the blocks of one BlockStates message with the gripper and the
    base, so all are looked up at that message's stamp: the latest transform (Time(0)) can lag
    the block poses by a tf period, which while the arm moves puts a held block centimetres
    from the gripper. When the buffer holds nothing at the stamp, even after ``timeout_s``, the
    latest transform is taken. Raises one of TF_ERRORS when there is none.
    """
    timeout = rospy.Duration(timeout_s)
    try:
        stamped = buffer.lookup_transform(target, source, stamp, timeout)
    except tf2_ros.ExtrapolationException:
        stamped = buffer.lookup_transform(target, source, rospy.Time(0), timeout)
    return _matrix(stamped.transform)


def _pose_matrix(pose):
    p, q = pose.position, pose.orientation
    return matrix_of((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))


class ExecutorNode:
    def __init__(self, params):
        try:
            self.problem = load_problem_from_parameters(params)
        except PlannerConfigError as error:
            raise ExecutorConfigError(str(error)) from None
        world = load_world_from_parameters(params)
        self.grounding = Grounding(world, str(params.get("gripper_frame", "gripper_tcp")))
        self.spec = ex.TowerSpec.from_problem(self.problem)
        unknown = [b for b in self.spec.blocks if b not in world.blocks]
        if unknown:
            raise ExecutorConfigError(
                f"the problem's blocks {', '.join(unknown)} are not in the world "
                f"(the world has {', '.join(world.blocks)})"
            )
        self.global_frame = str(params.get("global_frame", "map"))
        if world.frame != self.global_frame:
            raise ExecutorConfigError(
                f"the world's fixed frame {world.frame!r} differs from ~global_frame "
                f"{self.global_frame!r}"
            )
        self.base_frame = str(params.get("robot_base_frame", "base_link"))
        self.gripper_frame = str(params.get("gripper_frame", "gripper_tcp"))
        tolerances = params.get("tolerances", {}) or {}
        if not isinstance(tolerances, dict):
            raise ExecutorConfigError(f"~tolerances: a mapping expected, got {tolerances!r}")
        known = set(ex.Tolerances.__dataclass_fields__)
        extra = set(tolerances) - known
        if extra:
            raise ExecutorConfigError(
                f"~tolerances: unknown key(s) {', '.join(sorted(extra))} "
                f"(known: {', '.join(sorted(known))})"
            )
        try:
            self.tolerances = ex.Tolerances(**{k: float(v) for k, v in tolerances.items()})
        except (TypeError, ValueError) as error:
            raise ExecutorConfigError(f"~tolerances: {error}") from None
        self.max_replans = _number(params, "max_replans", 3, integer=True)
        self.action_timeout_s = _number(params, "action_timeout_s", 900.0, low=1.0)
        self.server_wait_s = _number(params, "server_wait_s", 30.0, low=0.1)
        self.observe_settle_s = _number(params, "observe_settle_s", 0.5)
        self.observe_timeout_s = _number(params, "observe_timeout_s", 10.0, low=0.1)
        self.check_tower_wait_s = _number(params, "check_tower_wait_s", 5.0)
        self.plan_wait_s = _number(params, "plan_wait_s", 600.0, low=0.1)
        self.report_file = str(params.get("report_file", ""))
        self.shutdown_on_finish = params.get("shutdown_on_finish", False)
        if not isinstance(self.shutdown_on_finish, bool):
            # bool("false") is True: only a real boolean is taken
            raise ExecutorConfigError(
                f"~shutdown_on_finish: true or false, got {self.shutdown_on_finish!r}"
            )
        names = {
            "geometric_check": str(params.get("geometric_check_action", "geometric_check")),
            "plan_topic": str(params.get("plan_topic", "planner/plan")),
            "plan_from_state": str(
                params.get("plan_from_state_service", "planner/plan_from_state")
            ),
            "blocks": str(params.get("blocks_topic", "sim/blocks")),
            "check_tower": str(params.get("check_tower_service", "shoring_sim/check_tower")),
        }
        self.names = names
        self._lock = threading.Condition()
        self._first_plan = None
        self._blocks = None
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.progress_pub = rospy.Publisher("~progress", MissionProgress, queue_size=20, latch=True)
        self.marker_pub = rospy.Publisher("~status_marker", Marker, queue_size=5, latch=True)
        self.dispatcher = actionlib.SimpleActionClient(
            names["geometric_check"], GeometricCheckAction
        )
        self.plan_from_state = rospy.ServiceProxy(names["plan_from_state"], PlanFromState)
        self.check_tower = rospy.ServiceProxy(names["check_tower"], CheckTower)
        rospy.Subscriber(names["plan_topic"], Plan, self._on_plan, queue_size=1)
        rospy.Subscriber(names["blocks"], BlockStates, self._on_blocks, queue_size=1)
        self.runner = ex.MissionRunner(self.problem, max_replans=self.max_replans)
        self.plan_msgs = []
        self.rejected_per_plan = [[]]  # what each plan was asked to leave out
        self.unfound_replans = []  # replans that found nothing and were asked again
        self.tower_blocks = []  # the simulator's tower check, block by block
        self.report = None

    @classmethod
    def from_parameters(cls):
        return cls(rospy.get_param("~", {}))

    # -- inputs --------------------------------------------------------------------------

    def _on_plan(self, msg):
        with self._lock:
            if self._first_plan is None:
                self._first_plan = msg
                self._lock.notify_all()

    def _on_blocks(self, msg):
        with self._lock:
            self._blocks = msg
            self._lock.notify_all()

    def _wait(self, predicate, timeout_s):
        deadline = time.monotonic() + timeout_s
        with self._lock:
            while not predicate() and not rospy.is_shutdown():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._lock.wait(min(left, 0.1))
            return predicate()

    def _lookup(self, frame, stamp):
        try:
            return lookup_matrix(self.tf_buffer, self.global_frame, frame, stamp, 1.0)
        except TF_ERRORS as error:
            rospy.logwarn("executor: no %s -> %s: %s", self.global_frame, frame, error)
            return None

    def observe(self):
        """The latest block poses after the action (and a short settling time), robot, gripper."""
        if self.observe_settle_s > 0:
            rospy.sleep(self.observe_settle_s)
        after = rospy.Time.now()
        fresh = self._wait(
            lambda: self._blocks is not None and self._blocks.header.stamp >= after,
            self.observe_timeout_s,
        )
        with self._lock:
            msg = self._blocks
        stamp = rospy.Time(0)  # the latest, when the blocks carry no stamp
        if msg is not None and not msg.header.stamp.is_zero():
            stamp = msg.header.stamp
        if msg is None:
            rospy.logwarn("executor: no block poses on %s", self.names["blocks"])
            blocks = {}
        else:
            if not fresh:
                rospy.logwarn("executor: block poses on %s are old", self.names["blocks"])
            if msg.header.frame_id and msg.header.frame_id != self.global_frame:
                rospy.logwarn(
                    "executor: %s is in %r, not %r",
                    self.names["blocks"],
                    msg.header.frame_id,
                    self.global_frame,
                )
            blocks = {n: _pose_matrix(p) for n, p in zip(msg.names, msg.poses)}
        observation = ex.Observation(
            blocks, self._lookup(self.base_frame, stamp), self._lookup(self.gripper_frame, stamp)
        )
        return ex.observe_state(self.grounding, self.spec, observation, self.tolerances)

    # -- outputs -------------------------------------------------------------------------

    def _execute(self, command):
        goal = GeometricCheckGoal(
            state=state_to_msg(command.state), action=action_to_msg(command.action), execute=True
        )
        self.dispatcher.send_goal(goal)
        if not wait_for_result(self.dispatcher, self.action_timeout_s):
            self.dispatcher.cancel_goal()
            return False, f"no result within {self.action_timeout_s:g} s"
        status, result = self.dispatcher.get_state(), self.dispatcher.get_result()
        if result is None:
            return False, f"dispatcher ended the goal with status {status}"
        if status != GoalStatus.SUCCEEDED:
            return False, result.reason or f"dispatcher aborted the goal (status {status})"
        return result.feasible, result.reason

    def _replan(self, command):
        try:
            self.plan_from_state.wait_for_service(timeout=self.server_wait_s)
            response = self.plan_from_state(
                state_to_msg(command.state),
                command.length_bound,
                [action_to_msg(a) for a in command.rejected],
            )
        except (rospy.ROSException, rospy.ServiceException) as error:
            return Plan(found=False, message=f"{self.names['plan_from_state']}: {error}")
        return response.plan

    def _check_tower(self, command):
        expected = ex.tower_blocks(self.grounding, command.state)
        try:
            self.check_tower.wait_for_service(timeout=self.check_tower_wait_s)
        except rospy.ROSException:
            return None, f"{self.names['check_tower']} is not available: the tower is not checked"
        request = CheckTowerRequest()
        request.names = [block for block, _ in expected]
        request.expected_poses = [pose_msg(Pose(matrix), PoseMsg()) for _, matrix in expected]
        try:
            response = self.check_tower(request)
        except rospy.ServiceException as error:
            return False, f"{self.names['check_tower']} failed: {error}"
        self.tower_blocks = [
            {
                "name": b.name,
                "distance_m": float(b.distance_m),
                "yaw_error_deg": math.degrees(b.yaw_error_rad),
                "tilt_deg": math.degrees(b.tilt_rad),
                "fell": bool(b.fell),
            }
            for b in response.blocks
        ]
        for b in self.tower_blocks:
            rospy.loginfo(
                "executor: tower block %s: %.1f mm, %.2f deg off its slot, tilted %.2f deg",
                b["name"],
                1000.0 * b["distance_m"],
                b["yaw_error_deg"],
                b["tilt_deg"],
            )
        return response.ok, response.message or ("tower standing" if response.ok else "")

    def _publish(self, state, record=None, message=""):
        msg = MissionProgress()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.global_frame
        msg.mission_state = state
        msg.replans = self.runner.replans
        msg.actions_done = len(self.runner.records)
        msg.plan = [format_term(a) for a in (self.runner.plans[-1] if self.runner.plans else ())]
        msg.message = message
        if record is not None:
            msg.action_index = record.index
            msg.action = format_term(record.action)
            msg.outcome = record.outcome
            msg.seconds = record.seconds
            msg.matches_expected = record.matches
            msg.differences = list(record.differences)
        self.progress_pub.publish(msg)
        text = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, ns="executor", id=0)
        text.header = msg.header
        tower = self.grounding.world_matrix(self.grounding.world.tower.name)
        text.pose.position.x, text.pose.position.y = tower[0, 3], tower[1, 3]
        text.pose.position.z = 1.2
        text.pose.orientation.w = 1.0
        text.scale.z = 0.25
        text.color.r, text.color.g, text.color.b, text.color.a = 1.0, 1.0, 1.0, 1.0
        text.text = (
            f"{state}: {msg.action} {msg.outcome}".strip() if record else f"{state} {message}"
        )
        self.marker_pub.publish(text)

    # -- the mission ---------------------------------------------------------------------

    def wait_for_plan(self):
        rospy.loginfo("executor: waiting for a plan on %s", self.names["plan_topic"])
        if not self._wait(lambda: self._first_plan is not None, self.plan_wait_s):
            return None
        return self._first_plan

    def run(self):
        wall_start, sim_start = time.monotonic(), rospy.Time.now()
        plan = self.wait_for_plan()
        if plan is None:
            reason = f"no plan on {self.names['plan_topic']} within {self.plan_wait_s:g} s"
            return self._finish(ex.Finish(False, reason), wall_start, sim_start, None)
        if not wait_until_connected(self.dispatcher, self.server_wait_s):
            reason = f"dispatcher {self.names['geometric_check']} is not available"
            return self._finish(ex.Finish(False, reason), wall_start, sim_start, None)
        self.plan_msgs.append(plan)
        rospy.loginfo(
            "executor: plan of %d actions: %s", plan.length, " ".join(plan.action_strings)
        )
        command = self.runner.start(
            plan.found, [msg_to_action(a) for a in plan.actions], plan.message
        )
        tower = None
        while not isinstance(command, ex.Finish) and not rospy.is_shutdown():
            if isinstance(command, ex.Execute):
                self._publish(ex.EXECUTING, message=format_term(command.action))
                started = rospy.Time.now()
                ok, outcome = self._execute(command)
                seconds = (rospy.Time.now() - started).to_sec()
                command = self.runner.on_executed(ok, outcome, seconds)
            elif isinstance(command, ex.Observe):
                observed = self.observe()
                command = self.runner.on_observed(observed)
                record = self.runner.records[-1]
                rospy.loginfo(
                    "executor: %-28s %-10s %6.1f s%s",
                    format_term(record.action),
                    record.outcome if record.ok else "FAILED",
                    record.seconds,
                    ""
                    if record.matches
                    else "  -> " + ("; ".join(record.differences) or record.outcome),
                )
                for note in observed.notes:
                    rospy.loginfo("executor:   %s", note)
                self._publish(self.runner.state, record)
            elif isinstance(command, ex.Replan):
                rospy.logwarn(
                    "executor: replan %d of at most %d from the observed state (length bound %d)%s",
                    self.runner.replans,
                    self.max_replans,
                    command.length_bound,
                    "; leaving out " + " ".join(format_term(a) for a in command.rejected)
                    if command.rejected
                    else "",
                )
                rejected = [format_term(a) for a in command.rejected]
                self._publish(ex.REPLANNING, message=f"replan {self.runner.replans}")
                plan = self._replan(command)
                if plan.found:
                    rospy.loginfo(
                        "executor: new plan of %d actions: %s",
                        plan.length,
                        " ".join(plan.action_strings),
                    )
                command = self.runner.on_replanned(
                    plan.found, [msg_to_action(a) for a in plan.actions], plan.message
                )
                if isinstance(command, ex.Replan):  # no plan: asked again, leaving out fewer
                    rospy.logwarn("executor: no plan leaving out %s: %s", rejected, plan.message)
                    self.unfound_replans.append(
                        {"rejected_actions": rejected, "message": plan.message}
                    )
                else:
                    self.plan_msgs.append(plan)
                    self.rejected_per_plan.append(rejected)
            elif isinstance(command, ex.CheckTower):
                self._publish(ex.CHECKING)
                ok, message = self._check_tower(command)
                tower = ok
                command = self.runner.on_tower_checked(ok is not False, message)
        if not isinstance(command, ex.Finish):
            command = ex.Finish(False, "shut down before the mission ended")
        return self._finish(command, wall_start, sim_start, tower)

    def _finish(self, finish, wall_start, sim_start, tower):
        wall_s = time.monotonic() - wall_start
        sim_s = (rospy.Time.now() - sim_start).to_sec()
        records = self.runner.records
        first = self.plan_msgs[0] if self.plan_msgs else None
        self.report = {
            "succeeded": finish.succeeded,
            "reason": finish.reason,
            "tower_built": bool(finish.succeeded and tower is True),
            "tower_checked": tower is not None,
            "plan_length": int(first.length) if first is not None else 0,
            "planning_steps": int(first.planning_steps) if first is not None else 0,
            "geometric_checks": int(first.geometric_checks) if first is not None else 0,
            "planning_s": float(first.seconds) if first is not None else 0.0,
            "plans": [
                {
                    "found": p.found,
                    "actions": list(p.action_strings),
                    "planning_steps": int(p.planning_steps),
                    "geometric_checks": int(p.geometric_checks),
                    "verifier_calls": int(p.verifier_calls),
                    "seconds": float(p.seconds),
                    "message": p.message,
                    "rejected_actions": (
                        self.rejected_per_plan[i] if i < len(self.rejected_per_plan) else []
                    ),
                }
                for i, p in enumerate(self.plan_msgs)
            ],
            "replans": self.runner.replans,
            "replans_without_plan": list(self.unfound_replans),
            "lost_blocks": list(self.runner.lost),
            "tower_blocks": list(self.tower_blocks),
            "actions": [
                {
                    "plan": r.plan_number,
                    "action": format_term(r.action),
                    "ok": r.ok,
                    "outcome": r.outcome,
                    "execution_s": r.seconds,
                    "planning_s": (
                        self.plan_msgs[r.plan_number].seconds
                        / max(len(self.plan_msgs[r.plan_number].actions), 1)
                        if r.plan_number < len(self.plan_msgs)
                        else 0.0
                    ),
                    "matches_expected": r.matches,
                    "differences": list(r.differences),
                }
                for r in records
            ],
            "execution_sim_s": sum(r.seconds for r in records),
            "sim_s": sim_s,
            "wall_s": wall_s,
        }
        level = rospy.loginfo if finish.succeeded else rospy.logerr
        level(
            "executor: mission %s after %d actions, %d replans, %.1f s sim, %.1f s wall: %s",
            "succeeded" if finish.succeeded else "FAILED",
            len(records),
            self.runner.replans,
            sim_s,
            wall_s,
            finish.reason,
        )
        self._publish(ex.SUCCEEDED if finish.succeeded else ex.FAILED, message=finish.reason)
        if self.report_file:
            directory = os.path.dirname(os.path.abspath(self.report_file))
            os.makedirs(directory, exist_ok=True)
            with open(self.report_file, "w", encoding="utf-8") as out:
                json.dump(self.report, out, indent=2)
            rospy.loginfo("executor: report in %s", self.report_file)
        return finish


def main():
    rospy.init_node("executor")
    try:
        node = ExecutorNode.from_parameters()
    except (ValueError, ProblemFileError) as error:
        rospy.logfatal("executor: %s", error)
        raise SystemExit(2) from None
    finish = node.run()
    if node.shutdown_on_finish:
        rospy.signal_shutdown("mission ended")
        raise SystemExit(0 if finish.succeeded else 1)
    rospy.spin()
