"""The Bullet world without ROS: laser rays, base motion and collisions, grasping, checks."""

import math

import numpy as np
import pytest
from arm_poses import tool_down
from conftest import URDF, package_path
from shoring_sim.base import BaseLimits
from shoring_sim.gripper import held_block
from shoring_sim.png import decode_png, encode_png
from shoring_sim.scenario import load_scenario, load_scenario_text
from shoring_sim.trajectory import TrajectoryGoal, TrajectoryPoint
from shoring_sim.world import SimWorld, WorldParams

from shoring_sim import checks

WALL_X_M = 3.0


@pytest.fixture(scope="module")
def wall_world(tmp_path_factory):
    """A 5 m x 5 m map at 0.05 m with one wall face at x = 3.0 m, the robot at (1, 2.5)."""
    folder = tmp_path_factory.mktemp("wall")
    pixels = np.full((100, 100), 254, dtype=np.uint8)
    pixels[:, 60:62] = 0  # columns 60-61: x 3.00-3.10 m
    (folder / "wall.pgm").write_bytes(b"P5\n100 100\n255\n" + pixels.tobytes())
    (folder / "wall.yaml").write_text("image: wall.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    text = (
        f"map: {folder / 'wall.yaml'}\n"
        f"world: {package_path('scenarios', 'test_room_world.yaml')}\n"
        "robot_start: {x: 1.0, y: 2.5, yaw: 0.0}\n"
    )
    world = SimWorld(load_scenario_text(text, str(folder / "s.yaml")), URDF)
    yield world
    world.close()


def test_a_ray_hits_the_wall_at_its_distance_to_1_cm(wall_world):
    laser_x = wall_world.laser_matrix()[0, 3]
    assert laser_x == pytest.approx(1.43, abs=1e-6)  # the URDF's laser_joint
    ranges = wall_world.scan()
    assert ranges.shape == (541,)
    assert ranges[270] == pytest.approx(WALL_X_M - laser_x, abs=0.01)
    angles = wall_world.params.laser.angles
    for k in (230, 250, 290, 310):  # slanted beams meet the same face further out
        assert ranges[k] == pytest.approx((WALL_X_M - laser_x) / math.cos(angles[k]), abs=0.01)
    assert np.isinf(ranges[0]) and np.isinf(ranges[540])  # backwards: nothing within 20 m


def test_the_base_drives_and_stops_at_the_wall(wall_world):
    w = wall_world
    dt = w.params.time_step_s
    for _ in range(int(1.0 / dt)):
        w.command_velocity(0.3, 0.0)
        w.step()
    x1 = w.base.pose[0]
    # 1 s at 0.3 m/s minus the ramp-up of 0.3 / 2.5 s: 0.3 - 0.018 m
    assert x1 - 1.0 == pytest.approx(0.3 - 0.3**2 / (2 * 2.5), abs=0.003)
    assert w.base.odom[0] == pytest.approx(x1 - 1.0, abs=1e-9)  # no drift configured
    assert w.joint_state()[1][-1] > 0  # wheels turned
    for _ in range(int(1.0 / dt)):  # no new command: stops after cmd_timeout_s
        w.step()
    assert w.base.wheel_rad_s == (0.0, 0.0)
    # 0.5 s more at 0.3 m/s, then braking at 2.5 m/s^2
    assert w.base.pose[0] - x1 == pytest.approx(0.3 * 0.5 + 0.3**2 / (2 * 2.5), abs=0.003)
    collisions = w.base.collisions
    for _ in range(int(12.0 / dt)):  # 3.6 m more would cross the wall
        w.command_velocity(0.3, 0.0)
        w.step()
    front = w.base.pose[0] + w.params.footprint_m[0] / 2
    assert front <= WALL_X_M + 1e-9
    assert front > WALL_X_M - 0.02
    assert w.base.collisions > collisions


