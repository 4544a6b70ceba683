"""Which laser rays can see a moving body: ray segments against axis-aligned rectangles.

While the base stands still the walls and obstacles give the same ranges scan after scan;
only rays that pass a moving body (the arm, a block) at the laser's height can change.
:func:`rays_meeting_boxes` picks those rays from the bodies' bounding boxes, for all rays and
boxes at once.
"""

import numpy as np


def rays_meeting_boxes(origin_xy_m, directions_xy, t_min, t_max, boxes):
    """Boolean [N]: the segment origin + t * direction, t in [t_min, t_max[i]], meets one of the
    axis-aligned rectangles ``boxes`` [(x_min, y_min, x_max, y_max)] (a slab test)."""
    directions = np.asarray(directions_xy, float).reshape(-1, 2)
    n = len(directions)
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    if n == 0 or len(boxes) == 0:
        return np.zeros(n, bool)
    t_max = np.broadcast_to(np.asarray(t_max, float), (n,))
    origin = np.asarray(origin_xy_m, float)
    low = boxes[:, None, 0:2] - origin  # [B, 1, 2]
    high = boxes[:, None, 2:4] - origin
    parallel = directions == 0  # [N, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = np.where(parallel, 0.0, 1.0 / np.where(parallel, 1.0, directions))
    a, b = low * inverse, high * inverse  # [B, N, 2]
    near, far = np.minimum(a, b), np.maximum(a, b)
    # a ray parallel to an axis stays inside that slab for every t, or never enters it
    inside = (low <= 0) & (high >= 0)  # [B, 1, 2]
    near = np.where(parallel, np.where(inside, -np.inf, np.inf), near)
    far = np.where(parallel, np.where(inside, np.inf, -np.inf), far)
    enter = np.maximum(near.max(axis=2), t_min)  # [B, N]
    leave = np.minimum(far.min(axis=2), t_max)
    return (enter <= leave).any(axis=0)
