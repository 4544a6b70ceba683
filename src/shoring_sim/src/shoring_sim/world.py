"""The Bullet world: walls from the map, floor, blocks, obstacles and the robot of the URDF.

:class:`SimWorld` owns one pybullet client (DIRECT, no GUI) and steps it with a fixed time
step. It knows no ROS: the node feeds it commands and publishes what it reports.

- Walls: the map's occupied cells merged into boxes (:func:`occupancy.wall_boxes`), all in one
  static triangle mesh (fast to load and to ray cast), ``wall_height_m`` high.
- Blocks: boxes of the world's block size with mass and friction, placed on their heap slots
  and tower slots with shoring_grounding's :class:`~shoring_grounding.grounding.Grounding`.
- Robot: the URDF with a fixed base that is moved kinematically each step (a differential
  drive, :mod:`shoring_sim.base`); a footprint that would overlap a wall cell or an obstacle
  stops it (counted in ``base.collisions``). Arm and fingers under position control with the
  URDF's velocity and effort limits.
- Laser: one ``rayTestBatch`` per scan from ``laser_link``, against walls, obstacles, blocks
  and the arm (the base body, wheels and the laser itself are masked out).
- Gripper: fingers close until they stall; :func:`gripper_logic.held_block` decides from the finger
  contacts whether a block is held, and a fixed constraint then keeps it in the hand.
"""

import contextlib
import logging
import math
import os
from dataclasses import dataclass, field
from operator import itemgetter

import numpy as np

from shoring_grounding.grounding import Grounding
from shoring_grounding.transforms import matrix_of, quaternion_of, transform

from . import checks
from . import gripper as gripper_logic
from . import trajectory as traj
from .base import (
    BaseLimits,
    DiffDriveBase,
    OdomDrift,
    footprint_corners,
    footprint_hits_grid,
    rectangles_overlap,
)
from .bullet import CachedBulletClient, pybullet
from .laser import rays_meeting_boxes
from .occupancy import cells_near_occupied, wall_boxes

LOG = logging.getLogger("shoring_sim")

ARM_JOINTS = tuple(f"arm_{i}_joint" for i in range(1, 7))
FINGER_JOINTS = ("gripper_finger_left_joint", "gripper_finger_right_joint")
WHEEL_JOINTS = tuple(
    f"wheel_{pos}_{side}_joint" for side in ("left", "right") for pos in ("front", "middle", "rear")
)
BASE_LINKS = ("forbot_body", "laser_link") + tuple(j[: -len("_joint")] for j in WHEEL_JOINTS)
# The base body, wheels and laser collide with nothing in Bullet (filter group 0): the base moves
# kinematically and is checked in the plane against walls, obstacles and blocks instead, and the
# laser's rays skip it cheaply (rejected in the broadphase, before any narrow-phase test).
BASE_GROUP = 0
BASE_TOP_M = 0.36  # the URDF's forbot_body top: blocks centred higher pass over the base
# A moving laser casts each ray first to NEAR_LAST_SCALE x its last range + NEAR_LAST_MARGIN_M
NEAR_LAST_SCALE = 1.1
NEAR_LAST_MARGIN_M = 0.2
GEAR_RATIO = -1.0  # equal finger positions (the joints' axes point opposite ways)


@dataclass(frozen=True)
class LaserParams:
    """The SICK LMS100: 270 degrees in 0.5 degree steps, 0.05-20 m."""

    angle_min_rad: float = math.radians(-135.0)
    angle_increment_rad: float = math.radians(0.5)
    beams: int = 541
    range_min_m: float = 0.05
    range_max_m: float = 20.0
    noise_std_m: float = 0.0

    def check(self):
        for name in ("angle_min_rad", "angle_increment_rad", "range_min_m", "range_max_m"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"laser {name} must be finite")
        if not (self.angle_increment_rad > 0 and self.beams >= 1):
            raise ValueError("laser angle_increment_rad must be > 0 and beams >= 1")
        if not 0 <= self.range_min_m < self.range_max_m:
            raise ValueError("laser ranges must satisfy 0 <= range_min_m < range_max_m")
        if not (math.isfinite(self.noise_std_m) and self.noise_std_m >= 0):
            raise ValueError("laser noise_std_m must be finite and >= 0")

    @property
    def angles(self):
        return self.angle_min_rad + self.angle_increment_rad * np.arange(self.beams)