def test_speed_limits_scale_both_wheels():
    from shoring_sim.base import DiffDriveBase

    base = DiffDriveBase(BaseLimits())
    left, right = base.wheel_speeds_for(5.0, 1.0)
    assert max(abs(left), abs(right)) == pytest.approx(12.0)
    assert right / left == pytest.approx((5.0 + 0.25) / (5.0 - 0.25))
    assert base.wheel_speeds_for(math.nan, 0.0) == (0.0, 0.0)


def test_grasp_rule_two_fingers_hold_one_does_not():
    assert held_block([(7, 40.0)], [(7, 35.0)], 60.0) == 7
    assert held_block([(7, 40.0)], [], 60.0) is None  # one finger
    assert held_block([(7, 40.0)], [(8, 40.0)], 60.0) is None  # two different bodies
    assert held_block([(7, 20.0)], [(7, 40.0)], 60.0) is None  # below half the grip force
    assert held_block([(7, 20.0), (7, 15.0)], [(7, 31.0)], 60.0) == 7  # contact points add up
    assert held_block([(3, 50.0)], [(3, 50.0)], 60.0, candidates={7}) is None  # not a block


@pytest.fixture(scope="module")
def room_world():
    world = SimWorld(load_scenario(package_path("scenarios", "test_room.yaml")), URDF)
    yield world
    world.close()


def run_until(world, done, limit_s=20.0):
    end = world.time_s + limit_s
    while not done() and world.time_s < end:
        world.step()
    assert done(), "not done in time"


def move_tool(world, start, end, duration_s, steps=10):
    start, end = np.asarray(start, float), np.asarray(end, float)
    points = [
        TrajectoryPoint(tool_down(*(start + (end - start) * k / steps)), [], duration_s * k / steps)
        for k in range(1, steps + 1)
    ]
    run = world.start_trajectory(TrajectoryGoal(list(world.arm_limits), points))
    run_until(world, lambda: run.phase != run.ACTIVE)
    assert run.phase == run.SUCCEEDED, run.message
    final = world.joint_positions()
    assert max(abs(final[n] - q) for n, q in zip(world.arm_limits, points[-1].positions)) < 0.01


def gripper(world, kind):
    command = world.start_gripper(kind)
    run_until(world, lambda: command.done)
    return command


def test_grasp_needs_a_block_between_both_fingers(room_world):
    w = room_world
    assert not gripper(w, "grasp").success  # arm up: nothing between the fingers
    gripper(w, "open")
    a0 = w.block_matrix("a")[:3, 3]
    move_tool(w, (0.8, 0.0, 0.25), (0.8, 0.0, 0.25), 3.0, steps=1)
    move_tool(w, (0.8, 0.0, 0.25), (0.8, 0.0, 0.05), 2.0)
    # the blocks the fingers do not touch have rested for more than Bullet's 2 s: asleep
    assert [s for n, s in zip(w.blocks, block_speeds(w)) if n != "a"] == [0.0] * 3
    command = gripper(w, "grasp")
    assert command.success and "holding a part" in command.message
    assert w.held[0] == "a"
    assert w.gripper_width_m() == pytest.approx(0.10, abs=0.002)  # the block's width
    move_tool(w, (0.8, 0.0, 0.05), (0.8, 0.0, 0.15), 2.0)
    assert w.block_matrix("a")[2, 3] - a0[2] == pytest.approx(0.10, abs=0.003)
    command = gripper(w, "open")
    assert command.success and w.held is None
    run_until(w, w.blocks_at_rest, limit_s=5.0)
    assert w.block_matrix("a")[2, 3] == pytest.approx(0.05, abs=0.002)  # dropped back down


def test_checks_tilt_distance_and_yaw_modulo_pi():
    from shoring_grounding.transforms import rotation_x, transform

    expected = transform(1.0, 2.0, 0.05, 0.3)
    turned = transform(1.0, 2.0, 0.05, 0.3 + math.pi)  # symmetric block: the same place
    r = checks.check_block("a", turned, expected, 0.02, 0.05)
    assert r.within and not r.fell and r.yaw_error_rad == pytest.approx(0.0, abs=1e-9)
    r = checks.check_block("a", transform(1.03, 2.0, 0.05, 0.3), expected, 0.02, 0.05)
    assert r.fell and r.distance_m == pytest.approx(0.03)
    tilted = transform(1.0, 2.0, 0.05, 0.3) @ rotation_x(math.radians(30))
    r = checks.check_block("a", tilted, None, 0.02, 0.05)
    assert r.fell and math.isnan(r.distance_m) and r.tilt_rad == pytest.approx(math.radians(30))


