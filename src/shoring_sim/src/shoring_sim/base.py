"""The Forbot base as a kinematic differential drive: limits, command timeout, odometry.

The base follows the last ``cmd_vel`` the way base_driver does: the command is turned into
left/right wheel speeds, both scaled down together when one exceeds the wheel speed limit
(base_driver's ``wheelSpeedsFor``), and dropped to zero after ``cmd_timeout_s`` without a new
command. On top of the driver, the wheel speeds change at most at the acceleration limits.
Odometry integrates the wheel motion with an optional scale error and Gaussian noise (drift).
"""

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BaseLimits:
    wheel_radius_m: float = 0.1  # base_driver's ~wheel_radius_m default
    track_width_m: float = 0.5  # base_driver's ~track_width_m default
    max_wheel_speed_rad_s: float = 12.0  # forbot_bus.yaml max_velocity_rad_s
    max_linear_accel_m_s2: float = 2.5  # move_base's DWA acc_lim_x
    max_angular_accel_rad_s2: float = 3.2  # move_base's DWA acc_lim_theta
    cmd_timeout_s: float = 0.5  # base_driver's ~cmd_timeout_s default

    def check(self):
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"base limit {name} must be finite and > 0, got {value!r}")


@dataclass(frozen=True)
class OdomDrift:
    linear_scale_error: float = 0.0  # odometry reads (1 + e) times the true distance
    angular_scale_error: float = 0.0
    linear_noise_m_per_m: float = 0.0  # standard deviation per metre driven
    angular_noise_rad_per_rad: float = 0.0

    def check(self):
        for name, value in vars(self).items():
            if not math.isfinite(value) or ("noise" in name and value < 0):
                raise ValueError(f"odometry drift {name} must be finite (noise >= 0): {value!r}")


def normalize_angle(a):
    return math.atan2(math.sin(a), math.cos(a))


def integrate(x, y, yaw, v, w, dt):
    """Exact arc of a unicycle moving at (v, w) for dt."""
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    r = v / w
    yaw2 = yaw + w * dt
    return x + r * (math.sin(yaw2) - math.sin(yaw)), y - r * (math.cos(yaw2) - math.cos(yaw)), yaw2


