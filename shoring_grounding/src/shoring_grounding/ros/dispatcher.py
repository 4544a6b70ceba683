"""dispatcher node: the shoring_msgs/GeometricCheck server of thesis 5.3.

Each goal is turned into one geometric query by :mod:`shoring_grounding.dispatch`; this module
only talks to the planners. Check (execute false): for moveTo move_base's ``make_plan`` (the
placed blocks published on ``known_objects`` first), then the arm planner's
``check_configuration`` (the arm in its travel configuration at the goal, with the block the
state holds); the arm planner's ``pick_place`` action (execute false, from the arm planner's
named configurations) for grabFromHeap, putFirst and putParallel. Execute (execute true): a
``move_base`` action goal to the grounded pose, and ``pick_place`` with execute true from the
current joint_states with the block pose in the world frame; a moveTo whose goal the arm check
rejects is not driven. Parameters and interfaces: see the package README.
"""

import math
import threading
import time

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from geometry_msgs.msg import PoseStamped, Vector3
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.srv import GetPlan
from sensor_msgs.msg import JointState
from shoring_common.ros.action_client import wait_for_result, wait_until_connected
from shoring_common.ros.conversions import msg_to_action, msg_to_atoms
from shoring_common.terms import format_term
from visualization_msgs.msg import Marker, MarkerArray

from shoring_msgs.msg import (
    CollisionBox,
    GeometricCheckAction,
    GeometricCheckFeedback,
    GeometricCheckResult,
    MoveArmToAction,
    MoveArmToGoal,
    PlanPickPlaceAction,
    PlanPickPlaceGoal,
)
from shoring_msgs.srv import CheckArmConfiguration, CheckArmConfigurationRequest

from ..dispatch import (
    PICK,
    ArmQuery,
    DispatchError,
    NavigationQuery,
    NoMotion,
    geometric_query,
    known_obstacles,
    move_base_recovery_budget,
    path_length_m,
)
from ..grounding import HERE, Grounding
from ..transforms import Pose, matrix_of
from .messages import marker, pose_msg
from .world_model import load_world_from_parameters

_STATUS_NAMES = {
    value: name.lower()
    for name, value in vars(GoalStatus).items()
    if name.isupper() and isinstance(value, int)
}


class DispatcherConfigError(ValueError):
    """A parameter is missing or wrong; the message names it."""


class PlannerUnavailable(RuntimeError):
    """A navigation or arm planner did not answer; the message names it."""


def pose_stamped(frame, pose, stamp=None):
    msg = PoseStamped()
    msg.header.frame_id = frame
    if stamp is not None:
        msg.header.stamp = stamp
    pose_msg(pose, msg.pose)
    return msg


def obstacle_markers(boxes, frame, stamp):
    """CUBE markers of the known-objects layer; DELETEALL first so that each set replaces."""
    markers = [Marker(action=Marker.DELETEALL, ns="dispatcher_blocks")]
    markers[0].header.frame_id = frame
    for index, box in enumerate(boxes):
        cube = marker(Marker.CUBE, "dispatcher_blocks", index, frame, stamp, box.pose)
        cube.scale = Vector3(*box.size_m)
        cube.color.r, cube.color.g, cube.color.b, cube.color.a = 0.8, 0.5, 0.2, 0.8
        markers.append(cube)
    return MarkerArray(markers=markers)


