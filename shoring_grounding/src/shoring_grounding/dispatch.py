"""The geometric dispatcher's logic (thesis 5.3.1): which geometric query answers an action.

ROS-free: from a planner state (atoms) and a ground action (a tuple) to one of

- :class:`NavigationQuery`: a 2D plan from the robot's grounded pose to the target robot
  position (moveTo), with the blocks as obstacle boxes in the world frame;
- :class:`ArmQuery`: a pick (grabFromHeap) or place (putFirst, putParallel) of a block, its
  pose and the other blocks expressed in the robot frame of the state's robot position
  (T_robot^-1 * T_block: the robot is assumed to stand there, nothing is measured);
- :class:`NoMotion`: an action without geometry (finishLevel).

A state or action that cannot be grounded raises :class:`DispatchError` with the reason.
"""

import math
from dataclasses import dataclass

from shoring_task_planner.terms import format_term

from .grounding import HERE, GroundingError
from .transforms import Pose, inverse

PICK = "pick"
PLACE = "place"


class DispatchError(ValueError):
    """The action cannot be turned into a geometric query; the message says why."""


@dataclass(frozen=True)
class Box:
    """A block as a box: ``pose`` of its centre (in the query's frame), edge lengths in m."""

    id: str
    pose: Pose
    size_m: tuple


@dataclass(frozen=True)
class NavigationQuery:
    start: Pose  # robot base in the world frame
    goal: Pose
    start_atom: tuple
    goal_atom: tuple
    obstacles: tuple  # Box in the world frame


@dataclass(frozen=True)
class ArmQuery:
    operation: str  # PICK or PLACE
    block: str
    robot_frame: str  # the robot position frame that stands for base_link
    block_pose: Pose  # block centre in the robot frame
    block_size_m: tuple
    world_blocks: tuple  # Box in the robot frame, the target block excluded


@dataclass(frozen=True)
class NoMotion:
    reason: str


def block_size_m(grounding):
    """Edge lengths of a block along its frame's x (width), y (length), z (height)."""
    world = grounding.world
    return (world.block_width_m, world.block_length_m, world.block_height_m)


def block_boxes(grounding, grounded_state, exclude=(), relative_to=None):
    """The blocks of a grounded state that lie somewhere (tower or heap) as boxes.

    In the world frame, or in the frame whose world matrix is ``relative_to``. Blocks in the
    gripper have no pose of their own and are left out, as are the names in ``exclude``.
    """
    size = block_size_m(grounding)
    to_frame = inverse(relative_to) if relative_to is not None else None
    boxes = []
    for name, placement in sorted(grounded_state.blocks.items()):
        if placement.pose is None or name in exclude:
            continue
        matrix = placement.pose.matrix if to_frame is None else to_frame @ placement.pose.matrix
        boxes.append(Box(f"block_{name}", Pose(matrix), size))
    return tuple(boxes)


def _arity(action, count):
    if len(action) != count + 1:
        raise DispatchError(
            f"{format_term(action)}: {action[0]} takes {count} arguments, got {len(action) - 1}"
        )


def _integer(action, index, what):
    value = action[index]
    if not isinstance(value, int):
        raise DispatchError(f"{format_term(action)}: {what} must be an integer, got {value!r}")
    return value


def _robot(grounding, grounded, action):
    if grounded.robot_atom == HERE:
        raise DispatchError(
            f"{format_term(action)}: the robot stands at no named position "
            f"({format_term(HERE)}); only a moveTo can start there"
        )
    if grounded.robot_atom is None:
        raise DispatchError(
            f"{format_term(action)}: the state has no robot position (no position(AREA,OBJ,N) "
            "atom), so the robot cannot be grounded"
        )
    return grounding.robot_frame_of(grounded.robot_atom)