def test_render_and_png_round_trip(room_world):
    eye, target, up = room_world.named_camera("top")
    image = room_world.render(eye, target, up, 64, 48)
    assert image.shape == (48, 64, 3) and len(np.unique(image.reshape(-1, 3), axis=0)) > 3
    np.testing.assert_array_equal(decode_png(encode_png(image)), image)
    with pytest.raises(KeyError, match="unknown camera"):
        room_world.named_camera("side")


def test_world_parameters_are_checked():
    with pytest.raises(ValueError, match="time_step_s"):
        WorldParams(time_step_s=math.nan).check()
    for bad in (0, 1001, 2.5, True):
        with pytest.raises(ValueError, match="solver_iterations"):
            WorldParams(solver_iterations=bad).check()
    for bad in (math.nan, -0.001, 0.006, math.inf):  # at most the settle check's 5 mm/s
        with pytest.raises(ValueError, match="block_sleep_threshold_m_s"):
            WorldParams(block_sleep_threshold_m_s=bad).check()
    with pytest.raises(ValueError, match="wheel_radius_m"):
        BaseLimits(wheel_radius_m=-1.0).check()


def test_footprint_grid_check_matches_a_cell_by_cell_reference():
    from shoring_sim.base import footprint_corners, footprint_hits_grid, rectangles_overlap
    from shoring_sim.occupancy import OccupancyMap

    rng = np.random.default_rng(3)
    grid = OccupancyMap(rng.random((60, 60)) < 0.02, 0.1, (0.0, 0.0))

    def reference(pose):
        corners = footprint_corners(pose, 0.8, 0.5)
        for r, c in zip(*np.nonzero(grid.occupied)):
            x, y = c * 0.1, r * 0.1
            cell = np.array([[x + 0.1, y + 0.1], [x, y + 0.1], [x, y], [x + 0.1, y]])
            if rectangles_overlap(corners, cell):
                return True
        return False

    answers = []
    for _ in range(300):
        pose = (rng.uniform(0.5, 5.5), rng.uniform(0.5, 5.5), rng.uniform(-math.pi, math.pi))
        answers.append(footprint_hits_grid(pose, 0.8, 0.5, grid))
        assert answers[-1] == reference(pose), pose
    assert 0 < sum(answers) < len(answers)  # both answers occur


def test_the_base_skips_the_wall_check_only_where_no_wall_is_in_reach():
    """SimWorld's early-out (no occupied cell near the base's cell) never hides a wall."""
    from shoring_sim.base import footprint_hits_grid
    from shoring_sim.occupancy import OccupancyMap, cells_near_occupied

    rng = np.random.default_rng(4)
    for res in (0.1, 0.05):
        grid = OccupancyMap(rng.random((80, 80)) < 0.004, res, (0.0, 0.0))
        reach = math.ceil(math.hypot(0.8, 0.5) / 2 / res) + 2  # as SimWorld's
        near = cells_near_occupied(grid.occupied, reach)
        rows, cols = np.nonzero(grid.occupied)
        r, c = np.indices(grid.occupied.shape)
        chebyshev = np.maximum(abs(r[..., None] - rows), abs(c[..., None] - cols)).min(
            axis=-1
        )  # to the nearest occupied cell, cell by cell
        assert np.array_equal(near, chebyshev <= reach)
        hits = skipped = 0
        for _ in range(3000):
            x, y = rng.uniform(0, 80 * res, 2)
            pose = (x, y, rng.uniform(-math.pi, math.pi))
            row, col = grid.cell_of(x, y)
            if footprint_hits_grid(pose, 0.8, 0.5, grid):
                hits += 1
                assert near[row, col], pose
            skipped += not near[row, col]
        assert hits > 0 and skipped > 0  # both occur


