"""The geometric dispatcher's logic (thesis 5.3.1): which geometric query answers an action.

ROS-free: from a planner state (atoms) and a ground action (a tuple) to one of

- :class:`NavigationQuery`: a 2D plan from the robot's grounded pose to the target robot
  position (moveTo), with the blocks as obstacle boxes in the world frame, and
  :class:`ArmAtGoal`, the arm as it drives (with the block the state puts in the gripper)
  checked against the blocks and obstacles seen from the goal;
- :class:`ArmQuery`: a pick (grabFromHeap) or place (putFirst, putParallel) of a block, its
  pose and the other blocks expressed in the robot frame of the state's robot position
  (T_robot^-1 * T_block: the robot is assumed to stand there, nothing is measured);
- :class:`NoMotion`: an action without geometry (finishLevel).

A state or action that cannot be grounded raises :class:`DispatchError` with the reason.
"""

import math
from dataclasses import dataclass

from shoring_common.terms import format_term

from .grounding import HERE, GroundingError
from .transforms import Pose, inverse, transform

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
class ArmAtGoal:
    """The arm at a moveTo's goal: whether the robot, standing there with the arm in the
    configuration it drives in, touches a block or an obstacle (a held block in transport
    reaches beyond the base's footprint, which is all that navigation checks)."""

    robot_frame: str  # the goal's robot position frame, standing for base_link
    held_block: str | None  # the block in the gripper, None when it is empty
    block_size_m: tuple
    world_blocks: tuple  # Box in the goal's robot frame: every block lying on tower or heap
    obstacles: tuple = ()  # known obstacles, Box in the goal's robot frame


@dataclass(frozen=True)
class NavigationQuery:
    start: Pose  # robot base in the world frame
    goal: Pose
    start_atom: tuple
    goal_atom: tuple
    obstacles: tuple  # Box in the world frame
    arm_at_goal: ArmAtGoal | None = None


@dataclass(frozen=True)
class ArmQuery:
    operation: str  # PICK or PLACE
    block: str
    robot_frame: str  # the robot position frame that stands for base_link
    block_pose: Pose  # block centre in the robot frame
    block_size_m: tuple
    world_blocks: tuple  # Box in the robot frame, the target block excluded
    obstacles: tuple = ()  # known obstacles, Box in the robot frame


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


def known_obstacles(entries, source="~known_obstacles"):
    """Boxes standing on the floor, from a list of {name, x, y, yaw, size_m} (a scenario's
    ``obstacles:``): the environment the geometric planner knows beside the map.
    """
    if entries is None:
        return ()
    if not isinstance(entries, list):
        raise DispatchError(f"{source}: a list of obstacles expected, got {entries!r}")
    boxes = []
    for i, entry in enumerate(entries):
        where = f"{source}[{i}]"
        if not isinstance(entry, dict):
            raise DispatchError(f"{where}: a mapping {{name, x, y, yaw, size_m}} expected")
        extra = set(entry) - {"name", "x", "y", "yaw", "size_m"}
        if extra:
            raise DispatchError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        values = {}
        for key in ("x", "y", "yaw"):
            value = entry.get(key, 0.0 if key == "yaw" else None)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not math.isfinite(value)
            ):
                raise DispatchError(f"{where}: key {key!r} must be a finite number, got {value!r}")
            values[key] = float(value)
        size = entry.get("size_m")
        if (
            not isinstance(size, list)
            or len(size) != 3
            or not all(
                isinstance(v, int | float)
                and not isinstance(v, bool)
                and math.isfinite(v)
                and v > 0
                for v in size
            )
        ):
            raise DispatchError(
                f"{where}: key 'size_m' must be three finite sizes > 0, got {size!r}"
            )
        name = str(entry.get("name", f"obstacle_{i}"))
        pose = Pose(transform(values["x"], values["y"], size[2] / 2.0, values["yaw"]))
        boxes.append(Box(name, pose, tuple(float(v) for v in size)))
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


def _move_to(grounding, grounded, action, obstacles=()):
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
    held = sorted(n for n, p in grounded.blocks.items() if p.where == "gripper")
    goal_matrix = grounding.world_matrix(goal_frame)
    to_goal = inverse(goal_matrix)
    return NavigationQuery(
        start=start,
        goal=grounding.pose(goal_frame),
        start_atom=grounded.robot_atom,
        goal_atom=goal_atom,
        obstacles=block_boxes(grounding, grounded) + tuple(obstacles),
        arm_at_goal=ArmAtGoal(
            robot_frame=goal_frame,
            held_block=held[0] if held else None,
            block_size_m=block_size_m(grounding),
            world_blocks=block_boxes(grounding, grounded, relative_to=goal_matrix),
            obstacles=tuple(Box(b.id, Pose(to_goal @ b.pose.matrix), b.size_m) for b in obstacles),
        ),
    )


def _arm(grounding, grounded, action, operation, block, block_world_matrix, obstacles=()):
    robot_frame = _robot(grounding, grounded, action)
    robot_matrix = grounding.world_matrix(robot_frame)
    to_robot = inverse(robot_matrix)
    return ArmQuery(
        operation=operation,
        block=block,
        robot_frame=robot_frame,
        block_pose=Pose(inverse(robot_matrix) @ block_world_matrix),
        block_size_m=block_size_m(grounding),
        world_blocks=block_boxes(grounding, grounded, exclude=(block,), relative_to=robot_matrix),
        obstacles=tuple(Box(b.id, Pose(to_robot @ b.pose.matrix), b.size_m) for b in obstacles),
    )


