"""The shoring_sim node: a :class:`~shoring_sim.world.SimWorld` behind the drivers' interfaces.

The main thread steps the world and publishes; ROS callbacks (cmd_vel, action goals, services)
hand their work to it under one lock and, where the real driver blocks (gripper moves,
settling), wait until the stepping thread has finished it in simulated time. See the README
for every topic, service, action and parameter.
"""

import logging
import math
import os
import sys
import tempfile
import threading
import time
import warnings

import actionlib
import numpy as np
import rospy
import rospy.impl.simtime
import rospy.rostime
from geometry_msgs.msg import Point, Pose, Quaternion, TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, LaserScan
from std_srvs.srv import Trigger, TriggerResponse
from tf2_msgs.msg import TFMessage

from shoring_grounding.transforms import matrix_of, quaternion_of
from shoring_msgs.msg import (
    BlockCheck,
    BlockStates,
    FollowJointTrajectoryAction,
    FollowJointTrajectoryFeedback,
    FollowJointTrajectoryResult,
)
from shoring_msgs.srv import (
    CheckTower,
    CheckTowerResponse,
    Render,
    RenderResponse,
    Settle,
    SettleResponse,
)
from shoring_sim import checks
from shoring_sim.base import BaseLimits, OdomDrift
from shoring_sim.bullet import pybullet
from shoring_sim.gripper import GripperLimits
from shoring_sim.png import write_png
from shoring_sim.scenario import ScenarioError, load_scenario
from shoring_sim.trajectory import (
    OLD_HEADER_TIMESTAMP,
    GoalRejected,
    TrajectoryDefaults,
    TrajectoryGoal,
    TrajectoryPoint,
)
from shoring_sim.world import LaserParams, SimWorld, WorldParams

EXIT_BAD_INPUT = 2
SLEEP_MIN_S = 0.004  # with a real-time factor, the stepping loop sleeps once this far ahead
WAIT_WALL_S = 120.0  # a service gives up waiting for the stepping thread after this long


class ParameterError(ValueError):
    """A node parameter out of range; the message names it."""


class _RosLogHandler(logging.Handler):
    def emit(self, record):
        text = self.format(record)
        if record.levelno >= logging.ERROR:
            rospy.logerr(text)
        elif record.levelno >= logging.WARNING:
            rospy.logwarn(text)
        else:
            rospy.loginfo(text)


def _number(name, default, minimum=None, maximum=None, exclusive=False):
    value = rospy.get_param(name, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"parameter {name} must be a finite number, got {value!r}")
    low_bad = minimum is not None and (value <= minimum if exclusive else value < minimum)
    if low_bad or (maximum is not None and value > maximum):
        relation = "(" if exclusive else "["
        raise ParameterError(
            f"parameter {name} must be in {relation}{minimum}, {maximum}], got {value!r}"
        )
    return float(value)


def next_multiple(now_s, period_s):
    """The first multiple of ``period_s`` after ``now_s`` (computed afresh, not summed up)."""
    return (math.floor((now_s + 1e-9) / period_s) + 1) * period_s


def sim_time(seconds):
    """``seconds`` as a rospy.Time rounded to the nanosecond. ``Time.from_sec`` truncates, so
    stamps 40 ms apart came out 1 ns short now and then, and robot_state_publisher, which
    publishes a joint_states message only a whole period after the last one, dropped it."""
    return rospy.Time(0, round(seconds * 1e9))


def map_to_odom(truth, odom):
    """(x, y, yaw) of odom in map, from the base's true pose in map and its pose in odom."""
    yaw = truth[2] - odom[2]
    c, s = math.cos(yaw), math.sin(yaw)
    x = truth[0] - (c * odom[0] - s * odom[1])
    y = truth[1] - (s * odom[0] + c * odom[1])
    return x, y, math.atan2(math.sin(yaw), math.cos(yaw))


def sync_publisher(name, data_class):
    """A publisher that writes each message to its subscribers' sockets in the calling thread.

    rospy's queued publishers hand every message for every subscriber to a writer thread and
    then yield the processor (``time.sleep(0)`` in ``QueuedConnection.write_data``): at the
    mission's ~1,250 deliveries per simulated second that hand-over was a third of the node's
    CPU (py-spy). A loopback socket takes a message at once; only a subscriber that stops
    reading altogether would hold the stepping thread back (once its socket buffer is full).
    """
    with warnings.catch_warnings():  # queue_size=None is rospy's synchronous mode, on purpose
        warnings.simplefilter("ignore", SyntaxWarning)
        return rospy.Publisher(name, data_class, queue_size=None)