def block_speeds(world):
    return [
        max(map(abs, v + omega))
        for v, omega in (world.client.getBaseVelocity(b) for b in world.blocks.values())
    ]


@pytest.mark.parametrize("threshold", [0.0, 0.005])
def test_resting_blocks_sleep_unless_the_threshold_is_0(threshold):
    world = SimWorld(
        load_scenario(package_path("scenarios", "test_room.yaml")),
        URDF,
        WorldParams(block_sleep_threshold_m_s=threshold),
    )
    before = {n: world.block_matrix(n)[:3, 3] for n in world.blocks}
    for _ in range(int(3.0 / world.params.time_step_s)):  # Bullet sleeps after 2 s at rest
        world.step()
    speeds = block_speeds(world)
    assert max(speeds) < 1e-4 and world.blocks_at_rest()
    if threshold > 0:
        assert max(speeds) == 0.0  # asleep: not even the solver's jitter
    else:
        assert max(speeds) > 0.0  # awake, jittering in the micrometre range
    for name, position in before.items():  # at rest where they were put, asleep or not
        np.testing.assert_allclose(world.block_matrix(name)[:3, 3], position, atol=1e-3)
    world.close()


def same_ranges(a, b):
    return np.array_equal(np.isinf(a), np.isinf(b)) and np.allclose(
        a[np.isfinite(a)], b[np.isfinite(b)], rtol=0.0, atol=1e-9
    )


def test_a_standing_laser_casts_only_the_rays_a_moving_body_can_change():
    from shoring_sim.scenario import Obstacle

    w = SimWorld(load_scenario(package_path("scenarios", "test_room.yaml")), URDF)
    for _ in range(20):
        w.step()
    empty = w.scan_all_rays()
    assert same_ranges(w.scan(), empty)
    cast = w.scan_rays_cast
    assert same_ranges(w.scan(), empty)
    assert w.scan_rays_cast == cast  # arm up, blocks below the laser: no ray cast again
    # the tool goes down through the laser's plane 0.37 m ahead of it, and back up
    points = [
        TrajectoryPoint(tool_down(0.8, 0.0, z), [], 3.0 + 1.0 * k)
        for k, z in enumerate((0.35, 0.25, 0.15, 0.08, 0.15, 0.25, 0.35))
    ]
    run = w.start_trajectory(TrajectoryGoal(list(w.arm_limits), points))
    scans = seen = 0
    cast = w.scan_rays_cast
    while run.phase == run.ACTIVE:
        for _ in range(8):  # 25 Hz
            w.step()
        ranges = w.scan()
        scans += 1
        assert same_ranges(ranges, w.scan_all_rays()), f"scan {scans} at {w.time_s:.2f} s"
        seen += not same_ranges(ranges, empty)
    assert run.phase == run.SUCCEEDED, run.message
    assert seen >= 3  # the arm was in the scan ...
    assert ranges[270] == pytest.approx(empty[270])  # ... and is gone again
    assert w.scan_rays_cast - cast < 541 * scans / 4  # far fewer rays than full scans
    # an obstacle appearing 1.5 m ahead of the laser changes the static ranges
    x, y, yaw = w.base.pose
    laser_x = w.laser_matrix()[:3, 3]
    ahead = laser_x[:2] + 1.6 * np.array([math.cos(yaw), math.sin(yaw)])
    w.add_obstacle(Obstacle("box", float(ahead[0]), float(ahead[1]), yaw, (0.2, 0.4, 0.5)))
    ranges = w.scan()
    assert same_ranges(ranges, w.scan_all_rays())
    assert ranges[270] == pytest.approx(1.5, abs=1e-3)
    w.close()