@dataclass(frozen=True)
class WorldParams:
    time_step_s: float = 0.005
    solver_iterations: int = 50
    gravity_m_s2: float = 9.81
    wall_height_m: float = 1.0
    block_mass_kg: float = 3.0  # wood, about 500 kg/m^3, for 0.10 x 0.60 x 0.10 m
    block_friction: float = 0.6
    footprint_m: tuple[float, float] = (0.80, 0.50)  # the URDF's forbot_body box
    arm_position_gain: float = 0.5
    arm_start_rad: tuple = (0.0,) * 6
    rest_linear_m_s: float = 0.005
    rest_angular_rad_s: float = 0.05
    # a block slower than this (m/s and rad/s) for Bullet's 2 s deactivation time sleeps until
    # something touches it; 0 keeps every block awake
    block_sleep_threshold_m_s: float = 0.005
    seed: int = 0
    laser: LaserParams = field(default_factory=LaserParams)
    base: BaseLimits = field(default_factory=BaseLimits)
    drift: OdomDrift = field(default_factory=OdomDrift)
    gripper: gripper_logic.GripperLimits = field(default_factory=gripper_logic.GripperLimits)
    trajectory: traj.TrajectoryDefaults = field(default_factory=traj.TrajectoryDefaults)

    def check(self):
        if not (math.isfinite(self.time_step_s) and 0 < self.time_step_s <= 0.05):
            raise ValueError(f"time_step_s must be in (0, 0.05], got {self.time_step_s!r}")
        iterations = self.solver_iterations
        if (
            isinstance(iterations, bool)
            or not isinstance(iterations, int)
            or not 1 <= iterations <= 1000
        ):
            raise ValueError(
                f"solver_iterations must be an integer in [1, 1000], got {iterations!r}"
            )
        sleep = self.block_sleep_threshold_m_s
        if not (math.isfinite(sleep) and 0 <= sleep <= self.rest_linear_m_s):
            raise ValueError(
                "block_sleep_threshold_m_s must be in [0, rest_linear_m_s = "
                f"{self.rest_linear_m_s}], got {sleep!r}"
            )
        for name in ("wall_height_m", "block_mass_kg", "block_friction", "arm_position_gain"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if len(self.footprint_m) != 2 or not all(
            math.isfinite(v) and v > 0 for v in self.footprint_m
        ):
            raise ValueError(f"footprint_m must be two sizes > 0, got {self.footprint_m!r}")
        if len(self.arm_start_rad) != 6 or not all(math.isfinite(v) for v in self.arm_start_rad):
            raise ValueError("arm_start_rad must be 6 finite angles")
        self.laser.check()
        self.base.check()
        self.drift.check()
        self.gripper.check()


@contextlib.contextmanager
def _quiet():
    """Silences Bullet's C-level prints (URDF warnings) on stdout."""
    try:
        saved = os.dup(1)
    except OSError:
        yield
        return
    with open(os.devnull, "wb") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def _pose_of(matrix):
    return matrix[:3, 3].tolist(), list(quaternion_of(matrix))


def box_mesh(boxes, height_m):
    """Vertices and triangle indices of axis-aligned boxes [(cx, cy, sx, sy)] on the floor."""
    corner = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    faces = np.array(
        [
            (0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
            (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3),
        ]
    )  # fmt: skip
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    half = np.column_stack([boxes[:, 2] / 2, boxes[:, 3] / 2, np.full(len(boxes), height_m / 2)])
    centre = np.column_stack([boxes[:, 0], boxes[:, 1], np.full(len(boxes), height_m / 2)])
    vertices = (centre[:, None, :] + corner[None, :, :] * half[:, None, :]).reshape(-1, 3)
    indices = (faces[None, :, :] + 8 * np.arange(len(boxes))[:, None, None]).reshape(-1)
    return vertices, indices


class GripperCommand:
    """One gripper service call being carried out; ``done`` once the fingers stopped."""

    def __init__(self, kind, target_width_m, started_s, limit_s):
        self.kind, self.target_width_m = kind, target_width_m
        self.started_s, self.limit_s = started_s, limit_s
        self.still_since_s = None
        self.done = False
        self.success = False
        self.message = ""


class SimWorld:
    """The simulated world of a scenario; call :meth:`step` to advance it by one time step."""

    def __init__(self, scenario, urdf_path, params=None):
        self.params = params or WorldParams()
        self.params.check()
        self.scenario = scenario
        self.grounding = Grounding(scenario.world)
        self.follow_drivers = False  # drivers:=can: arm and fingers follow the drivers' positions
        self.time_s = 0.0
        self.steps = 0
        self._rng = np.random.default_rng(self.params.seed)
        self.client = CachedBulletClient(connection_mode=pybullet.DIRECT)
        c = self.client
        c.setGravity(0, 0, -self.params.gravity_m_s2)
        c.setPhysicsEngineParameter(
            fixedTimeStep=self.params.time_step_s, numSolverIterations=self.params.solver_iterations
        )
        self._build_floor()
        self.wall_boxes = wall_boxes(scenario.grid)
        # cells from which the footprint reaches no wall cell, whichever way the base turns:
        # the base drives there without the cell-by-cell check (cell centres within the
        # circumscribed radius plus a cell's half diagonal, and the centre's own cell)
        res = scenario.grid.resolution_m
        reach = math.ceil(math.hypot(*self.params.footprint_m) / 2 / res) + 2
        self._near_wall = cells_near_occupied(scenario.grid.occupied, reach)
        self.wall_body = self._build_walls()
        self.obstacles = {}  # name -> (body, scenario Obstacle)
        self._static_version = 0  # counts obstacles added: the laser's static ranges change
        for obstacle in scenario.obstacles:
            self.add_obstacle(obstacle)
        self.blocks = {}  # name -> body id
        self._place_blocks()
        self.base = DiffDriveBase(
            self.params.base, self.params.drift, scenario.robot_start, self.params.seed
        )
        self._load_robot(urdf_path)
        self.trajectory_run = None
        self.last_collision = None  # what the base hit last (a wall or an obstacle name)
        self.gripper_command = None
        self.held = None  # (block name, constraint id, time held)
        self.slip_faults = [f for f in scenario.faults if f.type == "block_slip"]
        self.slipped = set()  # blocks whose finger contacts are disabled after a slip
        self._arm_target = list(self.params.arm_start_rad)
        self._arm_velocity_target = [0.0] * 6
        self._finger_target_m = self.params.gripper.open_width_m / 2
        self._apply_arm_targets()
        self._apply_finger_target()
        self._joint_cache = None
        self.part = None  # follow mode: the block between the fingers (name) or None
        # the laser: bodies that move while the base stands (the arm's links, the blocks)
        arm_links = [
            j
            for j in range(self.client.getNumJoints(self.robot))
            if self.client.getJointInfo(self.robot, j)[12].decode() not in BASE_LINKS
        ]
        self._moving_parts = [(self.robot, j) for j in arm_links]
        self._moving_parts += [(body, -1) for body in self.blocks.values()]
        self._moving_bodies = np.array([self.robot, *self.blocks.values()])
        self._scan_key = None
        self._static_ranges = None
        self._last_ranges = None  # the last scan's ranges without noise (where to cast first)
        self.scan_rays_cast = 0  # rays handed to Bullet (for the benchmark)

    # -- building ------------------------------------------------------------------------

    def _build_floor(self):
        c = self.client
        grid = self.scenario.grid
        w, h = grid.size_m
        ox, oy = grid.origin_xy_m
        plane = c.createCollisionShape(pybullet.GEOM_PLANE)
        self.floor_body = c.createMultiBody(0, plane, -1, basePosition=[0, 0, 0])
        # what the cameras see: a thin slab under the map (a plane has no visual here)
        visual = c.createVisualShape(
            pybullet.GEOM_BOX, halfExtents=[w / 2, h / 2, 0.001], rgbaColor=[0.85, 0.85, 0.8, 1]
        )
        self.floor_visual_body = c.createMultiBody(
            0, -1, visual, basePosition=[ox + w / 2, oy + h / 2, -0.001]
        )
        c.changeDynamics(self.floor_body, -1, lateralFriction=self.params.block_friction)

    def _build_walls(self):
        if not self.wall_boxes:
            return None
        c = self.client
        boxes = [(b.center_xy_m[0], b.center_xy_m[1], *b.size_xy_m) for b in self.wall_boxes]
        vertices, indices = box_mesh(boxes, self.params.wall_height_m)
        vertices, indices = vertices.tolist(), indices.tolist()
        col = c.createCollisionShape(
            pybullet.GEOM_MESH,
            vertices=vertices,
            indices=indices,
            flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH,
        )
        vis = c.createVisualShape(
            pybullet.GEOM_MESH, vertices=vertices, indices=indices, rgbaColor=[0.55, 0.55, 0.6, 1]
        )
        return c.createMultiBody(0, col, vis)

    def add_obstacle(self, obstacle):
        """A static box standing on the floor (a scenario obstacle or a fault's)."""
        c = self.client
        half = [s / 2 for s in obstacle.size_m]
        col = c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        vis = c.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=[0.8, 0.3, 0.2, 1])
        m = transform(obstacle.x_m, obstacle.y_m, half[2], obstacle.yaw_rad)
        position, orientation = _pose_of(m)
        body = c.createMultiBody(0, col, vis, position, orientation)
        self.obstacles[obstacle.name] = (body, obstacle)
        self._static_version += 1  # the laser's cached wall and obstacle ranges are stale
        LOG.info("obstacle %s at (%.2f, %.2f)", obstacle.name, obstacle.x_m, obstacle.y_m)
        return body

    def expected_block_matrix(self, level, direction, slot):
        return self.grounding.world_matrix(self.grounding.tower_slot_frame(level, direction, slot))

    def heap_matrix(self, slot):
        return self.grounding.world_matrix(self.grounding.heap_slot_frame(slot))

    def _place_blocks(self):
        c = self.client
        world = self.scenario.world
        half = [s / 2 for s in world.block_size_m]
        col = c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        wood = [0.76, 0.6, 0.4, 1]
        vis = c.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=wood)
        placements = [(name, self.heap_matrix(slot)) for name, slot in self.scenario.heap.items()]
        placements += [
            (t.block, self.expected_block_matrix(t.level, t.direction, t.slot))
            for t in sorted(self.scenario.tower, key=lambda t: t.level)
        ]
        for name, matrix in placements:
            position, orientation = _pose_of(matrix)
            body = c.createMultiBody(self.params.block_mass_kg, col, vis, position, orientation)
            c.changeDynamics(
                body,
                -1,
                lateralFriction=self.params.block_friction,
                rollingFriction=0.0,
                spinningFriction=0.001,
            )
            self.blocks[name] = body
            self._let_sleep(body, True)
        self.block_of_body = {body: name for name, body in self.blocks.items()}

    def _let_sleep(self, body, allowed):
        """A block at rest costs no solver time: it may sleep (``allowed``) until a contact (the
        fingers, a block put on it) wakes it and its stack; a held block never sleeps."""
        if self.params.block_sleep_threshold_m_s <= 0:
            return
        if allowed:
            self.client.changeDynamics(
                body,
                -1,
                activationState=pybullet.ACTIVATION_STATE_ENABLE_SLEEPING,
                sleepThreshold=self.params.block_sleep_threshold_m_s,
            )
        else:
            self.client.changeDynamics(
                body, -1, activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING
            )

    def _load_robot(self, urdf_path):
        c = self.client
        with _quiet():
            self.robot = c.loadURDF(urdf_path, [0, 0, 0], useFixedBase=True)
        self.joint_index, self.link_index = {}, {"base_link": -1}
        self.joint_limits = {}
        for j in range(c.getNumJoints(self.robot)):
            info = c.getJointInfo(self.robot, j)
            name, link = info[1].decode(), info[12].decode()
            self.joint_index[name] = j
            self.link_index[link] = j
            if info[2] in (pybullet.JOINT_REVOLUTE, pybullet.JOINT_PRISMATIC):
                self.joint_limits[name] = traj.JointLimits(
                    name, info[8], info[9], info[11], info[10]
                )
        wanted = ARM_JOINTS + FINGER_JOINTS + WHEEL_JOINTS
        missing = [j for j in wanted if j not in self.joint_index]
        if missing or "gripper_tcp" not in self.link_index or "laser_link" not in self.link_index:
            raise ValueError(
                f"{urdf_path}: the robot lacks {', '.join(missing) or 'gripper_tcp or laser_link'}"
            )
        self.arm_limits = {n: self.joint_limits[n] for n in ARM_JOINTS}
        self.arm_indices = [self.joint_index[n] for n in ARM_JOINTS]
        self.finger_indices = [self.joint_index[n] for n in FINGER_JOINTS]
        for name, q in zip(ARM_JOINTS, self.params.arm_start_rad):
            lim = self.arm_limits[name]
            if not lim.lower_rad <= q <= lim.upper_rad:
                raise ValueError(f"arm_start_rad: {name} at {q} rad is outside its limits")
            c.resetJointState(self.robot, self.joint_index[name], q)
        for j in self.finger_indices:
            c.resetJointState(self.robot, j, self.params.gripper.open_width_m / 2)
        # the WSG's fingers move together (one drive, a belt): a gear keeps them symmetric
        gear = c.createConstraint(
            self.robot,
            self.finger_indices[0],
            self.robot,
            self.finger_indices[1],
            pybullet.JOINT_GEAR,
            [1, 0, 0],
            [0, 0, 0],
            [0, 0, 0],
        )
        c.changeConstraint(gear, gearRatio=GEAR_RATIO, maxForce=1000, erp=0.8)
        # the wheels turn in the base model, not in Bullet: no default motor holding them
        wheels = [self.joint_index[n] for n in WHEEL_JOINTS]
        c.setJointMotorControlArray(
            self.robot, wheels, pybullet.VELOCITY_CONTROL, forces=[0.0] * len(wheels)
        )
        for link in BASE_LINKS:
            c.setCollisionFilterGroupMask(self.robot, self.link_index[link], BASE_GROUP, 0)
        c.setCollisionFilterPair(self.robot, self.floor_body, -1, -1, 0)
        # the laser's pose on the base, from the URDF (the base is still at the origin)
        laser_link = self.link_index["laser_link"]
        state = c.getLinkState(self.robot, laser_link, computeForwardKinematics=1)
        self.laser_offset = matrix_of(state[4], state[5])
        angles = self.params.laser.angles
        self._laser_local = np.column_stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)])
        self._move_base_body()

    # -- the base ----------------------------------------------------------------------------

    def _move_base_body(self):
        x, y, yaw = self.base.pose
        self.client.resetBasePositionAndOrientation(
            self.robot, [x, y, 0.0], [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]
        )

    def command_velocity(self, linear_m_s, angular_rad_s):
        self.base.command(linear_m_s, angular_rad_s, self.time_s)

    def footprint_collides(self, pose):
        """What the base footprint at ``pose`` would overlap: a wall, an obstacle, a block."""
        length, width = self.params.footprint_m
        grid = self.scenario.grid
        row, col = grid.cell_of(pose[0], pose[1])
        inside = 0 <= row < grid.rows and 0 <= col < grid.cols
        if (not inside or self._near_wall[row, col]) and footprint_hits_grid(
            pose, length, width, grid
        ):
            return "a wall"
        corners = None
        reach = math.hypot(length, width) / 2
        for name, (_, o) in self.obstacles.items():
            if math.hypot(o.x_m - pose[0], o.y_m - pose[1]) > reach + math.hypot(*o.size_m[:2]) / 2:
                continue
            corners = footprint_corners(pose, length, width) if corners is None else corners
            box = footprint_corners((o.x_m, o.y_m, o.yaw_rad), o.size_m[0], o.size_m[1])
            if rectangles_overlap(corners, box):
                return f"obstacle {name}"
        held = self.held[0] if self.held is not None else None
        size = self.scenario.world.block_size_m
        for name, body in self.blocks.items():
            position, orientation = self.client.getBasePositionAndOrientation(body)
            if name == held or position[2] > BASE_TOP_M:
                continue  # in the hand, or above the base (on a tower level the base clears)
            if math.hypot(position[0] - pose[0], position[1] - pose[1]) > reach + size[1] / 2:
                continue
            matrix = matrix_of(position, orientation)
            yaw = math.atan2(matrix[1, 0], matrix[0, 0])
            corners = footprint_corners(pose, length, width) if corners is None else corners
            box = footprint_corners((matrix[0, 3], matrix[1, 3], yaw), size[0], size[1])
            if rectangles_overlap(corners, box):
                return f"block {name}"
        return None

    def _step_base(self, dt):
        pose, wheels = self.base.propose(dt, self.time_s)
        moving = wheels != (0.0, 0.0) or self.base.wheel_rad_s != (0.0, 0.0)
        if not moving:
            return
        hit = self.footprint_collides(pose) if pose != self.base.pose else None
        if hit:
            if self.base.wheel_rad_s != (0.0, 0.0) or self.base.collisions == 0:
                LOG.warning("the base hit %s at (%.2f, %.2f) and stopped", hit, *self.base.pose[:2])
            self.base.stop()
            self.last_collision = hit
            return
        self.base.apply(pose, wheels, dt)
        self._move_base_body()

    # -- arm and fingers -------------------------------------------------------------------

    def _apply_arm_targets(self):
        c = self.client
        for k, j in enumerate(self.arm_indices):
            lim = self.arm_limits[ARM_JOINTS[k]]
            c.setJointMotorControl2(
                self.robot,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=self._arm_target[k],
                targetVelocity=self._arm_velocity_target[k],
                force=lim.effort,
                maxVelocity=lim.velocity_rad_s,
                positionGain=self.params.arm_position_gain,
                velocityGain=1.0,
            )

    def _apply_finger_target(self):
        c = self.client
        g = self.params.gripper
        for name, j in zip(FINGER_JOINTS, self.finger_indices):
            lim = self.joint_limits[name]
            c.setJointMotorControl2(
                self.robot,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=self._finger_target_m,
                force=min(g.grip_force_n, lim.effort),
                # following the CAN drivers: as fast as the URDF allows, to keep up with them
                maxVelocity=lim.velocity_rad_s
                if self.follow_drivers
                else min(g.speed_m_s / 2, lim.velocity_rad_s),
                positionGain=0.5,
            )

    def joint_positions(self):
        """name -> position of every arm and finger joint (rad or m)."""
        if self._joint_cache is None:
            indices = self.arm_indices + self.finger_indices
            states = self.client.getJointStates(self.robot, indices)
            self._joint_cache = {name: s for name, s in zip(ARM_JOINTS + FINGER_JOINTS, states)}
        return {name: s[0] for name, s in self._joint_cache.items()}

    def joint_state(self, arm=True):
        """(names, positions, velocities, efforts) of the arm and fingers (unless ``arm`` is
        false: the CAN drivers publish those) and the wheels."""
        self.joint_positions()
        names = list(ARM_JOINTS + FINGER_JOINTS) if arm else []
        states = [self._joint_cache[n] for n in names]
        positions = [s[0] for s in states]
        velocities = [s[1] for s in states]
        efforts = [s[3] for s in states]
        left, right = self.base.wheel_angle_rad
        wl, wr = self.base.wheel_rad_s
        for name in WHEEL_JOINTS:
            names.append(name)
            positions.append(left if "_left" in name else right)
            velocities.append(wl if "_left" in name else wr)
            efforts.append(0.0)
        return names, positions, velocities, efforts

    def start_trajectory(self, goal, fail_at_s=None):
        """Validates and starts a goal (preempting a running one); raises GoalRejected."""
        traj.validate(goal, self.arm_limits)
        points = traj.with_start(goal, self.joint_positions(), self.arm_limits)
        if self.trajectory_run is not None:
            self.trajectory_run.cancel()
        start = self.time_s if goal.start_s is None else goal.start_s
        self.trajectory_run = traj.TrajectoryRun(
            goal, points, start, self.params.trajectory, fail_at_s
        )
        return self.trajectory_run

    def cancel_trajectory(self, run):
        if run is self.trajectory_run and run.phase == run.ACTIVE:
            run.cancel()
            self._hold_arm()

    def _hold_arm(self):
        positions = self.joint_positions()
        self._arm_target = [positions[n] for n in ARM_JOINTS]
        self._arm_velocity_target = [0.0] * 6
        self._apply_arm_targets()

    def _step_arm(self, dt):
        run = self.trajectory_run
        if run is None or run.phase != run.ACTIVE:
            return
        if self.time_s + dt < run.start_s:
            return
        positions, velocities = run.targets(self.time_s, dt)
        index = {n: k for k, n in enumerate(run.goal.joint_names)}
        for k, name in enumerate(ARM_JOINTS):
            if name in index:
                self._arm_target[k] = positions[index[name]]
                self._arm_velocity_target[k] = velocities[index[name]]
        self._apply_arm_targets()

    def _check_arm(self):
        run = self.trajectory_run
        if run is None or run.phase != run.ACTIVE:
            return
        run.update(self.time_s, self.joint_positions())
        if run.phase == run.ABORTED:
            self._hold_arm()
        elif run.phase == run.SUCCEEDED:
            self._arm_velocity_target = [0.0] * 6
            self._apply_arm_targets()

    # -- gripper -----------------------------------------------------------------------------

    def gripper_width_m(self):
        p = self.joint_positions()
        return p[FINGER_JOINTS[0]] + p[FINGER_JOINTS[1]]

    def start_gripper(self, kind):
        """Starts open, close, grasp, stop or home; the returned command is done later."""
        g = self.params.gripper
        if kind not in ("open", "close", "grasp", "stop", "home"):
            raise ValueError(f"unknown gripper command {kind!r}")
        if self.gripper_command is not None and not self.gripper_command.done:
            previous = self.gripper_command
            previous.done, previous.success = True, False
            previous.message = f"{previous.kind} failed: interrupted by {kind}"
        if kind in ("open", "home"):
            self._release()
            target = g.open_width_m
        elif kind == "stop":
            target = self.gripper_width_m()
        else:
            target = g.closed_width_m
        stroke = abs(target - self.gripper_width_m())
        command = GripperCommand(kind, target, self.time_s, stroke / g.speed_m_s + 2.0)
        self._finger_target_m = target / 2
        self._apply_finger_target()
        self.gripper_command = command
        if kind == "stop":
            self._finish_gripper(command)
        return command

    def _release(self):
        if self.held is not None:
            self.client.removeConstraint(self.held[1])
            self._let_sleep(self.blocks[self.held[0]], True)
            LOG.info("released block %s", self.held[0])
            self.held = None
        for name in self.slipped:
            for j in self.finger_indices:
                self.client.setCollisionFilterPair(self.robot, self.blocks[name], j, -1, 1)
        self.slipped.clear()

    def finger_contacts(self):
        """[(body, normal force)] of the left and of the right finger."""
        out = []
        for j in self.finger_indices:
            points = self.client.getContactPoints(bodyA=self.robot, linkIndexA=j)
            out.append([(p[2], p[9]) for p in points])
        return out

    def _grip(self):
        if self.held is not None:
            return self.held[0]
        left, right = self.finger_contacts()
        g = self.params.gripper
        body = gripper_logic.held_block(
            left, right, g.grip_force_n, g.min_fraction, candidates=self.block_of_body
        )
        if body is None:
            return None
        name = self.block_of_body[body]
        c = self.client
        tcp = self.link_index["gripper_tcp"]
        state = c.getLinkState(self.robot, tcp, computeForwardKinematics=1)
        tcp_matrix = matrix_of(state[4], state[5])
        position, orientation = c.getBasePositionAndOrientation(body)
        relative = np.linalg.inv(tcp_matrix) @ matrix_of(position, orientation)
        rel_pos, rel_quat = _pose_of(relative)
        constraint = c.createConstraint(
            self.robot,
            tcp,
            body,
            -1,
            pybullet.JOINT_FIXED,
            [0, 0, 0],
            parentFramePosition=rel_pos,
            childFramePosition=[0, 0, 0],
            parentFrameOrientation=rel_quat,
        )
        c.changeConstraint(constraint, maxForce=5000)
        self._let_sleep(body, False)
        self.held = (name, constraint, self.time_s)
        LOG.info("holding block %s", name)
        return name

    def _finish_gripper(self, command):
        g = self.params.gripper
        width_mm = self.gripper_width_m() * 1000.0
        command.done = True
        if command.kind == "open":
            command.success, command.message = True, f"open at {width_mm:.1f} mm"
        elif command.kind == "home":
            command.success, command.message = True, "homed"
        elif command.kind == "stop":
            command.success, command.message = True, "stopped"
        else:
            held = self._grip()
            if command.kind == "close":
                text = "holding a part" if held else "closed, no part found"
                command.success, command.message = True, f"{text} at {width_mm:.1f} mm"
            elif held:
                force = min(g.grip_force_n, self.joint_limits[FINGER_JOINTS[0]].effort)
                command.success = True
                command.message = f"holding a part with {force:.1f} N at {width_mm:.1f} mm"
            else:
                command.success = False
                command.message = "grasp failed: no part between the fingers"

    def _step_gripper(self):
        command = self.gripper_command
        if command is None or command.done:
            return
        self.joint_positions()
        speeds = [abs(self._joint_cache[n][1]) for n in FINGER_JOINTS]
        elapsed = self.time_s - command.started_s
        reached = abs(self.gripper_width_m() - command.target_width_m) < 0.0002
        still = max(speeds) < 0.0005
        if still and elapsed > 0.05:
            command.still_since_s = command.still_since_s or self.time_s
        else:
            command.still_since_s = None
        stalled = command.still_since_s is not None and self.time_s - command.still_since_s > 0.1
        if reached or stalled or elapsed > command.limit_s:
            self._finish_gripper(command)

    def _step_faults(self):
        if self.held is None:
            return
        name, _, since = self.held
        for fault in self.slip_faults:
            if fault.block == name and self.time_s - since >= fault.after_grasp_s:
                self.slip_faults.remove(fault)
                LOG.warning("fault: block %s slips out of the gripper", name)
                self.client.removeConstraint(self.held[1])
                self._let_sleep(self.blocks[name], True)
                self.held = None
                for j in self.finger_indices:
                    self.client.setCollisionFilterPair(self.robot, self.blocks[name], j, -1, 0)
                self.slipped.add(name)
                return

    # -- following the CAN drivers (drivers:=can) ------------------------------------------

    def follow_arm(self, positions):
        """Arm targets from the drivers' joint_states (name -> rad); unknown names are ignored."""
        changed = False
        for k, name in enumerate(ARM_JOINTS):
            if name in positions and math.isfinite(positions[name]):
                lim = self.arm_limits[name]
                self._arm_target[k] = min(max(positions[name], lim.lower_rad), lim.upper_rad)
                self._arm_velocity_target[k] = 0.0
                changed = True
        if changed:
            self._apply_arm_targets()

    def follow_fingers(self, finger_travel_m):
        """Finger targets from gripper_driver's joint state (one finger's travel, m).

        When the drivers' width reaches the block between the fingers, the fingers are driven
        2 mm into it, so that they press it with the grip force as the real fingers would.
        """
        if not math.isfinite(finger_travel_m):
            return
        g = self.params.gripper
        target = min(max(finger_travel_m, 0.0), g.open_width_m / 2)
        if self.part is not None and self.held is None:
            half = self.scenario.world.block_width_m / 2
            if target <= half + 0.001:
                target = half - 0.002
        elif self.held is not None:
            half = self.scenario.world.block_width_m / 2
            if target > half + 0.003:
                self._release()
            else:
                target = half - 0.002
        self._finger_target_m = target
        self._apply_finger_target()

    def block_between_fingers(self):
        """The block a ray from the left finger's inner face to the right one's meets, or None."""
        c = self.client
        ends = []
        for j in self.finger_indices:
            state = c.getLinkState(self.robot, j, computeForwardKinematics=1)
            m = matrix_of(state[4], state[5])
            ends.append([(m @ np.array([0.0, 0.0, z, 1.0]))[:3].tolist() for z in (0.02, 0.045)])
        hits = c.rayTestBatch(ends[0], ends[1], numThreads=1)
        for hit in hits:
            if hit[0] in self.block_of_body:
                return self.block_of_body[hit[0]]
        return None

    def _step_follow(self):
        self.part = self.block_between_fingers()
        if self.held is None and self.part is not None:
            if self.gripper_width_m() <= self.scenario.world.block_width_m + 0.001:
                self._grip()

    # -- stepping ------------------------------------------------------------------------

    def step(self):
        dt = self.params.time_step_s
        self._step_base(dt)
        self._step_arm(dt)
        self.client.stepSimulation()
        self.time_s = (self.steps + 1) * dt
        self.steps += 1
        self._joint_cache = None
        if self.follow_drivers:
            self._step_follow()
        else:
            self._check_arm()
            self._step_gripper()
        self._step_faults()

    # -- the laser -------------------------------------------------------------------------

    def laser_matrix(self):
        x, y, yaw = self.base.pose
        return transform(x, y, 0.0, yaw) @ self.laser_offset

    def scan(self):
        """Ranges of one scan (inf: no return within range_max_m).

        While the laser stands still, only the rays that can meet a moving body (a ray that
        met the arm or a block last time, or passes the bounding box of one at the laser's
        height) are cast again; the others keep their wall and obstacle ranges. The result is
        the same as :meth:`scan_all_rays`.
        """
        laser = self.params.laser
        m = self.laser_matrix()
        directions = self._laser_local @ m[:3, :3].T
        origin = m[:3, 3]
        key = (self.base.pose, self._static_version)
        level = bool(np.all(np.abs(directions[:, 2]) < 1e-9))
        if key != self._scan_key or not level or self._static_ranges is None:
            ranges, bodies = self._cast_near_last(origin, directions)
            moving = np.isin(bodies, self._moving_bodies)
            self._static_ranges = np.where(moving, np.nan, ranges)  # nan: a moving body hid it
            self._scan_key = key if level else None
        else:
            static = self._static_ranges
            reach = np.where(np.isnan(static), laser.range_max_m, static)
            reach = np.minimum(reach, laser.range_max_m)
            again = np.isnan(static) | rays_meeting_boxes(
                origin[:2],
                directions[:, :2],
                laser.range_min_m,
                reach,
                self._moving_boxes_at(origin[2]),
            )
            ranges = static.copy()
            rays = np.flatnonzero(again)
            if rays.size:
                # a little beyond the known wall, so that the wall itself is not missed
                ends = np.minimum(reach[rays] + 0.01, laser.range_max_m)
                hit, bodies = self._cast(origin, directions[rays], laser.range_min_m, ends)
                moving = np.isin(bodies, self._moving_bodies)
                known = np.where(np.isnan(static[rays]), hit, np.fmin(hit, static[rays]))
                ranges[rays] = known
                # a ray that no longer meets a moving body now knows its static range
                self._static_ranges[rays] = np.where(
                    moving, static[rays], np.where(np.isnan(static[rays]), hit, static[rays])
                )
                self.scan_rays_cast += rays.size
        self._last_ranges = ranges.copy()
        if laser.noise_std_m > 0:
            finite = np.isfinite(ranges)
            ranges[finite] += self._rng.normal(0.0, laser.noise_std_m, finite.sum())
            ranges[finite] = np.clip(ranges[finite], laser.range_min_m, laser.range_max_m)
        return ranges

    def scan_all_rays(self):
        """One scan with every ray cast (no noise): the reference :meth:`scan` agrees with."""
        laser = self.params.laser
        m = self.laser_matrix()
        directions = self._laser_local @ m[:3, :3].T
        ranges, _ = self._cast(m[:3, 3], directions, laser.range_min_m, laser.range_max_m)
        return ranges

    def _cast_near_last(self, origin, directions):
        """(ranges, body ids) of every ray, as :meth:`_cast` over the whole range gives them.

        Bullet walks its tree of the wall mesh along the whole ray, wherever the first hit
        lies, so a ray is first cast only a little beyond its range of the last scan (the base
        moves a few centimetres between scans); the few rays that meet nothing that far (a
        corner passed, a return lost) are cast again over the whole range.
        """
        laser = self.params.laser
        low, high = laser.range_min_m, laser.range_max_m
        last = self._last_ranges
        self.scan_rays_cast += len(directions)
        if last is None or len(last) != len(directions):
            return self._cast(origin, directions, low, high)
        near = np.maximum(last * NEAR_LAST_SCALE, low) + NEAR_LAST_MARGIN_M
        ends = np.minimum(np.where(np.isfinite(last), near, high), high)
        ranges, bodies = self._cast(origin, directions, low, ends)
        again = np.flatnonzero((bodies < 0) & (ends < high))
        if again.size:
            ranges[again], bodies[again] = self._cast(origin, directions[again], low, high)
            self.scan_rays_cast += again.size
        return ranges, bodies

    def _cast(self, origin, directions, start_m, end_m):
        """(ranges, body ids) of one rayTestBatch from ``start_m`` to ``end_m`` along each
        direction (inf and -1 without a hit)."""
        end_m = np.broadcast_to(np.asarray(end_m, float), (len(directions),))
        starts = origin + directions * start_m
        ends = origin + directions * end_m[:, None]
        # numpy arrays go to Bullet without a Python list per ray (the same hits, faster)
        hits = self.client.rayTestBatch(
            np.ascontiguousarray(starts), np.ascontiguousarray(ends), numThreads=1
        )
        fraction = np.fromiter(map(itemgetter(2), hits), float, len(hits))
        bodies = np.fromiter(map(itemgetter(0), hits), int, len(hits))
        ranges = start_m + fraction * (end_m - start_m)
        ranges[bodies < 0] = np.inf
        return ranges, bodies

    def _moving_boxes_at(self, z_m):
        """(x_min, y_min, x_max, y_max) of the arm's links and the blocks that reach height z."""
        c = self.client
        boxes = []
        for body, link in self._moving_parts:
            low, high = c.getAABB(body, link)
            if low[2] - 0.01 <= z_m <= high[2] + 0.01:
                boxes.append((low[0], low[1], high[0], high[1]))
        return boxes

    # -- blocks ------------------------------------------------------------------------------

    def block_matrix(self, name):
        position, orientation = self.client.getBasePositionAndOrientation(self.blocks[name])
        return matrix_of(position, orientation)

    def block_matrices(self):
        return {name: self.block_matrix(name) for name in self.blocks}

    def blocks_at_rest(self):
        linear, angular = [], []
        for name, body in self.blocks.items():
            if self.held is not None and self.held[0] == name:
                continue  # moves with the hand
            v, w = self.client.getBaseVelocity(body)
            linear.append(np.linalg.norm(v))
            angular.append(np.linalg.norm(w))
        return checks.at_rest(
            linear, angular, self.params.rest_linear_m_s, self.params.rest_angular_rad_s
        )

    def tcp_matrix(self):
        state = self.client.getLinkState(
            self.robot, self.link_index["gripper_tcp"], computeForwardKinematics=1
        )
        return matrix_of(state[4], state[5])

    # -- pictures --------------------------------------------------------------------------

    def named_camera(self, name):
        """(eye, target, up) of a named camera: tower_front, top, robot."""
        tower = self.grounding.world_matrix(self.scenario.world.tower.name)
        centre = tower[:3, 3] + np.array([0.0, 0.0, 0.3])
        if name == "tower_front":
            eye = centre + tower[:3, :3] @ np.array([-2.2, -1.2, 1.0])
            return eye, centre, np.array([0.0, 0.0, 1.0])
        if name == "top":
            return centre + np.array([0.0, 0.0, 4.0]), centre, tower[:3, 0]
        if name == "robot":
            x, y, yaw = self.base.pose
            heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
            eye = np.array([x, y, 1.8]) - 2.5 * heading
            return eye, np.array([x, y, 0.4]) + 1.0 * heading, np.array([0.0, 0.0, 1.0])
        raise KeyError(f"unknown camera {name!r} (known: tower_front, top, robot)")

    def render(self, eye, target, up=(0.0, 0.0, 1.0), width=640, height=480, fov_deg=60.0):
        """RGB image [height, width, 3] (uint8) from TinyRenderer."""
        c = self.client
        eye, target, up = ([float(v) for v in vector] for vector in (eye, target, up))
        view = c.computeViewMatrix(eye, target, up)
        projection = c.computeProjectionMatrixFOV(fov_deg, width / height, 0.05, 60.0)
        _, _, rgba, _, _ = c.getCameraImage(
            width,
            height,
            view,
            projection,
            renderer=pybullet.ER_TINY_RENDERER,
            lightDirection=[0.4, -0.3, 1.0],
            shadow=0,
        )
        return np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3]

    def close(self):
        with contextlib.suppress(Exception):
            self.client.disconnect()