class DiffDriveBase:
    """Commanded twist to wheel speeds to motion; the true pose and the odometry pose."""

    def __init__(self, limits=BaseLimits(), drift=OdomDrift(), start=(0.0, 0.0, 0.0), seed=0):
        limits.check()
        drift.check()
        self.limits, self.drift = limits, drift
        self.pose = tuple(float(v) for v in start)  # true pose in map
        self.odom = (0.0, 0.0, 0.0)  # odometry pose in odom (starts at the origin)
        self.wheel_target_rad_s = (0.0, 0.0)
        self.wheel_rad_s = (0.0, 0.0)  # left, right
        self.wheel_angle_rad = (0.0, 0.0)
        self.last_command_s = -math.inf
        self.collisions = 0
        self._rng = np.random.default_rng(seed)

    def wheel_speeds_for(self, v, w):
        lim = self.limits
        v = v if math.isfinite(v) else 0.0
        w = w if math.isfinite(w) else 0.0
        left = (v - w * lim.track_width_m / 2) / lim.wheel_radius_m
        right = (v + w * lim.track_width_m / 2) / lim.wheel_radius_m
        peak = max(abs(left), abs(right))
        if peak > lim.max_wheel_speed_rad_s:
            scale = lim.max_wheel_speed_rad_s / peak
            left, right = left * scale, right * scale
        return left, right

    def command(self, v, w, now_s):
        self.wheel_target_rad_s = self.wheel_speeds_for(v, w)
        self.last_command_s = now_s

    def twist(self, wheels=None):
        left, right = self.wheel_rad_s if wheels is None else wheels
        r, b = self.limits.wheel_radius_m, self.limits.track_width_m
        return r * (left + right) / 2, r * (right - left) / b

    def _accelerated(self, dt):
        """Wheel speeds after dt toward the target, within the acceleration limits."""
        target = self.wheel_target_rad_s
        v0, w0 = self.twist()
        v1, w1 = self.twist(target)
        lim = self.limits
        dv, dw = v1 - v0, w1 - w0
        # the same fraction of the step for both, so the path keeps its curvature
        fraction = 1.0
        if abs(dv) > lim.max_linear_accel_m_s2 * dt:
            fraction = min(fraction, lim.max_linear_accel_m_s2 * dt / abs(dv))
        if abs(dw) > lim.max_angular_accel_rad_s2 * dt:
            fraction = min(fraction, lim.max_angular_accel_rad_s2 * dt / abs(dw))
        v, w = v0 + fraction * dv, w0 + fraction * dw
        return (v - w * lim.track_width_m / 2) / lim.wheel_radius_m, (
            v + w * lim.track_width_m / 2
        ) / lim.wheel_radius_m

    def propose(self, dt, now_s):
        """The next true pose and wheel speeds, without applying them (for a collision check)."""
        if now_s - self.last_command_s > self.limits.cmd_timeout_s:
            self.wheel_target_rad_s = (0.0, 0.0)
        wheels = self._accelerated(dt)
        v, w = self.twist(wheels)
        return integrate(*self.pose, v, w, dt), wheels

    def apply(self, pose, wheels, dt):
        """Moves to ``pose`` with ``wheels``; wheel angles and odometry follow the motion."""
        v, w = self.twist(wheels)
        self.wheel_rad_s = wheels
        self.pose = (pose[0], pose[1], normalize_angle(pose[2]))
        self.wheel_angle_rad = tuple(a + s * dt for a, s in zip(self.wheel_angle_rad, wheels))
        d = self.drift
        v_odom = v * (1.0 + d.linear_scale_error)
        w_odom = w * (1.0 + d.angular_scale_error)
        if d.linear_noise_m_per_m > 0 and v != 0:
            v_odom += self._rng.normal(0.0, d.linear_noise_m_per_m * math.sqrt(abs(v) / dt))
        if d.angular_noise_rad_per_rad > 0 and w != 0:
            w_odom += self._rng.normal(0.0, d.angular_noise_rad_per_rad * math.sqrt(abs(w) / dt))
        x, y, yaw = integrate(*self.odom, v_odom, w_odom, dt)
        self.odom = (x, y, normalize_angle(yaw))

    def stop(self):
        """A collision: the base stands still (wheels stopped, command dropped)."""
        self.wheel_rad_s = (0.0, 0.0)
        self.wheel_target_rad_s = (0.0, 0.0)
        self.collisions += 1


def footprint_corners(pose, length_m, width_m):
    """Corners (4 x 2) of a rectangular footprint centred on the base pose."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = length_m / 2, width_m / 2
    local = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
    return local @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def rectangles_overlap(a, b):
    """Separating-axis test of two convex quadrilaterals (4 x 2 corner arrays)."""
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return False
    return True


def footprint_hits_grid(corners, grid):
    """True when an occupied cell of the occupancy grid lies inside the footprint."""
    x0, y0 = corners.min(axis=0)
    x1, y1 = corners.max(axis=0)
    if not grid.any_occupied_in(x0, y0, x1, y1):
        return False
    res, (ox, oy) = grid.resolution_m, grid.origin_xy_m
    r0, c0 = grid.cell_of(x0, y0)
    r1, c1 = grid.cell_of(x1, y1)
    r0, c0, r1, c1 = max(r0, 0), max(c0, 0), min(r1, grid.rows - 1), min(c1, grid.cols - 1)
    rows, cols = np.nonzero(grid.occupied[r0 : r1 + 1, c0 : c1 + 1])
    for r, c in zip(rows + r0, cols + c0):
        cx, cy = ox + c * res, oy + r * res
        cell = np.array([[cx + res, cy + res], [cx, cy + res], [cx, cy], [cx + res, cy]])
        if rectangles_overlap(corners, cell):
            return True
    return False