class DispatcherNode:
    def __init__(self, params):
        world = load_world_from_parameters(params)
        self.global_frame = str(params.get("global_frame", "map"))
        if world.frame != self.global_frame:
            raise DispatcherConfigError(
                f"the world's fixed frame {world.frame!r} differs from ~global_frame "
                f"{self.global_frame!r}: navigation plans in {self.global_frame!r}, so give the "
                f"world file `frame: {self.global_frame}` (or set ~global_frame)"
            )
        self.grounding = Grounding(world)
        self.base_frame = str(params.get("robot_base_frame", "base_link"))
        self.make_plan_name = str(params.get("make_plan_service", "move_base/make_plan"))
        self.pick_place_name = str(params.get("pick_place_action", "arm_planner/pick_place"))
        self.server_wait_s = float(params.get("server_wait_s", 2.0))
        self.arm_timeout_s = float(params.get("arm_timeout_s", 30.0))
        # make_plan's tolerance: < 0 asks for move_base's default
        self.plan_tolerance_m = _number(params, "plan_tolerance_m", 0.0, -1.0, 1e3, "metres")
        self.settle_s = _number(params, "known_objects_settle_s", 0.2, 0.0, 60.0, "seconds")
        self.named_configurations_param = str(
            params.get("named_configurations_param", "/arm_planner/named_configurations")
        )
        self.start_pick_name = str(params.get("arm_start_pick", "home"))
        self.start_place_name = str(params.get("arm_start_place", "transport"))
        self.move_base_name = str(params.get("move_base_action", "move_base"))
        self.move_to_name = str(params.get("move_arm_action", "arm_planner/move_to"))
        self.travel_configuration = str(params.get("arm_travel_configuration", "transport"))
        # The arm planner's collision check of one configuration (a moveTo's goal); its server
        # is shoring_arm's arm_planner ~check_configuration.
        self.arm_check_name = str(
            params.get("arm_check_service", "arm_planner/check_configuration")
        )
        self.move_timeout_s = self._move_timeout_s(params)
        self.arm_execute_timeout_s = _positive(params, "arm_execute_timeout_s", 300.0)
        self.tf_timeout_s = _positive(params, "tf_timeout_s", 1.0)
        # A make_plan call that gets no answer (a frozen move_base) ends after this long.
        self.make_plan_timeout_s = _positive(params, "make_plan_timeout_s", 30.0)
        # An action server sends its status several times a second while it lives; silent this
        # long while a goal runs, it is taken as frozen or dead (actionlib alone would wait the
        # whole move or arm timeout).
        self.status_timeout_s = _positive(params, "status_timeout_s", 10.0)
        # 0: take goals at once; > 0: first wait (wall seconds) for the planners to come up, so
        # that no check started with them is aborted for a planner still starting.
        self.startup_wait_s = _number(params, "startup_wait_s", 0.0, 0.0, 3600.0, "seconds")
        for name in ("server_wait_s", "arm_timeout_s"):
            _positive(params, name, 1.0)
        try:
            if params.get("known_obstacles") is not None:
                self.obstacles = known_obstacles(params["known_obstacles"])
            else:
                scenario = params.get("scenario") or {}
                self.obstacles = known_obstacles(
                    scenario.get("obstacles") if isinstance(scenario, dict) else None,
                    "~scenario/obstacles",
                )
        except DispatchError as error:
            raise DispatcherConfigError(str(error)) from None
        self._published_objects = None
        self._lock = threading.Lock()
        self.known_objects_pub = rospy.Publisher(
            "known_objects", MarkerArray, queue_size=1, latch=True
        )
        self.nav_goal_pub = rospy.Publisher(
            "~navigation_goal", PoseStamped, queue_size=1, latch=True
        )
        self.arm_target_pub = rospy.Publisher("~arm_target", PoseStamped, queue_size=1, latch=True)
        self.make_plan = rospy.ServiceProxy(self.make_plan_name, GetPlan)
        self.arm = actionlib.SimpleActionClient(self.pick_place_name, PlanPickPlaceAction)
        self.move_base = actionlib.SimpleActionClient(self.move_base_name, MoveBaseAction)
        self.move_arm = actionlib.SimpleActionClient(self.move_to_name, MoveArmToAction)
        self.arm_check = rospy.ServiceProxy(self.arm_check_name, CheckArmConfiguration)
        self._status_seen_s = {}
        for name in (self.pick_place_name, self.move_base_name, self.move_to_name):
            rospy.Subscriber(f"{name}/status", GoalStatusArray, self._on_status, name, queue_size=1)
        self._arm_positions = {}
        rospy.Subscriber("joint_states", JointState, self._on_joint_states, queue_size=5)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.server = actionlib.SimpleActionServer(
            str(params.get("action_name", "geometric_check")),
            GeometricCheckAction,
            execute_cb=self._on_goal,
            auto_start=False,
        )

    @classmethod
    def from_parameters(cls):
        return cls(rospy.get_param("~", {}))

    def _move_timeout_s(self, params):
        """~move_timeout_s, checked against what move_base may spend on its recoveries.

        Ended earlier, a move loses the recoveries that could still free the base (and the
        executor replans where move_base would have arrived). Unset: move_base's recovery
        budget plus ~move_drive_allowance_s for the drive itself.
        """
        where = str(params.get("move_base_params", self.move_base_name))
        try:
            budget = move_base_recovery_budget(rospy.get_param(where, {}), where)
        except DispatchError as error:
            raise DispatcherConfigError(f"~move_timeout_s cannot be checked: {error}") from None
        allowance_s = _positive(params, "move_drive_allowance_s", 120.0)
        if params.get("move_timeout_s") is None:
            timeout_s = budget.seconds + allowance_s
            source = f"move_base's recoveries + {allowance_s:g} s (~move_drive_allowance_s)"
        else:
            timeout_s = _positive(params, "move_timeout_s", 0.0)
            if timeout_s <= budget.seconds:
                raise DispatcherConfigError(
                    f"~move_timeout_s {timeout_s:g} s would end a move while move_base ({where}) "
                    f"may still be recovering: up to {budget.seconds:g} s for "
                    f"{budget.describe()}; give more than that (or leave it unset: "
                    f"{budget.seconds + allowance_s:g} s)"
                )
            source = "~move_timeout_s"
        rospy.loginfo(
            "dispatcher: a move ends after %g s (%s); move_base's recoveries take up to %g s",
            timeout_s,
            source,
            budget.seconds,
        )
        return timeout_s

    def start(self):
        """Take goals, once the planners that answer them are up (up to ~startup_wait_s)."""
        self._wait_for_planners(self.startup_wait_s)
        self.server.start()
        rospy.loginfo(
            "dispatcher: GeometricCheck server up; navigation %s, arm %s, frame %s",
            self.make_plan_name,
            self.pick_place_name,
            self.global_frame,
        )

    def _wait_for_planners(self, timeout_s):
        """Wait until move_base (its action and make_plan) and the arm planner's actions are
        up, at most ``timeout_s`` wall seconds (the simulated clock may not run yet); then
        warn naming those that are not (their goals wait ~server_wait_s each, then abort)."""
        if timeout_s <= 0:
            return
        clients = {self.move_base_name: self.move_base, self.pick_place_name: self.arm}
        if self.travel_configuration:
            clients[self.move_to_name] = self.move_arm
        deadline = time.monotonic() + timeout_s
        services = [self.make_plan_name]
        if self.travel_configuration:
            services.append(self.arm_check_name)
        missing = []
        while not rospy.is_shutdown():
            missing = [name for name, client in clients.items() if not _server_seen(client)]
            for service in services:
                try:
                    rospy.wait_for_service(service, timeout=0.05)
                except rospy.ROSException:
                    missing.append(service)
            if not missing or time.monotonic() >= deadline:
                break
            time.sleep(0.1)
        if missing:
            rospy.logwarn(
                "dispatcher: taking goals although %s %s not up after %g s (~startup_wait_s)",
                ", ".join(missing),
                "is" if len(missing) == 1 else "are",
                timeout_s,
            )
        else:
            rospy.loginfo("dispatcher: move_base and the arm planner are up")

    # -- one goal ------------------------------------------------------------------------

    def _on_goal(self, goal):
        action = msg_to_action(goal.action)
        label = format_term(action)
        self.server.publish_feedback(GeometricCheckFeedback(stage="grounding"))
        try:
            atoms = checked_atoms(msg_to_atoms(goal.state))
            robot_pose = self._robot_pose() if HERE in atoms else None
            query = geometric_query(self.grounding, atoms, action, robot_pose, self.obstacles)
            if goal.execute:
                self.server.publish_feedback(GeometricCheckFeedback(stage="executing"))
                result = self._execute(query)
            else:
                self.server.publish_feedback(GeometricCheckFeedback(stage="planning"))
                result = self._check(query)
        except DispatchError as error:
            self._abort(f"cannot ground: {error}")
            return
        except PlannerUnavailable as error:
            self._abort(f"{label}: {error}")
            return
        if goal.execute:
            rospy.loginfo(
                "dispatcher: executed %s: %s%s",
                label,
                "" if result.feasible else "failed: ",
                result.reason,
            )
        else:
            rospy.loginfo(
                "dispatcher: %s %s%s",
                label,
                f"feasible (cost {result.cost:.3f})" if result.feasible else "infeasible: ",
                "" if result.feasible else result.reason,
            )
        self.server.set_succeeded(result)

    def _robot_pose(self):
        """base_link in the global frame from tf, as a Pose; None when tf does not have it."""
        try:
            stamped = self.tf_buffer.lookup_transform(
                self.global_frame, self.base_frame, rospy.Time(0), rospy.Duration(self.tf_timeout_s)
            )
        except (
            tf2_ros.LookupException,
            tf2_ros.ExtrapolationException,
            tf2_ros.ConnectivityException,
            tf2_ros.TimeoutException,
        ) as error:
            rospy.logwarn("dispatcher: no %s -> %s: %s", self.global_frame, self.base_frame, error)
            return None
        t, q = stamped.transform.translation, stamped.transform.rotation
        return Pose(matrix_of((t.x, t.y, t.z), (q.x, q.y, q.z, q.w)))

    def _abort(self, reason):
        rospy.logerr("dispatcher: %s", reason)
        self.server.set_aborted(GeometricCheckResult(False, reason, 0.0), reason)

    def _check(self, query):
        if isinstance(query, NoMotion):
            return GeometricCheckResult(True, query.reason, 0.0)
        if isinstance(query, NavigationQuery):
            return self._check_navigation(query)
        if isinstance(query, ArmQuery):
            return self._check_arm(query)
        raise TypeError(f"unknown query {query!r}")

    # -- navigation ----------------------------------------------------------------------

    def _publish_known_objects(self, boxes):
        key = tuple((b.id, tuple(round(v, 6) for v in b.pose.matrix.flat)) for b in boxes)
        if key == self._published_objects:
            return
        deadline = rospy.Time.now() + rospy.Duration(self.server_wait_s)
        while self.known_objects_pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        stamp = rospy.Time.now()
        self.known_objects_pub.publish(obstacle_markers(boxes, self.global_frame, stamp))
        self._published_objects = key
        # move_base handles topics and services in one queue; give the markers a head start.
        rospy.sleep(self.settle_s)

    def _check_navigation(self, query):
        self._publish_known_objects(query.obstacles)
        start = pose_stamped(self.global_frame, query.start, rospy.Time.now())
        goal = pose_stamped(self.global_frame, query.goal, rospy.Time.now())
        self.nav_goal_pub.publish(goal)
        plan = self._call_service(
            self.make_plan,
            lambda: self.make_plan(start, goal, self.plan_tolerance_m).plan,
            self.make_plan_timeout_s,
            f"navigation service {self.make_plan_name}",
            "make_plan_timeout_s",
        )
        if not plan.poses:
            return GeometricCheckResult(
                False,
                f"no path from {format_term(query.start_atom)} to {format_term(query.goal_atom)} "
                f"({self.make_plan_name} returned an empty plan; see move_base's log)",
                0.0,
            )
        # A path for the base, then the arm as it arrives there.
        collision = self._arm_at_goal_collision(query)
        if collision is not None:
            return GeometricCheckResult(False, collision, 0.0)
        points = [(p.pose.position.x, p.pose.position.y) for p in plan.poses]
        return GeometricCheckResult(True, "", path_length_m(points))

    def _call_service(self, proxy, call, timeout_s, what, parameter):
        """``call()`` once ``proxy``'s service exists (within ~server_wait_s), answered within
        ``timeout_s``; PlannerUnavailable naming ``what`` otherwise."""
        try:
            proxy.wait_for_service(timeout=self.server_wait_s)
        except rospy.ROSException:
            raise PlannerUnavailable(
                f"{what} is not available (waited {self.server_wait_s:g} s)"
            ) from None
        return self._call_with_timeout(call, timeout_s, what, parameter)

    @staticmethod
    def _call_with_timeout(call, timeout_s, what, parameter):
        """``call()``'s value; PlannerUnavailable naming ``what`` when it fails or gives no
        answer within ``timeout_s`` (rospy cannot cancel a service call: a frozen server keeps
        one worker thread waiting until it answers or dies)."""
        outcome = {}

        def work():
            try:
                outcome["value"] = call()
            except (rospy.ServiceException, rospy.ROSException) as error:
                outcome["error"] = error

        worker = threading.Thread(target=work, daemon=True)
        worker.start()
        worker.join(timeout_s)
        if worker.is_alive():
            raise PlannerUnavailable(f"{what} gave no answer within {timeout_s:g} s (~{parameter})")
        if "error" in outcome:
            raise PlannerUnavailable(f"{what} failed: {outcome['error']}")
        return outcome["value"]

    def _on_status(self, _msg, name):
        self._status_seen_s[name] = rospy.get_time()

    def _wait_for_result(self, client, name, timeout_s, parameter):
        """True once ``client``'s goal is done, False after ``timeout_s``; PlannerUnavailable
        naming the action server ``name`` when its status stops for ~status_timeout_s."""
        deadline = rospy.get_time() + timeout_s
        self._status_seen_s[name] = max(self._status_seen_s.get(name, 0.0), rospy.get_time())
        while True:
            remaining = deadline - rospy.get_time()
            if wait_for_result(client, min(remaining, 0.5)):
                return True
            if remaining <= 0.5 or rospy.is_shutdown():
                return False
            silent_s = rospy.get_time() - self._status_seen_s[name]
            if silent_s > self.status_timeout_s:
                client.cancel_goal()
                raise PlannerUnavailable(
                    f"action server {name} sent no status for {silent_s:.1f} s "
                    f"(~status_timeout_s {self.status_timeout_s:g}; frozen or dead) while "
                    f"waiting up to {timeout_s:g} s (~{parameter}) for its result"
                )

    def _arm_at_goal_collision(self, query):
        """None when the arm, in the configuration the base drives in (with the held block),
        is free of the blocks and obstacles at the moveTo's goal; else the reason,
        ``arm_in_collision_at_goal: ...``. The base's path alone misses it: a block held in
        transport reaches beyond the footprint, into a tower beside a diagonal position.

        With no ~arm_travel_configuration the arm stays as it is, which a state does not
        say: nothing to check.
        """
        at_goal = query.arm_at_goal
        if at_goal is None or not self.travel_configuration:
            return None
        request = CheckArmConfigurationRequest()
        request.positions = self.named_configuration(self.travel_configuration)
        request.holding = at_goal.held_block is not None
        request.held_block_size_m = Vector3(*at_goal.block_size_m)
        # In base_link: the poses are relative to the goal, where the robot is not yet.
        request.world_blocks = [
            CollisionBox(box.id, pose_stamped(self.base_frame, box.pose), Vector3(*box.size_m))
            for box in at_goal.world_blocks
        ]
        request.obstacles = [
            CollisionBox(box.id, pose_stamped(self.base_frame, box.pose), Vector3(*box.size_m))
            for box in at_goal.obstacles
        ]
        response = self._call_service(
            self.arm_check,
            lambda: self.arm_check(request),
            self.arm_timeout_s,
            f"arm planner service {self.arm_check_name}",
            "arm_timeout_s",
        )
        if response.collision_free:
            return None
        if response.reason != "start_in_collision":
            raise PlannerUnavailable(
                f"arm planner service {self.arm_check_name} could not check the arm at "
                f"{format_term(query.goal_atom)}: {response.reason}: {response.message}"
            )
        holding = f" holding {at_goal.held_block}" if at_goal.held_block else ""
        return (
            f"arm_in_collision_at_goal: at {format_term(query.goal_atom)} the arm in "
            f"{self.travel_configuration!r}{holding}: {response.message}"
        )

    # -- arm -----------------------------------------------------------------------------

    def named_configuration(self, name):
        """Six joint positions of one of the arm planner's named configurations."""
        try:
            table = rospy.get_param(self.named_configurations_param)
        except KeyError:
            raise PlannerUnavailable(
                f"parameter {self.named_configurations_param} is not set (the arm planner's "
                "named configurations; ~named_configurations_param names it)"
            ) from None
        values = table.get(name) if isinstance(table, dict) else None
        if not isinstance(values, list) or len(values) != 6:
            raise PlannerUnavailable(
                f"parameter {self.named_configurations_param}/{name}: six joint positions "
                f"expected, got {values!r}"
            )
        try:
            values = [float(v) for v in values]
        except (TypeError, ValueError):
            values = [math.nan]
        if not all(math.isfinite(v) for v in values) or len(values) != 6:
            raise PlannerUnavailable(
                f"parameter {self.named_configurations_param}/{name}: six finite joint "
                f"positions expected, got {table.get(name)!r}"
            )
        return values

    def _arm_goal(self, query, execute):
        goal = PlanPickPlaceGoal()
        goal.operation = PlanPickPlaceGoal.PICK if query.operation == PICK else goal.PLACE
        goal.block_size_m = Vector3(*query.block_size_m)
        if execute:
            # In the world frame: the arm planner looks up where the robot really stands.
            robot = self.grounding.world_matrix(query.robot_frame)
            frame, to_frame = self.global_frame, lambda pose: Pose(robot @ pose.matrix)
            goal.start_positions = []  # the latest joint_states
        else:
            frame, to_frame = self.base_frame, lambda pose: pose
            name = self.start_pick_name if query.operation == PICK else self.start_place_name
            goal.start_positions = self.named_configuration(name)
        goal.block_pose = pose_stamped(frame, to_frame(query.block_pose))
        goal.world_blocks = [
            CollisionBox(box.id, pose_stamped(frame, to_frame(box.pose)), Vector3(*box.size_m))
            for box in query.world_blocks
        ]
        goal.obstacles = [
            CollisionBox(box.id, pose_stamped(frame, to_frame(box.pose)), Vector3(*box.size_m))
            for box in query.obstacles
        ]
        goal.execute = execute
        return goal

    def _run_arm(self, query, execute):
        target = self.grounding.world_matrix(query.robot_frame) @ query.block_pose.matrix
        self.arm_target_pub.publish(pose_stamped(self.global_frame, Pose(target), rospy.Time.now()))
        if not wait_until_connected(self.arm, self.server_wait_s):
            raise PlannerUnavailable(
                f"arm planner action {self.pick_place_name} is not available "
                f"(waited {self.server_wait_s:g} s)"
            )
        goal = self._arm_goal(query, execute)
        timeout_s = self.arm_execute_timeout_s if execute else self.arm_timeout_s
        self.arm.send_goal(goal)
        parameter = "arm_execute_timeout_s" if execute else "arm_timeout_s"
        if not self._wait_for_result(self.arm, self.pick_place_name, timeout_s, parameter):
            self.arm.cancel_goal()
            raise PlannerUnavailable(
                f"arm planner action {self.pick_place_name} gave no answer within {timeout_s:g} s"
            )
        status, result = self.arm.get_state(), self.arm.get_result()
        if result is None or status not in (GoalStatus.SUCCEEDED, GoalStatus.ABORTED):
            raise PlannerUnavailable(
                f"arm planner action {self.pick_place_name} ended the goal without a plan "
                f"(status {status}: {self.arm.get_goal_status_text()!r})"
            )
        return result

    def _check_arm(self, query):
        result = self._run_arm(query, execute=False)
        if result.success:
            points = result.trajectory.points
            duration_s = points[-1].time_from_start.to_sec() if points else 0.0
            return GeometricCheckResult(True, "", duration_s)
        reason = result.reason or "arm planning failed"
        if result.message:
            reason = f"{reason}: {result.message}"
        return GeometricCheckResult(False, reason, 0.0)

    # -- execution -----------------------------------------------------------------------

    def _execute(self, query):
        if isinstance(query, NoMotion):
            return GeometricCheckResult(True, "no motion", 0.0)
        if isinstance(query, NavigationQuery):
            return self._execute_navigation(query)
        if isinstance(query, ArmQuery):
            return self._execute_arm(query)
        raise TypeError(f"unknown query {query!r}")

    def _on_joint_states(self, msg):
        for name, position in zip(msg.name, msg.position):
            if name.startswith("arm_") and name.endswith("_joint"):
                self._arm_positions[name] = position

    def _arm_is_at(self, configuration, tolerance_rad=0.01):
        names = [f"arm_{i}_joint" for i in range(1, 7)]
        if not all(n in self._arm_positions for n in names):
            return False
        return all(
            abs(self._arm_positions[n] - q) <= tolerance_rad for n, q in zip(names, configuration)
        )

    def _stow_arm(self, query):
        """Fold the arm into the travel configuration before the base moves; None or a reason.

        After a place the arm hangs just above the tower; a turning base would sweep it
        through the blocks.
        """
        if not self.travel_configuration:
            return None
        if self._arm_is_at(self.named_configuration(self.travel_configuration)):
            return None  # already there: no motion to send
        # the state's blocks and the known obstacles, in the world frame (the arm planner
        # looks up where the robot stands)
        boxes = [
            CollisionBox(box.id, pose_stamped(self.global_frame, box.pose), Vector3(*box.size_m))
            for box in query.obstacles
        ]
        return self._move_arm_to(self.travel_configuration, boxes)

    def _move_arm_to(self, name, boxes):
        """The arm into the named configuration through arm_planner/move_to; None or a reason."""
        if not wait_until_connected(self.move_arm, self.server_wait_s):
            raise PlannerUnavailable(
                f"arm planner action {self.move_to_name} is not available "
                f"(waited {self.server_wait_s:g} s)"
            )
        goal = MoveArmToGoal(name=name, execute=True)
        goal.world_blocks = boxes
        self.move_arm.send_goal(goal)
        if not self._wait_for_result(
            self.move_arm, self.move_to_name, self.arm_execute_timeout_s, "arm_execute_timeout_s"
        ):
            self.move_arm.cancel_goal()
            return (
                f"arm not stowed: no answer from {self.move_to_name} within "
                f"{self.arm_execute_timeout_s:g} s"
            )
        result = self.move_arm.get_result()
        if result is None or not result.success:
            why = f"{result.reason}: {result.message}" if result is not None else "no result"
            return f"arm not stowed in {name!r}: {why}"
        return None

    def _execute_navigation(self, query):
        collision = self._arm_at_goal_collision(query)
        if collision is not None:  # not driven: the arm would arrive in the tower
            return GeometricCheckResult(False, collision, 0.0)
        stow_failure = self._stow_arm(query)
        if stow_failure is not None:
            return GeometricCheckResult(False, stow_failure, 0.0)
        self._publish_known_objects(query.obstacles)
        goal = MoveBaseGoal(
            target_pose=pose_stamped(self.global_frame, query.goal, rospy.Time.now())
        )
        self.nav_goal_pub.publish(goal.target_pose)
        if not wait_until_connected(self.move_base, self.server_wait_s):
            raise PlannerUnavailable(
                f"navigation action {self.move_base_name} is not available "
                f"(waited {self.server_wait_s:g} s)"
            )
        start = rospy.Time.now()
        self.move_base.send_goal(goal)
        if not self._wait_for_result(
            self.move_base, self.move_base_name, self.move_timeout_s, "move_timeout_s"
        ):
            self.move_base.cancel_goal()
            return GeometricCheckResult(
                False,
                f"move_base did not arrive at {format_term(query.goal_atom)} within "
                f"{self.move_timeout_s:g} s",
                0.0,
            )
        status = self.move_base.get_state()
        seconds = (rospy.Time.now() - start).to_sec()
        if status == GoalStatus.SUCCEEDED:
            return GeometricCheckResult(True, "reached", seconds)
        text = self.move_base.get_goal_status_text() or "no reason given"
        return GeometricCheckResult(
            False,
            f"move_base {_STATUS_NAMES.get(status, status)}: {text} "
            f"(goal {format_term(query.goal_atom)})",
            0.0,
        )

    def _execute_arm(self, query):
        start = rospy.Time.now()
        result = self._run_arm(query, execute=True)
        seconds = (rospy.Time.now() - start).to_sec()
        if result.success:
            return GeometricCheckResult(
                True, "held" if query.operation == PICK else "released", seconds
            )
        reason = result.reason or "execution_failed"
        if result.message:
            reason = f"{reason}: {result.message}"
        return GeometricCheckResult(False, reason, 0.0)


