"""Joint angles of the LWA4P for a tool pointing straight down (the tests' own small IK).

The URDF's geometry (shoring_description): foot at (0.30, 0, 0.36) in base_link, shoulder
0.205 m above it, upper arm 0.350 m, forearm 0.305 m, wrist centre to gripper_tcp 0.232 m.
Joints 2, 3, 5 tilt forward for positive angles; with joint 1 at q1 the arm points at
atan2(y, x - 0.30). Elbow up. Used to write trajectories whose end the tests know.
"""

import math

FOOT_X_M, FOOT_Z_M, SHOULDER_M = 0.30, 0.36, 0.205
UPPER_M, FORE_M, WRIST_TO_TCP_M = 0.350, 0.305, 0.232


def tool_down(x_m, y_m, z_m, wrist_yaw_rad=0.0):
    """[q1..q6] putting gripper_tcp at (x, y, z) in base_link, pointing down."""
    q1 = math.atan2(y_m, x_m - FOOT_X_M)
    r = math.hypot(x_m - FOOT_X_M, y_m)
    dz = z_m - FOOT_Z_M - SHOULDER_M + WRIST_TO_TCP_M
    d = (r * r + dz * dz - UPPER_M**2 - FORE_M**2) / (2 * UPPER_M * FORE_M)
    if not -1.0 <= d <= 1.0:
        raise ValueError(f"({x_m}, {y_m}, {z_m}) is out of reach")
    q3 = math.acos(d)
    q2 = math.atan2(r, dz) - math.atan2(FORE_M * math.sin(q3), UPPER_M + FORE_M * math.cos(q3))
    q5 = math.pi - q2 - q3
    return [q1, q2, q3, 0.0, q5, wrist_yaw_rad]