def _grab(grounding, grounded, action, obstacles=()):
    _arity(action, 1)
    block = action[1]
    placement = grounded.blocks.get(block)
    if placement is None or placement.where != "heap":
        raise DispatchError(f"{format_term(action)}: the state has no block({block},heap,0,0)")
    return _arm(grounding, grounded, action, PICK, block, placement.pose.matrix, obstacles)


def _put(grounding, grounded, action, level_index, obstacles=()):
    block = action[1]
    level = _integer(action, level_index, "the level")
    slot = _integer(action, level_index + 1, "the slot")
    direction = action[level_index + 2]
    placement = grounded.blocks.get(block)
    if placement is None or placement.where != "gripper":
        raise DispatchError(f"{format_term(action)}: the state has no block({block},grab,0,0)")
    slot_atom = ("tpos", grounding.world.tower.name, level, direction, slot)
    target = grounding.world_matrix(grounding.frame_of(slot_atom))
    return _arm(grounding, grounded, action, PLACE, block, target, obstacles)


def _put_first(grounding, grounded, action, obstacles=()):
    _arity(action, 4)
    return _put(grounding, grounded, action, 2, obstacles)


def _put_parallel(grounding, grounded, action, obstacles=()):
    _arity(action, 5)
    return _put(grounding, grounded, action, 3, obstacles)


def _finish_level(_grounding, _grounded, action, _obstacles=()):
    _arity(action, 1)
    return NoMotion("no geometry")


_DISPATCH = {
    "moveTo": _move_to,
    "grabFromHeap": _grab,
    "putFirst": _put_first,
    "putParallel": _put_parallel,
    "finishLevel": _finish_level,
}


def geometric_query(grounding, atoms, action, robot_pose=None, obstacles=()):
    """The query that decides whether ``action`` is feasible in the state ``atoms``.

    ``robot_pose`` (a Pose in the world frame) is where the robot measurably stands; it is used
    only when the state's robot position is :data:`~shoring_grounding.grounding.HERE`.
    ``obstacles`` (Box in the world frame, :func:`known_obstacles`) join the blocks of the
    state as obstacles of navigation and of the arm.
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
        return handler(grounding, grounded, action, obstacles)
    except GroundingError as error:
        raise DispatchError(f"{format_term(action)}: {error}") from None


def path_length_m(points):
    """Length of a polyline of (x, y) points in metres."""
    return sum(math.hypot(bx - ax, by - ay) for (ax, ay), (bx, by) in zip(points, points[1:]))


# shoring_nav's move_base: the parameters that bound its failures and recoveries, and their
# defaults there (shoring_nav/src/move_base_config.cpp).
MOVE_BASE_RECOVERY_DEFAULTS = {
    "planner_patience": 5.0,
    "controller_patience": 15.0,
    "oscillation_timeout": 0.0,
    "recovery_time_limit_s": 30.0,
    "backout_distance_m": 0.0,
}


@dataclass(frozen=True)
class RecoveryBudget:
    """How long move_base can spend failing and recovering before it aborts a goal."""

    seconds: float
    recoveries: int  # recovery behaviours it runs, in move_base's order
    detection_s: float  # longest until one failure is declared (planning, then control)
    recovery_limit_s: float  # longest a rotation or back-out runs

    def describe(self):
        return (
            f"{self.recoveries} recovery behaviours, each after a failure declared within "
            f"{self.detection_s:g} s (planner_patience + the longer of controller_patience and "
            f"oscillation_timeout), rotations and back-outs up to {self.recovery_limit_s:g} s "
            "(recovery_time_limit_s), then one more failure before the abort"
        )


def move_base_recovery_budget(params, where="move_base"):
    """The RecoveryBudget of shoring_nav's move_base with parameters ``params`` (a dict, its
    private namespace; missing keys take move_base's defaults). DispatchError names a bad one.

    Its recovery sequence (conservative reset, back-out, rotation, aggressive reset, back-out,
    rotation; back-outs only with backout_distance_m > 0, rotations only with
    clearing_rotation_allowed) runs once per goal (the index is reset only by a new goal); each
    behaviour follows a declared failure, the abort follows one more. Driving time comes on top.
    """
    params = params if isinstance(params, dict) else {}
    values = {}
    for name, default in MOVE_BASE_RECOVERY_DEFAULTS.items():
        value = params.get(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise DispatchError(f"{where}/{name}: a number expected, got {value!r}")
        if not (math.isfinite(value) and 0.0 <= value <= 1e6):
            raise DispatchError(f"{where}/{name}: a finite number in [0, 1e6], got {value!r}")
        values[name] = float(value)
    flags = {}
    for name in ("recovery_behavior_enabled", "clearing_rotation_allowed"):
        value = params.get(name, True)
        if not isinstance(value, bool):
            raise DispatchError(f"{where}/{name}: true or false expected, got {value!r}")
        flags[name] = value
    detection_s = values["planner_patience"] + max(
        values["controller_patience"], values["oscillation_timeout"]
    )
    moving = 0  # back-outs and rotations: they run up to recovery_time_limit_s
    resets = 0
    if flags["recovery_behavior_enabled"]:
        resets = 2
        if values["backout_distance_m"] > 0.0:
            moving += 2
        if flags["clearing_rotation_allowed"]:
            moving += 2
    recoveries = resets + moving
    seconds = (recoveries + 1) * detection_s + moving * values["recovery_time_limit_s"]
    return RecoveryBudget(seconds, recoveries, detection_s, values["recovery_time_limit_s"])
