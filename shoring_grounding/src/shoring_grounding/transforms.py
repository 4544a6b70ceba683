"""Homogeneous transforms in the plane of the floor, as eq. 4.37/4.38: T = Translation * Rotation.

All transforms are 4x4 numpy arrays; positions in metres, angles in radians.
Quaternions are (x, y, z, w), the order of geometry_msgs/Quaternion.
"""

import math

import numpy as np


def transform(x=0.0, y=0.0, z=0.0, yaw=0.0):
    """Eq. 4.38: translation (x, y, z) times a rotation of ``yaw`` about z."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array(
        [[c, -s, 0.0, x], [s, c, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]], dtype=float
    )


def rotation_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array(
        [[1.0, 0.0, 0.0, 0.0], [0.0, c, -s, 0.0], [0.0, s, c, 0.0], [0.0, 0.0, 0.0, 1.0]]
    )


def inverse(matrix):
    """Inverse of a rigid transform (R^T, -R^T t)."""
    rotation, translation = matrix[:3, :3], matrix[:3, 3]
    result = np.eye(4)
    result[:3, :3] = rotation.T
    result[:3, 3] = -rotation.T @ translation
    return result


def compose(*matrices):
    result = np.eye(4)
    for matrix in matrices:
        result = result @ matrix
    return result


def yaw_of(matrix):
    return math.atan2(matrix[1, 0], matrix[0, 0])


def normalize_angle(angle):
    """The same angle in (-pi, pi]."""
    angle = math.fmod(angle + math.pi, 2.0 * math.pi)
    if angle <= 0.0:
        angle += 2.0 * math.pi
    return angle - math.pi


def quaternion_of(matrix):
    """(x, y, z, w) of the rotation part, w >= 0."""
    r = matrix[:3, :3]
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        w, x, y, z = (
            0.25 * s,
            (r[2, 1] - r[1, 2]) / s,
            (r[0, 2] - r[2, 0]) / s,
            (r[1, 0] - r[0, 1]) / s,
        )
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        w, x, y, z = (
            (r[2, 1] - r[1, 2]) / s,
            0.25 * s,
            (r[0, 1] + r[1, 0]) / s,
            (r[0, 2] + r[2, 0]) / s,
        )
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        w, x, y, z = (
            (r[0, 2] - r[2, 0]) / s,
            (r[0, 1] + r[1, 0]) / s,
            0.25 * s,
            (r[1, 2] + r[2, 1]) / s,
        )
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        w, x, y, z = (
            (r[1, 0] - r[0, 1]) / s,
            (r[0, 2] + r[2, 0]) / s,
            (r[1, 2] + r[2, 1]) / s,
            0.25 * s,
        )
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    return (x, y, z, w)


def matrix_of(position, quaternion):
    """The transform of a position (x, y, z) and a unit quaternion (x, y, z, w)."""
    x, y, z, w = quaternion
    result = np.eye(4)
    result[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    result[:3, 3] = position
    return result


class Pose:
    """A pose read off a transform: position in metres, yaw in radians, quaternion (x, y, z, w)."""

    __slots__ = ("matrix",)

    def __init__(self, matrix):
        self.matrix = np.asarray(matrix, dtype=float)

    @property
    def position(self):
        return tuple(float(v) for v in self.matrix[:3, 3])

    @property
    def x(self):
        return float(self.matrix[0, 3])

    @property
    def y(self):
        return float(self.matrix[1, 3])

    @property
    def z(self):
        return float(self.matrix[2, 3])

    @property
    def yaw(self):
        return yaw_of(self.matrix)

    @property
    def quaternion(self):
        return quaternion_of(self.matrix)

    def relative_to(self, frame):
        """This pose expressed in ``frame`` (a Pose in the same parent): frame^-1 * self."""
        return Pose(inverse(frame.matrix) @ self.matrix)

    def as_dict(self):
        qx, qy, qz, qw = self.quaternion
        return {
            "x": self.x,
            "y": self.y,
            "z": self.z,
            "yaw_rad": self.yaw,
            "quaternion": {"x": qx, "y": qy, "z": qz, "w": qw},
        }

    def __repr__(self):
        return f"Pose(x={self.x:.4f}, y={self.y:.4f}, z={self.z:.4f}, yaw={self.yaw:.4f})"
