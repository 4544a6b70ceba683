"""world_model node: the current abstract state, its tf2 frames and rviz markers.

Parameters (private):
  ~world_file (str)              world description YAML; or ~world (dict) with the same schema
  ~initial_state (list of str)   atoms; default: every block on the heap, the robot nowhere
  ~publish_rate_hz (float, 10)   rate of the moving block frames (markers: latched, on change)
  ~gripper_frame (str, gripper_tcp)  parent of a grasped block's frame
Publishes: tf_static (every fixed frame), tf (block_<name> frames), ~markers
(visualization_msgs/MarkerArray), ~state (shoring_msgs/AbstractState, latched).
Services: ~set_state (shoring_msgs/SetAbstractState), ~get_state (shoring_msgs/GetAbstractState).
"""

import math
import threading

import rospy
import tf2_ros
from shoring_common.ros.conversions import atom_to_msg, msg_to_atoms
from shoring_common.terms import TermSyntaxError, format_term, parse_atom
from shoring_common.yamldoc import load_from_parameters
from visualization_msgs.msg import MarkerArray

from shoring_msgs.msg import AbstractState
from shoring_msgs.srv import (
    GetAbstractState,
    GetAbstractStateResponse,
    SetAbstractState,
    SetAbstractStateResponse,
)

from ..grounding import Grounding, GroundingError
from ..world import WorldFileError, load_world, load_world_text
from .messages import block_transforms, markers, static_transforms


class WorldModelConfigError(ValueError):
    """A parameter is missing or wrong; the message names it."""


def load_world_from_parameters(params):
    world = load_from_parameters(
        params, "world", load_world, load_world_text, WorldModelConfigError
    )
    if world is None:
        raise WorldModelConfigError("set ~world_file (a world YAML) or ~world (the same inline)")
    return world


def initial_atoms(params, world):
    texts = params.get("initial_state")
    if texts is None:
        return [("block", b, "heap", 0, 0) for b in world.blocks]
    if not isinstance(texts, list):
        raise WorldModelConfigError(f"~initial_state: a list of atoms, got {texts!r}")
    try:
        return [parse_atom(str(t)) for t in texts]
    except TermSyntaxError as error:
        raise WorldModelConfigError(f"~initial_state: {error}") from None


def publish_rate_hz(params):
    """~publish_rate_hz: a number (not a string or bool), finite, in [0.01, 1000] Hz."""
    value = params.get("publish_rate_hz", 10.0)
    rate = value if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan
    if not 0.01 <= rate <= 1000.0:
        raise WorldModelConfigError(
            f"~publish_rate_hz: a finite number in [0.01, 1000], got {value!r}"
        )
    return float(rate)


class WorldModelNode:
    def __init__(self, params):
        world = load_world_from_parameters(params)
        gripper_frame = params.get("gripper_frame", "gripper_tcp")
        if not isinstance(gripper_frame, str) or not gripper_frame:
            raise WorldModelConfigError(f"~gripper_frame: a frame name, got {gripper_frame!r}")
        rate_hz = publish_rate_hz(params)
        self.grounding = Grounding(world, gripper_frame)
        self._lock = threading.Lock()
        self.atoms = initial_atoms(params, world)
        try:
            self.grounded = self.grounding.ground_state(self.atoms)
        except GroundingError as error:
            raise WorldModelConfigError(f"~initial_state: {error}") from None
        self.static_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.broadcaster = tf2_ros.TransformBroadcaster()
        self.marker_pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        self.state_pub = rospy.Publisher("~state", AbstractState, queue_size=1, latch=True)
        self.set_srv = rospy.Service("~set_state", SetAbstractState, self._on_set_state)
        self.get_srv = rospy.Service("~get_state", GetAbstractState, self._on_get_state)
        self.period = rospy.Duration(1.0 / rate_hz)
        self._last_block_stamp = rospy.Time(0)
        with self._lock:
            self._render(self.grounded)

    @classmethod
    def from_parameters(cls):
        return cls(rospy.get_param("~", {}))

    def start(self):
        self.static_broadcaster.sendTransform(static_transforms(self.grounding, rospy.Time.now()))
        rospy.loginfo(
            "world_model: %d fixed frames under %s; %d blocks",
            len(self.grounding.frames),
            self.grounding.world.frame,
            len(self.grounding.world.blocks),
        )
        self._publish_state()
        self.timer = rospy.Timer(self.period, self._tick)

    def _tick(self, _event):
        """Re-send the block frames with a fresh stamp; the markers change only with the state."""
        stamp = rospy.Time.now()
        # A timer on simulated time can fire twice within one /clock step (it catches up after a
        # jump); the same stamp twice would make every tf2 listener warn TF_REPEATED_DATA.
        if stamp <= self._last_block_stamp:
            return
        self._last_block_stamp = stamp
        with self._lock:
            transforms = self._block_transforms
        for transform in transforms:
            transform.header.stamp = stamp
        self.broadcaster.sendTransform(transforms)

    def _render(self, grounded):
        """Build the block frames and markers of a state once (called with the lock held)."""
        self._block_transforms = block_transforms(self.grounding, grounded, rospy.Time(0))
        # Stamp 0: rviz draws the markers with the latest transforms; latched, sent on change.
        self.marker_pub.publish(
            MarkerArray(markers=markers(self.grounding, grounded, rospy.Time(0)))
        )

    def _publish_state(self):
        with self._lock:
            atoms = list(self.atoms)
        self.state_pub.publish(AbstractState(atoms=[atom_to_msg(a) for a in atoms]))

    def _on_set_state(self, request):
        atoms = msg_to_atoms(request.state)
        try:
            grounded = self.grounding.ground_state(atoms)
        except GroundingError as error:
            rospy.logwarn("world_model: refused a state: %s", error)
            return SetAbstractStateResponse(success=False, message=str(error))
        with self._lock:
            self.atoms, self.grounded = atoms, grounded
            self._render(grounded)
        self._publish_state()
        robot = format_term(grounded.robot_atom) if grounded.robot_atom else "nowhere"
        message = f"{len(grounded.blocks)} blocks, robot at {robot}"
        rospy.loginfo("world_model: new state: %s", message)
        return SetAbstractStateResponse(success=True, message=message)

    def _on_get_state(self, _request):
        with self._lock:
            atoms = list(self.atoms)
        return GetAbstractStateResponse(state=AbstractState(atoms=[atom_to_msg(a) for a in atoms]))


def main():
    rospy.init_node("world_model")
    try:
        node = WorldModelNode.from_parameters()
    except (WorldModelConfigError, WorldFileError) as error:
        rospy.logfatal("world_model: %s", error)
        raise SystemExit(2) from None
    node.start()
    rospy.spin()
