"""Abstract positions to poses (thesis 4.3, eq. 4.28-4.50), and measured poses back to positions.

The frame tree::

    world -> tower_area -> t1 -> t1_l{level}_{east|north}_{n}   tower slots, tpos(t1,l,d,n)
                              -> mpos_t1_{n}                    robot positions, mpos(t1,n)
          -> heap_area  -> h1 -> h1_slot_{n}                   heap slots, hpos(h1,n)
                                  -> mpos_{block}_{i}          robot positions at a heap block

Conventions (where the thesis leaves them open):

- A block frame sits at the block's centre; its x axis runs across the block's width, its y
  axis along its length (size [width, length, height], eq. 4.34). Level l has its centre at
  z = (l - 1/2) * height.
- Direction 1 of the planner is East (blocks at x offsets, yaw 0), direction 2 is North
  (y offsets, yaw pi/2). With k blocks per level, slot n sits at the offset
  (L - W)/2 - (n - 1) (L - W)/(k - 1): for k = 2 that is +-(L - W)/2, the thesis's 0.25 m.
- Robot position n of M sits at the standoff on a circle around the tower, at the angle
  2 pi (n - 1) / M from the tower's x axis, facing the tower (REP 103: x forward); position 1
  faces slot 1 of direction 1, position 3 slot 2, as the planner's rule of 6.1 assumes.
- The end-effector (``gripper_tcp``) points down with its x axis across the block, the
  direction in which the fingers close: eq. 4.50's q = (x 1, y 0, z 0, w 0) when the block
  lies across the robot, rotated about the vertical by the block's yaw otherwise.
"""

import math
from dataclasses import dataclass, field

import numpy as np
from shoring_common.terms import TermSyntaxError, format_term, parse_atom

from .transforms import Pose, compose, inverse, normalize_angle, rotation_x, transform, yaw_of

DIRECTION_NAMES = {1: "east", 2: "north"}

#: The robot stands at no position the grounding can name ("where it is now"), e.g. after a
#: move that did not arrive. The executor puts it in an observed state; the dispatcher plans a
#: moveTo from it with the measured pose, and no grab or put matches it in the planner.
HERE = ("position", "here", "robot", 0)
DIRECTION_IDS = {"east": 1, "north": 2, 1: 1, 2: 2, "1": 1, "2": 2}


class GroundingError(ValueError):
    """An atom, frame or state that cannot be grounded; the message says why."""


def direction_id(value):
    try:
        return DIRECTION_IDS[value.lower() if isinstance(value, str) else value]
    except (KeyError, AttributeError):
        raise GroundingError(f"unknown direction {value!r} (east or 1, north or 2)") from None


@dataclass(frozen=True)
class BlockPlacement:
    """Where a block is: on the tower, on the heap or in the gripper (pose None)."""

    block: str
    where: str  # "tower", "heap" or "gripper"
    frame: str  # the slot frame it occupies (tower or heap), or the gripper frame
    pose: Pose | None  # in the world frame; None while in the gripper


@dataclass
class GroundedState:
    robot_atom: tuple | None = None
    robot: Pose | None = None
    blocks: dict[str, BlockPlacement] = field(default_factory=dict)
    heap: Pose | None = None
    directions: dict[int, int] = field(default_factory=dict)