def _pose_msg(matrix):
    q = quaternion_of(matrix)
    return Pose(Point(*matrix[:3, 3]), Quaternion(*q))


def _yaw_quaternion(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def world_params():
    """WorldParams from the private parameters (every number checked, named when wrong)."""
    base = BaseLimits(
        wheel_radius_m=_number("~wheel_radius_m", 0.1, 0.0, 1.0, exclusive=True),
        track_width_m=_number("~track_width_m", 0.5, 0.0, 5.0, exclusive=True),
        max_wheel_speed_rad_s=_number("~max_wheel_speed_rad_s", 12.0, 0.0, 100.0, True),
        max_linear_accel_m_s2=_number("~max_linear_accel_m_s2", 2.5, 0.0, 100.0, True),
        max_angular_accel_rad_s2=_number("~max_angular_accel_rad_s2", 3.2, 0.0, 100.0, True),
        cmd_timeout_s=_number("~cmd_timeout_s", 0.5, 0.0, 60.0, True),
    )
    drift = OdomDrift(
        linear_scale_error=_number("~odom_linear_scale_error", 0.0, -0.5, 0.5),
        angular_scale_error=_number("~odom_angular_scale_error", 0.0, -0.5, 0.5),
        linear_noise_m_per_m=_number("~odom_linear_noise_m_per_m", 0.0, 0.0, 1.0),
        angular_noise_rad_per_rad=_number("~odom_angular_noise_rad_per_rad", 0.0, 0.0, 1.0),
    )
    laser = LaserParams(
        range_max_m=_number("~laser_range_max_m", 20.0, 0.1, 100.0),
        noise_std_m=_number("~laser_noise_std_m", 0.0, 0.0, 1.0),
    )
    grip = GripperLimits(
        open_width_m=_number("~gripper_open_width_m", 0.110, 0.0, 0.110, True),
        closed_width_m=_number("~gripper_closed_width_m", 0.050, 0.0, 0.110),
        speed_m_s=_number("~gripper_speed_m_s", 0.050, 0.0, 1.0, True),
        grip_force_n=_number("~grip_force_n", 60.0, 0.0, 80.0, True),
    )
    tolerances = TrajectoryDefaults(
        path_tolerance_rad=_number("~path_tolerance_rad", -1.0, -1.0, 10.0),
        goal_tolerance_rad=_number("~goal_tolerance_rad", 0.01, 0.0, 10.0, True),
        goal_time_tolerance_s=_number("~goal_time_tolerance_s", 0.5, 0.0, 600.0),
    )
    arm_start = rospy.get_param("~arm_start_rad", [0.0] * 6)
    if not (
        isinstance(arm_start, list)
        and len(arm_start) == 6
        and all(isinstance(v, (int, float)) and math.isfinite(v) for v in arm_start)
    ):
        raise ParameterError(f"parameter ~arm_start_rad must be 6 finite angles, got {arm_start!r}")
    iterations = rospy.get_param("~solver_iterations", 50)
    if (
        isinstance(iterations, bool)
        or not isinstance(iterations, int)
        or not 1 <= iterations <= 1000
    ):
        raise ParameterError(
            f"parameter ~solver_iterations must be an integer in [1, 1000], got {iterations!r}"
        )
    rest_linear_m_s = 0.005  # the settle check's linear speed at rest
    return WorldParams(
        time_step_s=_number("~time_step_s", 0.005, 0.0, 0.05, exclusive=True),
        solver_iterations=iterations,
        block_sleep_threshold_m_s=_number(
            "~block_sleep_threshold_m_s", rest_linear_m_s, 0.0, rest_linear_m_s
        ),
        rest_linear_m_s=rest_linear_m_s,
        block_mass_kg=_number("~block_mass_kg", 3.0, 0.0, 100.0, exclusive=True),
        block_friction=_number("~block_friction", 0.6, 0.0, 5.0, exclusive=True),
        wall_height_m=_number("~wall_height_m", 1.0, 0.0, 10.0, exclusive=True),
        arm_start_rad=tuple(float(v) for v in arm_start),
        seed=int(_number("~seed", 0, 0, 2**31)),
        laser=laser,
        base=base,
        drift=drift,
        gripper=grip,
        trajectory=tolerances,
    )


class _Wait:
    """A request the stepping thread completes: ``check()`` each step until it is done."""

    def __init__(self, check):
        self.check = check
        self.event = threading.Event()
        self.result = None


class SimNode:
    def __init__(self):
        self.drivers = rospy.get_param("~drivers", "direct")
        if self.drivers not in ("direct", "can"):
            raise ParameterError(
                f"parameter ~drivers must be 'direct' or 'can', got {self.drivers!r}"
            )
        path = rospy.get_param("~scenario", "")
        if not path:
            raise ParameterError("parameter ~scenario (path of a scenario YAML) is not set")
        self.scenario = load_scenario(path)
        urdf = self._urdf_file()
        try:
            self.world = SimWorld(self.scenario, urdf, world_params())
        except pybullet.error as error:  # a file Bullet cannot read as a robot
            raise ParameterError(f"the robot's URDF {urdf}: {error}") from None
        self.rtf = _number("~real_time_factor", 1.0, 0.0, 1000.0)
        dt = self.world.params.time_step_s
        rate = 1.0 / dt
        self.periods = {
            "scan": 1.0 / _number("~scan_rate_hz", 25.0, 0.0, rate, exclusive=True),
            "joints": 1.0 / _number("~joint_states_rate_hz", 50.0, 0.0, rate, exclusive=True),
            "odom": 1.0 / _number("~odom_rate_hz", 50.0, 0.0, rate, exclusive=True),
            "blocks": 1.0 / _number("~blocks_rate_hz", 10.0, 0.0, rate, exclusive=True),
            # 40 Hz: /clock goes to every node (11 in the mission), and a 20 Hz controller
            # (move_base) or 10 Hz timer sees its period as whole ticks; the CAN drivers'
            # update timers run on ROS time: with them, /clock at every step
            "clock": 1.0
            / _number(
                "~clock_rate_hz", rate if self.drivers == "can" else 40.0, 0.0, rate, exclusive=True
            ),
        }
        self.next_at = dict.fromkeys(self.periods, 0.0)
        self.settle_timeout_s = _number("~settle_timeout_s", 10.0, 0.0, 3600.0, exclusive=True)
        self.rest_s = _number("~settle_rest_s", 0.2, 0.0, 60.0)
        self.position_tolerance_m = _number("~position_tolerance_m", 0.02, 0.0, 10.0, True)
        self.yaw_tolerance_rad = _number("~yaw_tolerance_rad", math.radians(3.0), 0.0, 4.0, True)
        self.use_sim_time = bool(rospy.get_param("/use_sim_time", False))
        self.publish_clock = bool(rospy.get_param("~publish_clock", True))
        self.publish_map_odom = bool(rospy.get_param("~publish_map_odom", False))
        self.frames = {k: rospy.get_param(f"~{k}_frame", k) for k in ("map", "odom")} | {
            "base": rospy.get_param("~base_frame", "base_link")
        }
        self.lock = threading.Lock()
        self.waits = []
        self.goal_count = 0
        self.fail_goals = {f.goal_index for f in self.scenario.faults if f.type == "arm_goal_fails"}
        self.active_goal = None  # (goal handle, TrajectoryRun)
        self.part_told = None  # drivers:=can: the part the simulated gripper was told about
        self.world.follow_drivers = self.drivers == "can"
        self._wire()
        self._own_clock()

    @staticmethod
    def _urdf_file():
        given = rospy.get_param("~urdf_file", "")
        if given:
            # Bullet aborts the process (bad_alloc) on a directory and says no more than
            # "Cannot load URDF file" on a missing one: both are checked here first.
            if not isinstance(given, str) or not os.path.isfile(given):
                raise ParameterError(
                    f"parameter ~urdf_file is {given!r}: not a file (missing or a directory)"
                )
            return given
        text = rospy.get_param("robot_description", "")
        if not text:
            raise ParameterError("neither ~urdf_file nor robot_description is set")
        handle, name = tempfile.mkstemp(prefix="shoring_sim_", suffix=".urdf")
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        return name

    # -- wiring ----------------------------------------------------------------------------

    def _wire(self):
        self.clock_pub = sync_publisher("/clock", Clock)
        self.odom_pub = sync_publisher("odom", Odometry)
        self.truth_pub = sync_publisher("sim/ground_truth", Odometry)
        self.scan_pub = sync_publisher("scan", LaserScan)
        self.joints_pub = sync_publisher("joint_states", JointState)
        self.blocks_pub = sync_publisher("sim/blocks", BlockStates)
        self.tf_pub = sync_publisher("/tf", TFMessage)
        self._messages()
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=10)
        self.services = []
        if self.drivers == "direct":
            self.services = [
                rospy.Service(f"gripper_driver/{kind}", Trigger, self._gripper_handler(kind))
                for kind in ("open", "close", "grasp", "stop", "home")
            ]
        else:  # the CAN drivers offer the arm and the gripper; Bullet follows their positions
            rospy.Subscriber("joint_states", JointState, self._on_driver_joints, queue_size=20)
            self.part_services = {
                kind: rospy.ServiceProxy(f"gripper_driver/sim/{kind}_part", Trigger)
                for kind in ("insert", "remove")
            }
        self.services += [
            rospy.Service("~settle", Settle, self._on_settle),
            rospy.Service("~check_tower", CheckTower, self._on_check_tower),
            rospy.Service("~render", Render, self._on_render),
        ]
        self.fault_subs = []
        for fault in self.scenario.faults:
            if fault.type == "obstacle_appears":
                self.fault_subs.append(
                    rospy.Subscriber(
                        fault.trigger_topic, rospy.AnyMsg, self._fault_trigger(fault), queue_size=1
                    )
                )
        if self.drivers != "direct":
            return
        self.server = actionlib.ActionServer(
            "arm_driver/follow_joint_trajectory",
            FollowJointTrajectoryAction,
            self._on_goal,
            self._on_cancel,
            auto_start=False,
        )
        self.server.start()

    def _messages(self):
        """The messages sent again and again, built once: each step fills in what changes."""
        self.clock_msg = Clock()
        self.odom_msgs = {}
        for key, frame in (("odom", self.frames["odom"]), ("truth", self.frames["map"])):
            msg = Odometry()
            msg.header.frame_id = frame
            msg.child_frame_id = self.frames["base"]
            for i in (0, 7, 35):
                msg.pose.covariance[i] = msg.twist.covariance[i] = 0.01
            for i in (14, 21, 28):
                msg.pose.covariance[i] = msg.twist.covariance[i] = 1e6
            self.odom_msgs[key] = msg
        self.tf_msg = TFMessage([self._transform(self.frames["odom"], self.frames["base"])])
        if self.publish_map_odom:
            self.tf_msg.transforms.append(self._transform(self.frames["map"], self.frames["odom"]))
        laser = self.world.params.laser
        scan = LaserScan()
        scan.header.frame_id = "laser_link"
        scan.angle_min = laser.angle_min_rad
        scan.angle_increment = laser.angle_increment_rad
        scan.angle_max = laser.angle_min_rad + laser.angle_increment_rad * (laser.beams - 1)
        scan.scan_time = self.periods["scan"]
        scan.time_increment = 0.0
        scan.range_min = laser.range_min_m
        scan.range_max = laser.range_max_m
        self.scan_msg = scan
        self.joints_msg = JointState()

    def _own_clock(self):
        """This node makes the simulated time: rospy's own /clock subscriber (every node with
        /use_sim_time has one) is dropped, and the node's ROS time is set from the world at each
        step instead of from its own /clock messages coming back over TCP."""
        self.set_time = None
        if not (self.use_sim_time and self.publish_clock):
            return  # wall time, or another node's /clock
        sub = getattr(rospy.impl.simtime, "_clock_sub", None)
        setter = getattr(rospy.rostime, "_set_rostime", None)
        if sub is None or setter is None:
            return  # another rospy: keep listening to our own clock
        sub.unregister()
        rospy.impl.simtime._clock_sub = None
        self.set_time = setter
        setter(sim_time(self.world.time_s))

    def stamp(self):
        if self.use_sim_time:
            return sim_time(self.world.time_s)
        return rospy.Time.now()

    # -- callbacks -------------------------------------------------------------------------

    def _on_cmd_vel(self, msg):
        with self.lock:
            self.world.command_velocity(msg.linear.x, msg.angular.z)

    def _on_driver_joints(self, msg):
        if "arm_1_joint" not in msg.name and "gripper_finger_left_joint" not in msg.name:
            return  # e.g. the wheels this node publishes itself
        positions = dict(zip(msg.name, msg.position))
        with self.lock:
            self.world.follow_arm(positions)
            if "gripper_finger_left_joint" in positions:
                self.world.follow_fingers(positions["gripper_finger_left_joint"])

    def _tell_gripper(self, part):
        """drivers:=can: tell the simulated gripper whether a part is between its fingers."""
        kind = "insert" if part else "remove"

        def call():
            try:
                self.part_services[kind].wait_for_service(10.0)
                self.part_services[kind]()
                rospy.loginfo("shoring_sim: told the gripper: %s part (%s)", kind, part or "-")
            except (rospy.ServiceException, rospy.ROSException) as error:
                rospy.logwarn("shoring_sim: gripper_driver/sim/%s_part failed: %s", kind, error)

        threading.Thread(target=call, daemon=True).start()

    def _wait(self, check, wall_s=WAIT_WALL_S):
        """Registers a check run after every step; blocks until it returns non-None."""
        wait = _Wait(check)
        with self.lock:
            result = check()
            if result is not None:
                return result
            self.waits.append(wait)
        if not wait.event.wait(wall_s):
            with self.lock:
                if wait in self.waits:
                    self.waits.remove(wait)
            return None
        return wait.result

    def _gripper_handler(self, kind):
        def handle(_request):
            with self.lock:
                command = self.world.start_gripper(kind)
            done = self._wait(lambda: command if command.done else None)
            if done is None:
                return TriggerResponse(False, f"{kind} failed: the simulation did not finish it")
            rospy.loginfo("gripper_driver: %s: %s", kind, command.message)
            return TriggerResponse(command.success, command.message)

        return handle

    def _fault_trigger(self, fault):
        fired = []

        def trigger(_msg):
            with self.lock:
                if fired:
                    return
                fired.append(True)
                rospy.logwarn(
                    "fault: obstacle %s appears (first message on %s)",
                    fault.obstacle.name,
                    fault.trigger_topic,
                )
                self.world.add_obstacle(fault.obstacle)

        return trigger

    def _settle(self, timeout_s):
        """Steps until the blocks rest for ~settle_rest_s or timeout_s passes (sim time)."""
        with self.lock:
            start = self.world.time_s
        state = {"since": None}

        def check():
            now = self.world.time_s
            if self.world.blocks_at_rest():
                state["since"] = state["since"] if state["since"] is not None else now
                if now - state["since"] >= self.rest_s:
                    return True, now - start
            else:
                state["since"] = None
            if now - start >= timeout_s:
                return False, now - start
            return None

        wall = WAIT_WALL_S + (timeout_s / self.rtf if self.rtf > 0 else 0.0)
        return self._wait(check, wall)

    def _on_settle(self, request):
        if not (math.isfinite(request.timeout_s) and request.timeout_s >= 0):
            text = f"timeout_s must be >= 0, got {request.timeout_s}"
            return SettleResponse(False, 0.0, [], text)
        outcome = self._settle(request.timeout_s or self.settle_timeout_s)
        if outcome is None:
            return SettleResponse(False, 0.0, [], "the simulation did not answer in time")
        settled, stepped = outcome
        with self.lock:
            results = [
                checks.check_block(n, m, None, 0.0, 0.0)
                for n, m in self.world.block_matrices().items()
            ]
        message = "settled" if settled else f"still moving after {stepped:.2f} s"
        return SettleResponse(settled, stepped, [self._check_msg(r) for r in results], message)

    @staticmethod
    def _check_msg(result):
        return BlockCheck(
            name=result.name,
            pose=_pose_msg(result.matrix),
            distance_m=result.distance_m,
            yaw_error_rad=result.yaw_error_rad,
            tilt_rad=result.tilt_rad,
            fell=result.fell,
        )

    def _on_check_tower(self, request):
        def refuse(text):
            return CheckTowerResponse(False, False, [], text)

        if len(request.names) != len(request.expected_poses):
            return refuse(
                f"{len(request.names)} names but {len(request.expected_poses)} expected poses"
            )
        unknown = [n for n in request.names if n not in self.world.blocks]
        if unknown:
            known = ", ".join(self.world.blocks)
            return refuse(f"unknown block {unknown[0]!r} (the world has {known})")
        expected = {}
        for name, pose in zip(request.names, request.expected_poses):
            p, q = pose.position, pose.orientation
            values = [p.x, p.y, p.z, q.x, q.y, q.z, q.w]
            norm = math.sqrt(q.x**2 + q.y**2 + q.z**2 + q.w**2)
            if not all(math.isfinite(v) for v in values) or not 0.5 < norm < 1.5:
                return refuse(f"expected pose of {name} is not finite or its quaternion not unit")
            unit = (q.x / norm, q.y / norm, q.z / norm, q.w / norm)
            expected[name] = matrix_of((p.x, p.y, p.z), unit)
        for field, value in (
            ("position_tolerance_m", request.position_tolerance_m),
            ("yaw_tolerance_rad", request.yaw_tolerance_rad),
            ("timeout_s", request.timeout_s),
        ):
            if not (math.isfinite(value) and value >= 0):
                return refuse(f"{field} must be finite and >= 0, got {value}")
        pos_tol = request.position_tolerance_m or self.position_tolerance_m
        yaw_tol = request.yaw_tolerance_rad or self.yaw_tolerance_rad
        outcome = self._settle(request.timeout_s or self.settle_timeout_s)
        if outcome is None:
            return refuse("the simulation did not answer in time")
        settled = outcome[0]
        with self.lock:
            results = [
                checks.check_block(n, self.world.block_matrix(n), expected[n], pos_tol, yaw_tol)
                for n in request.names
            ]
        message = "" if settled else "the blocks did not come to rest; "
        bad = next((r for r in results if not r.within), None)
        if bad is not None:
            why = (
                f"tilted {math.degrees(bad.tilt_rad):.1f} deg"
                if bad.tilt_rad > checks.TILT_FELL_RAD
                else f"{bad.distance_m * 1000:.1f} mm and "
                f"{math.degrees(bad.yaw_error_rad):.1f} deg "
                f"from its expected pose (tolerances {pos_tol * 1000:.1f} mm, "
                f"{math.degrees(yaw_tol):.1f} deg)"
            )
            message += f"block {bad.name} {'fell' if bad.fell else 'is off'}: {why}"
        ok = settled and bad is None
        if ok:
            message = f"{len(results)} blocks in place"
        return CheckTowerResponse(ok, settled, [self._check_msg(r) for r in results], message)

    def _on_render(self, request):
        width, height = request.width or 640, request.height or 480
        if not (8 <= width <= 4096 and 8 <= height <= 4096):
            return RenderResponse(False, f"image size {width} x {height} out of 8..4096", "")
        if not request.path:
            return RenderResponse(False, "path is empty: name the PNG file to write", "")
        folder = os.path.dirname(os.path.abspath(request.path))
        if not os.path.isdir(folder):
            return RenderResponse(False, f"folder {folder} does not exist", "")
        with self.lock:
            try:
                if request.camera:
                    eye, target, up = self.world.named_camera(request.camera)
                else:
                    eye = np.array([request.eye.x, request.eye.y, request.eye.z])
                    target = np.array([request.target.x, request.target.y, request.target.z])
                    if not (np.all(np.isfinite(eye)) and np.all(np.isfinite(target))) or (
                        np.linalg.norm(eye - target) < 1e-6
                    ):
                        return RenderResponse(False, "eye and target must be finite and apart", "")
                    up = np.array([0.0, 0.0, 1.0])
                    if np.linalg.norm(np.cross(target - eye, up)) < 1e-6:
                        up = np.array([1.0, 0.0, 0.0])  # looking straight down or up
            except KeyError as error:
                return RenderResponse(False, str(error.args[0]), "")
            image = self.world.render(eye, target, up, width, height)
        try:
            write_png(request.path, image)
        except OSError as error:
            return RenderResponse(False, f"cannot write {request.path}: {error.strerror}", "")
        return RenderResponse(True, f"{width} x {height} PNG", request.path)

    def _on_goal(self, handle):
        goal = handle.get_goal()
        result = FollowJointTrajectoryResult()
        with self.lock:
            self.goal_count += 1
            index = self.goal_count
            points = [
                TrajectoryPoint(list(p.positions), list(p.velocities), p.time_from_start.to_sec())
                for p in goal.trajectory.points
            ]
            g = TrajectoryGoal(
                list(goal.trajectory.joint_names),
                points,
                {t.name: t.position for t in goal.path_tolerance},
                {t.name: t.position for t in goal.goal_tolerance},
                goal.goal_time_tolerance.to_sec(),
            )
            stamp = goal.trajectory.header.stamp
            if not stamp.is_zero():
                now = self.stamp().to_sec()
                end_s = points[-1].time_from_start_s if points else 0.0
                delay_s = stamp.to_sec() - now
                if delay_s + end_s < 0:
                    result.error_code = OLD_HEADER_TIMESTAMP
                    result.error_string = (
                        f"the trajectory ended {-(delay_s + end_s):f} s ago "
                        "(header.stamp is too old)"
                    )
                    handle.set_rejected(result, result.error_string)
                    return
                g.start_s = self.world.time_s + delay_s
            fail_at = None
            if index in self.fail_goals and points:
                fail_at = max(0.0, points[-1].time_from_start_s / 2)
                rospy.logwarn("fault: trajectory goal %d will abort (arm_goal_fails)", index)
            try:
                run = self.world.start_trajectory(g, fail_at)
            except GoalRejected as error:
                result.error_code = error.code
                result.error_string = error.message
                rospy.logwarn("arm_driver: trajectory rejected: %s", error.message)
                handle.set_rejected(result, error.message)
                return
            if self.active_goal is not None:
                preempted = FollowJointTrajectoryResult(error_string="preempted by a new goal")
                self.active_goal[0].set_canceled(preempted, preempted.error_string)
            handle.set_accepted()
            self.active_goal = (handle, run)

    def _on_cancel(self, handle):
        with self.lock:
            if self.active_goal is None or self.active_goal[0] != handle:
                return
            self.world.cancel_trajectory(self.active_goal[1])
            result = FollowJointTrajectoryResult(
                error_string="canceled; the arm holds its position"
            )
            handle.set_canceled(result, result.error_string)
            self.active_goal = None

    # -- stepping and publishing -------------------------------------------------------------

    def _update_goal(self, stamp, feedback):
        handle, run = self.active_goal
        if run.phase == run.ACTIVE:
            if feedback and run.desired:
                fb = FollowJointTrajectoryFeedback()
                fb.header.stamp = stamp
                fb.joint_names = list(run.goal.joint_names)
                fb.desired.positions = run.desired
                fb.desired.velocities = run.desired_velocity
                fb.actual.positions = run.actual
                fb.error.positions = run.error
                t = rospy.Duration.from_sec(max(0.0, run.time_s))
                fb.desired.time_from_start = fb.actual.time_from_start = t
                fb.error.time_from_start = t
                handle.publish_feedback(fb)
            return
        result = FollowJointTrajectoryResult(error_code=run.error_code, error_string=run.message)
        if run.phase == run.SUCCEEDED:
            handle.set_succeeded(result)
        elif run.phase == run.ABORTED:
            rospy.logerr("arm_driver: trajectory aborted: %s", run.message)
            handle.set_aborted(result, run.message)
        else:
            handle.set_canceled(result, run.message)
        self.active_goal = None

    def _due(self, name, now):
        """True at the first step at or after each multiple of the topic's period, so that
        topics with related rates (odom and tf at 50 Hz, scan at 25 Hz) share their stamps."""
        if now + 1e-9 < self.next_at[name]:
            return False
        self.next_at[name] = next_multiple(now, self.periods[name])
        return True

    def step_once(self):
        with self.lock:
            self.world.step()
            now = self.world.time_s
            stamp = self.stamp()
            for wait in list(self.waits):
                result = wait.check()
                if result is not None:
                    wait.result = result
                    self.waits.remove(wait)
                    wait.event.set()
            due = {name: self._due(name, now) for name in self.periods}
            if due["clock"] and self.set_time is not None:
                # the node's own ROS time ticks with the /clock it publishes (setting it wakes
                # every thread sleeping on ROS time, so not at every step)
                self.set_time(sim_time(now))
            if self.active_goal is not None:
                self._update_goal(stamp, due["joints"])
            # what nobody listens to is neither computed nor sent
            due["joints"] &= self.joints_pub.get_num_connections() > 0
            due["scan"] &= self.scan_pub.get_num_connections() > 0
            due["blocks"] &= self.blocks_pub.get_num_connections() > 0
            base = self.world.base
            truth, odom, wheels = base.pose, base.odom, base.twist()
            joints = self.world.joint_state(arm=self.drivers == "direct") if due["joints"] else None
            part = self.world.part if self.drivers == "can" else None
            ranges = self.world.scan() if due["scan"] else None
            blocks = self.world.block_matrices() if due["blocks"] else None
        if self.drivers == "can" and part != self.part_told:
            self.part_told = part
            self._tell_gripper(part)
        if self.publish_clock and due["clock"]:
            self.clock_msg.clock = sim_time(now)
            self.clock_pub.publish(self.clock_msg)
        if due["odom"]:
            self._publish_odom(stamp, truth, odom, wheels)
        if joints is not None:
            msg = self.joints_msg
            msg.name, msg.position, msg.velocity, msg.effort = joints
            msg.header.stamp = stamp
            self.joints_pub.publish(msg)
        if ranges is not None:
            self._publish_scan(stamp, ranges)
        if blocks is not None:
            msg = BlockStates(names=list(blocks), poses=[_pose_msg(m) for m in blocks.values()])
            msg.header.stamp = stamp
            msg.header.frame_id = self.frames["map"]
            self.blocks_pub.publish(msg)
        return now

    def _publish_odom(self, stamp, truth, odom, twist):
        for pose, key, pub in ((odom, "odom", self.odom_pub), (truth, "truth", self.truth_pub)):
            if pub.get_num_connections() == 0:
                continue
            msg = self.odom_msgs[key]
            msg.header.stamp = stamp
            msg.pose.pose.position = Point(pose[0], pose[1], 0.0)
            msg.pose.pose.orientation = _yaw_quaternion(pose[2])
            msg.twist.twist.linear.x, msg.twist.twist.angular.z = twist
            pub.publish(msg)
        if self.tf_pub.get_num_connections() == 0:
            return
        # one tf message per instant with every frame the node sends
        poses = [odom] + ([map_to_odom(truth, odom)] if self.publish_map_odom else [])
        for t, pose in zip(self.tf_msg.transforms, poses):
            t.header.stamp = stamp
            t.transform.translation.x, t.transform.translation.y = pose[0], pose[1]
            t.transform.rotation = _yaw_quaternion(pose[2])
        self.tf_pub.publish(self.tf_msg)

    @staticmethod
    def _transform(parent, child):
        t = TransformStamped()
        t.header.frame_id = parent
        t.child_frame_id = child
        t.transform.rotation.w = 1.0
        return t

    def _publish_scan(self, stamp, ranges):
        msg = self.scan_msg
        msg.header.stamp = stamp
        msg.ranges = ranges.tolist()
        self.scan_pub.publish(msg)

    def spin(self):
        wall_start, sim_start = time.monotonic(), self.world.time_s
        rospy.loginfo(
            "shoring_sim: %s, %d wall boxes, %d blocks, real-time factor %g",
            self.scenario.source,
            len(self.world.wall_boxes),
            len(self.world.blocks),
            self.rtf,
        )
        while not rospy.is_shutdown():
            now = self.step_once()
            if self.rtf > 0:
                ahead = (now - sim_start) / self.rtf - (time.monotonic() - wall_start)
                if ahead > SLEEP_MIN_S:  # a few steps ahead: one sleep, not one per step
                    time.sleep(ahead)
                elif ahead < -1.0:  # fell behind by more than a second: do not rush to catch up
                    wall_start, sim_start = time.monotonic(), now


def main():
    rospy.init_node("shoring_sim")
    handler = _RosLogHandler()
    logging.getLogger("shoring_sim").addHandler(handler)
    logging.getLogger("shoring_sim").setLevel(logging.INFO)
    try:
        node = SimNode()
    except (ScenarioError, ParameterError, ValueError) as error:
        rospy.logfatal("shoring_sim: %s", error)
        sys.exit(EXIT_BAD_INPUT)
    profile = os.environ.get("SHORING_SIM_PROFILE", "")
    if not profile:
        node.spin()
        return
    # SHORING_SIM_PROFILE=FILE: cProfile of the stepping thread, written when the node ends
    import cProfile

    profiler = cProfile.Profile()
    profiler.enable()
    try:
        node.spin()
    finally:
        profiler.disable()
        profiler.dump_stats(profile)