def test_a_moving_laser_gives_the_ranges_of_every_ray_cast():
    """Driving and turning along the Willow corridor: each scan casts its rays near their last
    ranges first and the rest over the whole range; the ranges are those of every ray cast."""
    w = SimWorld(load_scenario(package_path("scenarios", "test_nav.yaml")), URDF)
    scans, jumps = 0, 0
    last = w.scan()
    cast = w.scan_rays_cast
    for k in range(75):  # 3 s at 25 Hz: ahead at 0.4 m/s, turning one way and back
        for _ in range(8):
            w.command_velocity(0.4, 0.3 if k < 38 else -0.3)
            w.step()
        ranges = w.scan()
        scans += 1
        assert same_ranges(ranges, w.scan_all_rays()), f"scan {scans} at {w.time_s:.2f} s"
        both = np.isfinite(ranges) & np.isfinite(last)
        jumps += np.count_nonzero(np.abs(ranges[both] - last[both]) > 0.5)
        jumps += np.count_nonzero(np.isfinite(ranges) != np.isfinite(last))
        last = ranges
    assert w.base.pose[0] > 3.5  # it drove
    assert jumps > 0  # ranges that grew past the first cast: cast again over the whole range
    assert 541 * scans < w.scan_rays_cast - cast < 1.2 * 541 * scans
    w.close()


def test_a_moving_laser_gives_the_ranges_of_every_ray_cast_on_boxes_blocks_and_the_arm():
    """Bullet meets boxes (obstacles, blocks, arm links) with a convex cast, not the mesh walk
    of the walls: backing and turning in the open room with a crate, two blocks at the laser's
    height and the arm going down through its plane, the short casts give the full cast's
    ranges to rounding."""
    text = (
        f"map: {package_path('maps', 'willow-full.yaml')}\n"
        f"world: {package_path('scenarios', 'test_room_world.yaml')}\n"
        "robot_start: {x: 22.3, y: 11.0, yaw: 3.141592653589793}\n"
        "obstacles:\n"
        "  - {name: crate, x: 21.0, y: 10.3, yaw: 0.3, size_m: [0.3, 0.3, 0.5]}\n"
        "  - {name: stand, x: 21.1, y: 11.7, yaw: 0.0, size_m: [0.3, 0.7, 0.15]}\n"
    )
    w = SimWorld(load_scenario_text(text, package_path("scenarios", "boxes.yaml")), URDF)
    for k, name in enumerate(("c", "d")):  # on the stand: 0.15-0.25 m, the laser is at 0.2 m
        w.client.resetBasePositionAndOrientation(
            w.blocks[name], [21.0 + 0.2 * k, 11.7, 0.201], [0, 0, 0, 1]
        )
    for _ in range(100):
        w.step()
    assert all(abs(w.block_matrix(n)[2, 3] - 0.2) < 1e-3 for n in ("c", "d"))
    points = [
        TrajectoryPoint(tool_down(0.8, 0.0, z), [], 2.0 + 0.6 * k)
        for k, z in enumerate((0.35, 0.25, 0.15, 0.08, 0.15, 0.25, 0.35))
    ]
    run = w.start_trajectory(TrajectoryGoal(list(w.arm_limits), points))
    seen = {}
    for k in range(150):  # 6 s at 25 Hz: backing at 0.2 m/s, turning one way and back
        for _ in range(8):
            w.command_velocity(-0.2, 0.3 if k < 75 else -0.3)
            w.step()
        ranges = w.scan()
        assert same_ranges(ranges, w.scan_all_rays()), f"scan {k} at {w.time_s:.2f} s"
        m = w.laser_matrix()
        _, bodies = w._cast(m[:3, 3], w._laser_local @ m[:3, :3].T, 0.05, 20.0)
        for body in bodies:
            seen[body] = seen.get(body, 0) + 1
    assert run.phase == run.SUCCEEDED, run.message
    assert w.base.pose[0] > 23.0  # it moved
    crate = w.obstacles["crate"][0]
    for body in (crate, w.blocks["c"], w.blocks["d"], w.robot):  # each was in the scans
        assert seen.get(body, 0) >= 20, (body, seen)
    w.close()