class Grounding:
    """The poses of a :class:`~shoring_grounding.world.World`. Immutable after construction."""

    def __init__(self, world, gripper_frame="gripper_tcp"):
        self.world = world
        self.gripper_frame = gripper_frame
        self.frames = {}  # name -> (parent, local 4x4)
        self._build_frames()

    # -- local transforms (each a child in its parent, eq. 4.37) ---------------------------

    def slot_offset_m(self, n):
        k = self.world.tower.blocks_per_level
        if not 1 <= n <= k:
            raise GroundingError(f"slot {n} does not exist: a level has {k} slots")
        if k == 1:
            return 0.0
        spread = self.world.block_length_m - self.world.block_width_m
        return spread / 2 - (n - 1) * spread / (k - 1)

    def level_height_m(self, level):
        """Eq. 4.35: z of the centre of a block on ``level`` (1-based)."""
        return (level - 0.5) * self.world.block_height_m

    def tower_slot(self, level, direction, n):
        """Eq. 4.34-4.36: the block frame of tpos(t1, level, direction, n) in the t1 frame."""
        if level < 1:
            raise GroundingError(f"level {level} does not exist: levels start at 1")
        offset, z = self.slot_offset_m(n), self.level_height_m(level)
        if direction_id(direction) == 1:
            return transform(offset, 0.0, z, 0.0)
        return transform(0.0, offset, z, math.pi / 2)

    def _robot_around(self, n, count, standoff_m):
        if not 1 <= n <= count:
            raise GroundingError(f"robot position {n} does not exist: there are {count}")
        angle = 2.0 * math.pi * (n - 1) / count
        yaw = angle + math.pi if self.world.tower.robot_faces_tower else angle
        return transform(standoff_m * math.cos(angle), standoff_m * math.sin(angle), 0.0, yaw)

    def tower_robot_position(self, n):
        """Eq. 4.41-4.42: the robot frame of mpos(t1, n) in the t1 frame."""
        tower = self.world.tower
        return self._robot_around(n, tower.robot_positions, tower.standoff_m)

    def heap_slot(self, index):
        """Heap slot ``index`` (1-based) in the h1 frame; blocks lie on the floor."""
        slots = self.world.heap.slots
        if not 1 <= index <= len(slots):
            raise GroundingError(f"heap slot {index} does not exist: there are {len(slots)}")
        x, y, yaw = slots[index - 1]
        return transform(x, y, self.world.block_height_m / 2, yaw)

    def heap_robot_position(self, i):
        """Robot position i around a heap block, in the block's heap-slot frame (z on the floor)."""
        heap = self.world.heap
        local = self._robot_around(i, heap.grab_positions, heap.standoff_m)
        local[2, 3] = -self.world.block_height_m / 2
        return local

    # -- frame names --------------------------------------------------------------------

    def tower_slot_frame(self, level, direction, n):
        return f"{self.world.tower.name}_l{level}_{DIRECTION_NAMES[direction_id(direction)]}_{n}"

    def tower_robot_frame(self, n):
        return f"mpos_{self.world.tower.name}_{n}"

    def heap_slot_frame(self, index):
        return f"{self.world.heap.name}_slot_{index}"

    def heap_robot_frame(self, block, i):
        return f"mpos_{block}_{i}"

    @staticmethod
    def block_frame(block):
        return f"block_{block}"

    def _build_frames(self):
        world, tower, heap = self.world, self.world.tower, self.world.heap
        for area in world.areas.values():
            self._add_frame(
                area.name, world.frame, transform(area.pose[0], area.pose[1], 0.0, area.pose[2])
            )
        self._add_frame(
            tower.name, tower.area, transform(tower.pose[0], tower.pose[1], 0.0, tower.pose[2])
        )
        self._add_frame(
            heap.name, heap.area, transform(heap.pose[0], heap.pose[1], 0.0, heap.pose[2])
        )
        for level in range(1, tower.max_levels + 1):
            for direction in (1, 2):
                for n in range(1, tower.blocks_per_level + 1):
                    frame = self.tower_slot_frame(level, direction, n)
                    self._add_frame(frame, tower.name, self.tower_slot(level, direction, n))
        for n in range(1, tower.robot_positions + 1):
            self._add_frame(self.tower_robot_frame(n), tower.name, self.tower_robot_position(n))
        for index in range(1, len(heap.slots) + 1):
            self._add_frame(self.heap_slot_frame(index), heap.name, self.heap_slot(index))
        for block in world.blocks:
            slot = self.heap_slot_frame(world.heap_slot_of(block) + 1)
            for i in range(1, heap.grab_positions + 1):
                self._add_frame(self.heap_robot_frame(block, i), slot, self.heap_robot_position(i))

    def _add_frame(self, name, parent, local):
        """One frame of the tree; a name used twice (or the fixed frame's) would make a cycle."""
        if name == self.world.frame or name in self.frames:
            raise GroundingError(
                f"frame name {name!r} is used twice (by the world's frames and areas, the tower,"
                " the heap and their slot and robot-position frames); rename one of them"
            )
        self.frames[name] = (parent, local)

    # -- poses in the world ----------------------------------------------------------------

    def world_matrix(self, frame):
        """T_world_frame: the chain of eq. 4.30 from the fixed frame down to ``frame``."""
        chain = []
        while frame != self.world.frame:
            if frame not in self.frames:
                raise GroundingError(f"unknown frame {frame!r}")
            if len(chain) > len(self.frames):
                raise GroundingError(f"the frames above {frame!r} form a cycle")
            parent, local = self.frames[frame]
            chain.append(local)
            frame = parent
        return compose(*reversed(chain))

    def pose(self, frame, relative_to=None):
        """The pose of ``frame`` in the fixed frame, or in the frame ``relative_to``."""
        matrix = self.world_matrix(frame)
        if relative_to is not None:
            matrix = inverse(self.world_matrix(relative_to)) @ matrix
        return Pose(matrix)

    # -- end effector (eq. 4.46-4.50) ------------------------------------------------------

    def end_effector_pose(self, robot_frame, block_world_matrix):
        """The tool pose that grasps (or places) a block, in the robot frame ``robot_frame``.

        Position: T_robot^-1 * T_block * p_grasp, with p_grasp the block's centre raised by the
        gripper's grasp offset (eq. 4.47). (The thesis prints eq. 4.46 as T_block * T_robot^-1;
        for its example, pure translations, both give the same numbers, but only
        T_robot^-1 * T_block expresses the block in the robot frame when either is rotated.)
        Orientation: pointing down, fingers across the block (eq. 4.50 generalised).
        """
        in_robot = inverse(self.world_matrix(robot_frame)) @ block_world_matrix
        grasp = in_robot @ transform(0.0, 0.0, self.world.grasp_height_offset_m, 0.0)
        yaw = normalize_angle(yaw_of(in_robot))
        if yaw > math.pi / 2:  # the gripper is symmetric: turn the wrist the short way
            yaw -= math.pi
        elif yaw <= -math.pi / 2:
            yaw += math.pi
        tool = transform(grasp[0, 3], grasp[1, 3], grasp[2, 3], yaw) @ rotation_x(math.pi)
        return Pose(tool)

    # -- atoms -------------------------------------------------------------------------------

    def robot_frame_of(self, atom):
        """Frame of a robot position atom: position(tower,n,N), position(heap,B,N), mpos(O,N)."""
        if atom[0] == "position" and len(atom) == 4:
            area, obj, n = atom[1], atom[2], atom[3]
            if area == "tower":
                return self._checked(self.tower_robot_frame(n), atom)
            if area == "heap":
                return self._checked(self.heap_robot_frame(obj, n), atom)
        if atom[0] == "mpos" and len(atom) == 3:
            if atom[1] == self.world.tower.name:
                return self._checked(self.tower_robot_frame(atom[2]), atom)
            return self._checked(self.heap_robot_frame(atom[1], atom[2]), atom)
        raise GroundingError(f"{format_term(atom)} is not a robot position")

    def _checked(self, frame, atom):
        if frame not in self.frames:
            raise GroundingError(f"{format_term(atom)} names no position of this world ({frame})")
        return frame

    def frame_of(self, atom, directions=None):
        """The frame an atom stands for (tpos, hpos, mpos, position, block on tower or heap).

        ``directions`` maps level -> planner direction for block(B,tower,L,P); without it,
        levels alternate from direction 1 (East) at level 1.
        """
        name = atom[0]
        if name in ("position", "mpos"):
            return self.robot_frame_of(atom)
        if name == "tpos" and len(atom) == 5:
            if atom[1] != self.world.tower.name:
                raise GroundingError(
                    f"unknown tower {atom[1]!r} (this world has {self.world.tower.name})"
                )
            return self._checked(self.tower_slot_frame(atom[2], atom[3], atom[4]), atom)
        if name == "hpos" and len(atom) == 3:
            if atom[1] != self.world.heap.name:
                raise GroundingError(
                    f"unknown heap {atom[1]!r} (this world has {self.world.heap.name})"
                )
            return self._checked(self.heap_slot_frame(atom[2]), atom)
        if name == "block" and len(atom) == 5:
            block, where, level, slot = atom[1:]
            if where == "tower":
                direction = (directions or {}).get(level, 1 if level % 2 else 2)
                return self._checked(self.tower_slot_frame(level, direction, slot), atom)
            if where == "heap":
                if block not in self.world.blocks:
                    raise GroundingError(f"unknown block {block!r}")
                return self.heap_slot_frame(self.world.heap_slot_of(block) + 1)
            if where == "grab":
                return self.gripper_frame
        raise GroundingError(f"{format_term(atom)} is no position that can be grounded")

    def resolve(self, text, directions=None):
        """A frame name or an atom's text -> frame name."""
        if text in self.frames or text == self.world.frame:
            return text
        try:
            atom = parse_atom(text)
        except TermSyntaxError as error:
            raise GroundingError(
                f"{text!r} is neither a frame of this world nor an atom: {error}"
            ) from None
        if len(atom) == 1:
            raise GroundingError(f"{text!r} is neither a frame of this world nor a position atom")
        return self.frame_of(atom, directions)

    # -- the abstract state ------------------------------------------------------------------

    def ground_state(self, atoms):
        """Poses of every block, the robot and the heap for a planner state (atoms)."""
        state = GroundedState(heap=self.pose(self.world.heap.name))
        for atom in atoms:
            if atom[0] == "direction" and len(atom) == 3 and atom[2] != 0:
                state.directions[atom[1]] = direction_id(atom[2])
        for atom in atoms:
            if atom[0] == "position":
                if state.robot_atom is not None:
                    raise GroundingError(
                        f"two robot positions: {format_term(state.robot_atom)} "
                        f"and {format_term(atom)}"
                    )
                state.robot_atom = atom
                state.robot = self.pose(self.robot_frame_of(atom))
            elif atom[0] == "block" and len(atom) == 5:
                state.blocks[atom[1]] = self._placement(atom, state.directions)
        return state

    def _placement(self, atom, directions):
        block, where, level = atom[1], atom[2], atom[3]
        if block not in self.world.blocks:
            raise GroundingError(f"{format_term(atom)}: unknown block {block!r}")
        if where == "tower" and level not in directions:
            raise GroundingError(
                f"{format_term(atom)}: level {level} has no direction "
                f"(no direction({level},D) atom)"
            )
        frame = self.frame_of(atom, directions)
        if where == "grab":
            return BlockPlacement(block, "gripper", frame, None)
        if where not in ("tower", "heap"):
            raise GroundingError(f"{format_term(atom)}: unknown place {where!r}")
        return BlockPlacement(block, where, frame, self.pose(frame))

    # -- measured poses back to abstract positions (execution monitoring) --------------------

    def locate_robot(self, matrix, tolerance_m=0.1, tolerance_rad=0.2):
        """The robot position atom nearest to a measured world pose, within the tolerances."""
        candidates = [
            ("position", "tower", "n", n) for n in range(1, self.world.tower.robot_positions + 1)
        ]
        candidates += [
            ("position", "heap", b, i)
            for b in self.world.blocks
            for i in range(1, self.world.heap.grab_positions + 1)
        ]
        return self._nearest(
            matrix, candidates, self.robot_frame_of, tolerance_m, tolerance_rad, math.tau
        )

    def locate_block(self, matrix, tolerance_m=0.05, tolerance_rad=0.2):
        """tpos(t1,L,D,N) or hpos(h1,N) of a measured block pose.

        A block looks the same turned by pi, so yaw is compared modulo pi.
        """
        tower, heap = self.world.tower, self.world.heap
        candidates = [
            ("tpos", tower.name, level, direction, n)
            for level in range(1, tower.max_levels + 1)
            for direction in (1, 2)
            for n in range(1, tower.blocks_per_level + 1)
        ]
        candidates += [("hpos", heap.name, i) for i in range(1, len(heap.slots) + 1)]
        return self._nearest(matrix, candidates, self.frame_of, tolerance_m, tolerance_rad, math.pi)

    def _nearest(self, matrix, candidates, frame_of, tolerance_m, tolerance_rad, period):
        best, best_distance = None, None
        for atom in candidates:
            expected = self.world_matrix(frame_of(atom))
            distance = float(np.linalg.norm(expected[:3, 3] - matrix[:3, 3]))
            turn = abs(normalize_angle(yaw_of(expected) - yaw_of(matrix)))
            turn = min(turn, abs(period - turn)) if period < math.tau else turn
            if distance <= tolerance_m and turn <= tolerance_rad:
                if best_distance is None or distance < best_distance:
                    best, best_distance = atom, distance
        return best