def _move_to(grounding, grounded, action):
    _arity(action, 3)
    goal_atom = ("position", *action[1:])
    goal_frame = grounding.robot_frame_of(goal_atom)
    if grounded.robot_atom == HERE:
        if grounded.robot is None:
            raise DispatchError(
                f"{format_term(action)}: the robot stands at no named position and its "
                "measured pose is not known"
            )
        start = grounded.robot
    else:
        start = grounding.pose(_robot(grounding, grounded, action))
    return NavigationQuery(
        start=start,
        goal=grounding.pose(goal_frame),
        start_atom=grounded.robot_atom,
        goal_atom=goal_atom,
        obstacles=block_boxes(grounding, grounded),
    )


def _arm(grounding, grounded, action, operation, block, block_world_matrix):
    robot_frame = _robot(grounding, grounded, action)
    robot_matrix = grounding.world_matrix(robot_frame)
    return ArmQuery(
        operation=operation,
        block=block,
        robot_frame=robot_frame,
        block_pose=Pose(inverse(robot_matrix) @ block_world_matrix),
        block_size_m=block_size_m(grounding),
        world_blocks=block_boxes(grounding, grounded, exclude=(block,), relative_to=robot_matrix),
    )


def _grab(grounding, grounded, action):
    _arity(action, 1)
    block = action[1]
    placement = grounded.blocks.get(block)
    if placement is None or placement.where != "heap":
        raise DispatchError(f"{format_term(action)}: the state has no block({block},heap,0,0)")
    return _arm(grounding, grounded, action, PICK, block, placement.pose.matrix)


def _put(grounding, grounded, action, level_index):
    block = action[1]
    level = _integer(action, level_index, "the level")
    slot = _integer(action, level_index + 1, "the slot")
    direction = action[level_index + 2]
    placement = grounded.blocks.get(block)
    if placement is None or placement.where != "gripper":
        raise DispatchError(f"{format_term(action)}: the state has no block({block},grab,0,0)")
    slot_atom = ("tpos", grounding.world.tower.name, level, direction, slot)
    target = grounding.world_matrix(grounding.frame_of(slot_atom))
    return _arm(grounding, grounded, action, PLACE, block, target)


def _put_first(grounding, grounded, action):
    _arity(action, 4)
    return _put(grounding, grounded, action, 2)


def _put_parallel(grounding, grounded, action):
    _arity(action, 5)
    return _put(grounding, grounded, action, 3)


def _finish_level(_grounding, _grounded, action):
    _arity(action, 1)
    return NoMotion("no geometry")


_DISPATCH = {
    "moveTo": _move_to,
    "grabFromHeap": _grab,
    "putFirst": _put_first,
    "putParallel": _put_parallel,
    "finishLevel": _finish_level,
}


def geometric_query(grounding, atoms, action, robot_pose=None):
    """The query that decides whether ``action`` is feasible in the state ``atoms``.

    ``robot_pose`` (a Pose in the world frame) is where the robot measurably stands; it is used
    only when the state's robot position is :data:`~shoring_grounding.grounding.HERE`.
    """
    handler = _DISPATCH.get(action[0])
    if handler is None:
        raise DispatchError(
            f"{format_term(action)}: unknown action {action[0]!r} (known: {', '.join(_DISPATCH)})"
        )
    try:
        here = HERE in atoms
        grounded = grounding.ground_state([a for a in atoms if a != HERE])
        if here:
            if grounded.robot_atom is not None:
                raise DispatchError(
                    f"{format_term(action)}: two robot positions: {format_term(HERE)} "
                    f"and {format_term(grounded.robot_atom)}"
                )
            grounded.robot_atom, grounded.robot = HERE, robot_pose
        return handler(grounding, grounded, action)
    except GroundingError as error:
        raise DispatchError(f"{format_term(action)}: {error}") from None


def path_length_m(points):
    """Length of a polyline of (x, y) points in metres."""
    return sum(math.hypot(bx - ax, by - ay) for (ax, ay), (bx, by) in zip(points, points[1:]))