# The atoms of a shoring state and their arities (the planner's domain); a state with another
# atom, or one of these with other arguments, is refused like a malformed action.
STATE_ATOMS = {
    "position": 3,
    "possiblePos": 3,
    "block": 4,
    "free": 2,
    "direction": 2,
    "possibleDir": 1,
    "constructing": 1,
    "done": 1,
}


def checked_atoms(atoms):
    """``atoms``, or DispatchError naming the first that is no atom of a shoring state."""
    for atom in atoms:
        name = atom[0]
        if name not in STATE_ATOMS:
            raise DispatchError(
                f"malformed state: unknown atom {format_term(atom)} "
                f"(known: {', '.join(sorted(STATE_ATOMS))})"
            )
        if len(atom) - 1 != STATE_ATOMS[name]:
            raise DispatchError(
                f"malformed state: {format_term(atom)}: {name} takes {STATE_ATOMS[name]} "
                f"arguments, got {len(atom) - 1}"
            )
        if any(isinstance(arg, str) and not arg for arg in atom[1:]):
            raise DispatchError(f"malformed state: {format_term(atom)} has an empty argument")
    return atoms


def _server_seen(client):
    """True once ``client`` has heard its action server's status and the server listens to its
    goals; never blocks (wait_for_server() waits in ROS time, which stands still before the
    simulator's first /clock)."""
    action_client = client.action_client
    return (
        action_client.last_status_msg is not None
        and action_client.pub_goal.get_num_connections() > 0
    )


def _number(params, name, default, low, high, unit):
    value = params.get(name, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
        raise DispatcherConfigError(
            f"~{name}: a finite number of {unit} in [{low:g}, {high:g}], got {value!r}"
        )
    return float(value)


def _positive(params, name, default):
    value = params.get(name, default)
    try:
        value = float(value)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise DispatcherConfigError(
            f"~{name}: a finite number of seconds > 0, got {params.get(name)!r}"
        )
    return value


def main():
    rospy.init_node("dispatcher")
    try:
        node = DispatcherNode.from_parameters()
    except ValueError as error:  # a bad world file or parameter: say which, then stop
        rospy.logfatal("dispatcher: %s", error)
        raise SystemExit(2) from None
    node.start()
    rospy.spin()
