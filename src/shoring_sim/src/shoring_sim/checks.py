"""Block poses against expected ones: distance, yaw error modulo pi, tilt, and whether it fell."""

import math
from dataclasses import dataclass

import numpy as np

TILT_FELL_RAD = math.radians(20.0)


@dataclass(frozen=True)
class BlockCheckResult:
    name: str
    matrix: np.ndarray  # 4x4 pose of the block centre in map
    distance_m: float  # NaN without an expected pose
    yaw_error_rad: float  # NaN without an expected pose
    tilt_rad: float
    fell: bool
    within: bool  # within both tolerances (True without an expected pose unless it fell)


def tilt_of(matrix):
    """Angle between the block's z axis and the vertical."""
    return math.acos(max(-1.0, min(1.0, float(matrix[2, 2]))))


def yaw_error_mod_pi(matrix, expected):
    """Yaw error about z in [0, pi/2]: a block looks the same turned by half a turn."""
    yaw = math.atan2(matrix[1, 0], matrix[0, 0])
    want = math.atan2(expected[1, 0], expected[0, 0])
    d = math.fmod(abs(yaw - want), math.pi)
    return min(d, math.pi - d)


def check_block(
    name, matrix, expected, position_tolerance_m, yaw_tolerance_rad, tilt_fell_rad=TILT_FELL_RAD
):
    """Fell: tilted beyond ``tilt_fell_rad``, or farther than the tolerance from ``expected``."""
    tilt = tilt_of(matrix)
    if expected is None:
        fell = tilt > tilt_fell_rad
        return BlockCheckResult(name, matrix, math.nan, math.nan, tilt, fell, not fell)
    distance = float(np.linalg.norm(matrix[:3, 3] - expected[:3, 3]))
    yaw_error = yaw_error_mod_pi(matrix, expected)
    fell = tilt > tilt_fell_rad or distance > position_tolerance_m
    within = not fell and yaw_error <= yaw_tolerance_rad
    return BlockCheckResult(name, matrix, distance, yaw_error, tilt, fell, within)


def at_rest(linear_m_s, angular_rad_s, linear_limit_m_s, angular_limit_rad_s):
    """Speeds of every body (arrays) below the limits."""
    return bool(
        np.all(np.asarray(linear_m_s) < linear_limit_m_s)
        and np.all(np.asarray(angular_rad_s) < angular_limit_rad_s)
    )
