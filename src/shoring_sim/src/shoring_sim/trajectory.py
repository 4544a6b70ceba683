"""Joint trajectories as arm_driver follows them (shoring_can_driver's TrajectoryExecutor).

Same goal checks, interpolation and tolerance semantics, so that a client cannot tell the
simulation from the driver: points are interpolated cubic Hermite where velocities are given,
linearly otherwise, from the arm's position at the start (prepended when the first point lies
in the future). Tolerances per joint: > 0 a tolerance, 0 the default, < 0 no check
(control_msgs/JointTolerance). Path tolerance is checked until the last point's time, then
every joint must come within its goal tolerance before ``goal_time_tolerance_s`` passes.
"""

import math
from dataclasses import dataclass, field

# control_msgs/FollowJointTrajectoryResult error codes
SUCCESSFUL = 0
INVALID_GOAL = -1
INVALID_JOINTS = -2
OLD_HEADER_TIMESTAMP = -3
PATH_TOLERANCE_VIOLATED = -4
GOAL_TOLERANCE_VIOLATED = -5


@dataclass(frozen=True)
class JointLimits:
    name: str
    lower_rad: float
    upper_rad: float
    velocity_rad_s: float
    effort: float


@dataclass
class TrajectoryPoint:
    positions: list
    velocities: list  # empty: linear interpolation
    time_from_start_s: float


@dataclass
class TrajectoryGoal:
    joint_names: list
    points: list
    path_tolerance_rad: dict = field(default_factory=dict)
    goal_tolerance_rad: dict = field(default_factory=dict)
    goal_time_tolerance_s: float = 0.0
    start_s: float | None = None  # sim time to start at; None: at once


@dataclass(frozen=True)
class TrajectoryDefaults:
    path_tolerance_rad: float = -1.0  # no path check unless the goal asks for one
    goal_tolerance_rad: float = 0.01
    goal_time_tolerance_s: float = 0.5


class GoalRejected(Exception):
    def __init__(self, code, message):
        super().__init__(message)
        self.code, self.message = code, message


def _fmt(x):
    return f"{x:g}"


def validate(goal, limits):
    """Raises :class:`GoalRejected` (INVALID_JOINTS / INVALID_GOAL) as arm_driver would."""
    if not goal.joint_names:
        raise GoalRejected(INVALID_JOINTS, "no joint names")
    seen = set()
    for name in goal.joint_names:
        if name not in limits:
            known = ", ".join(limits)
            raise GoalRejected(
                INVALID_JOINTS, f"unknown joint '{name}' (this controller has {known})"
            )
        if name in seen:
            raise GoalRejected(INVALID_JOINTS, f"joint '{name}' named twice")
        seen.add(name)
    if not goal.points:
        raise GoalRejected(INVALID_GOAL, "trajectory has no points")
    n = len(goal.joint_names)
    previous_t = -1.0
    for i, p in enumerate(goal.points):
        at = f"point {i}"
        if len(p.positions) != n:
            raise GoalRejected(
                INVALID_GOAL, f"{at} has {len(p.positions)} positions for {n} joints"
            )
        if p.velocities and len(p.velocities) != n:
            raise GoalRejected(
                INVALID_GOAL, f"{at} has {len(p.velocities)} velocities for {n} joints"
            )
        t = p.time_from_start_s
        if not math.isfinite(t) or t <= previous_t or (i == 0 and t < 0):
            raise GoalRejected(
                INVALID_GOAL,
                f"{at}: time_from_start must increase strictly (got {_fmt(t)} s after "
                f"{_fmt(previous_t)} s)",
            )
        previous_t = t
        for j, name in enumerate(goal.joint_names):
            c = limits[name]
            q = p.positions[j]
            if not math.isfinite(q) or q < c.lower_rad or q > c.upper_rad:
                raise GoalRejected(
                    INVALID_GOAL,
                    f"{at}: {name} at {_fmt(q)} rad is outside its limits "
                    f"[{_fmt(c.lower_rad)}, {_fmt(c.upper_rad)}]",
                )
            if p.velocities and not (abs(p.velocities[j]) <= c.velocity_rad_s * 1.001):
                raise GoalRejected(
                    INVALID_GOAL,
                    f"{at}: {name} velocity {_fmt(p.velocities[j])} rad/s exceeds its limit "
                    f"{_fmt(c.velocity_rad_s)} rad/s",
                )


def with_start(goal, current, limits):
    """The points to follow: the current position prepended when the first point is later;
    raises :class:`GoalRejected` when a segment needs more than a joint's speed limit."""
    points = []
    first = goal.points[0]
    if first.time_from_start_s > 0:
        now = TrajectoryPoint(
            [current[name] for name in goal.joint_names],
            [0.0] * len(goal.joint_names) if first.velocities else [],
            0.0,
        )
        points.append(now)
    points.extend(goal.points)
    offset = 1 if first.time_from_start_s > 0 else 0
    for i in range(1, len(points)):
        dt = points[i].time_from_start_s - points[i - 1].time_from_start_s
        for j, name in enumerate(goal.joint_names):
            v = abs(points[i].positions[j] - points[i - 1].positions[j]) / dt
            limit = limits[name].velocity_rad_s
            if v > limit * 1.001:
                raise GoalRejected(
                    INVALID_GOAL,
                    f"segment to point {i - offset} needs {v:g} rad/s on {name} "
                    f"(limit {limit:g} rad/s)",
                )
    return points


def sample(points, t):
    """Positions and velocities of the interpolated trajectory at ``t`` from its start."""
    n = len(points[0].positions)
    if t <= points[0].time_from_start_s:
        return list(points[0].positions), [0.0] * n
    if t >= points[-1].time_from_start_s:
        last = points[-1]
        return list(last.positions), list(last.velocities) if last.velocities else [0.0] * n
    i = 0
    while points[i + 1].time_from_start_s < t:
        i += 1
    a, b = points[i], points[i + 1]
    h = b.time_from_start_s - a.time_from_start_s
    s = (t - a.time_from_start_s) / h
    positions, velocities = [0.0] * n, [0.0] * n
    hermite = bool(a.velocities) and bool(b.velocities)
    for j in range(n):
        p0, p1 = a.positions[j], b.positions[j]
        if not hermite:
            positions[j] = p0 + s * (p1 - p0)
            velocities[j] = (p1 - p0) / h
            continue
        m0, m1 = a.velocities[j] * h, b.velocities[j] * h
        s2, s3 = s * s, s * s * s
        positions[j] = (
            (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1
        ) + (s3 - s2) * m1
        velocities[j] = (
            (6 * s2 - 6 * s) * p0
            + (3 * s2 - 4 * s + 1) * m0
            + (-6 * s2 + 6 * s) * p1
            + (3 * s2 - 2 * s) * m1
        ) / h
    return positions, velocities


class TrajectoryRun:
    """One accepted goal being followed: targets per step, and its outcome."""

    ACTIVE, SUCCEEDED, ABORTED, PREEMPTED = "active", "succeeded", "aborted", "preempted"

    def __init__(self, goal, points, start_s, defaults, fail_at_s=None):
        self.goal, self.points, self.start_s, self.defaults = goal, points, start_s, defaults
        self.phase = self.ACTIVE
        self.error_code = SUCCESSFUL
        self.message = ""
        self.fail_at_s = fail_at_s  # injected fault: abort at this time from the start
        self.desired, self.desired_velocity, self.actual, self.error = [], [], [], []
        self.time_s = 0.0

    def _tolerance(self, given, name, fallback):
        value = given.get(name, 0.0)
        return fallback if value == 0.0 else value

    def targets(self, now_s, dt):
        """Position and velocity targets for the step from now_s to now_s + dt."""
        return sample(self.points, now_s + dt - self.start_s)

    def update(self, now_s, actual):
        """Checks tolerances at now_s with the measured positions (dict name -> rad)."""
        if self.phase != self.ACTIVE:
            return
        t = now_s - self.start_s
        if t < 0:
            return
        names = self.goal.joint_names
        self.time_s = t
        self.desired, self.desired_velocity = sample(self.points, t)
        self.actual = [actual[n] for n in names]
        self.error = [d - a for d, a in zip(self.desired, self.actual)]
        end_s = self.points[-1].time_from_start_s
        if self.fail_at_s is not None and t >= self.fail_at_s:
            self._finish(
                self.ABORTED,
                PATH_TOLERANCE_VIOLATED,
                f"path tolerance violated: injected fault (scenario arm_goal_fails) at t={t:.3f} s",
            )
            return
        if t <= end_s:
            for j, name in enumerate(names):
                tol = self._tolerance(
                    self.goal.path_tolerance_rad, name, self.defaults.path_tolerance_rad
                )
                if tol > 0 and abs(self.error[j]) > tol:
                    self._finish(
                        self.ABORTED,
                        PATH_TOLERANCE_VIOLATED,
                        f"path tolerance violated: {name} is {self.error[j]:g} rad off the "
                        f"trajectory at t={t:g} s (tolerance {tol:g} rad)",
                    )
                    return
            return
        worst = ""
        for j, name in enumerate(names):
            tol = self._tolerance(
                self.goal.goal_tolerance_rad, name, self.defaults.goal_tolerance_rad
            )
            err = self.points[-1].positions[j] - self.actual[j]
            if tol > 0 and abs(err) > tol:
                worst = f"{name} is {err:g} rad from its goal (tolerance {tol:g} rad)"
                break
        if not worst:
            self._finish(self.SUCCEEDED, SUCCESSFUL, "")
            return
        late_s = (
            self.goal.goal_time_tolerance_s
            if self.goal.goal_time_tolerance_s != 0.0
            else self.defaults.goal_time_tolerance_s
        )
        if late_s >= 0 and t > end_s + late_s:
            self._finish(
                self.ABORTED,
                GOAL_TOLERANCE_VIOLATED,
                f"goal tolerance violated {late_s:g} s after the end: {worst}",
            )

    def cancel(self):
        if self.phase == self.ACTIVE:
            self._finish(self.PREEMPTED, SUCCESSFUL, "canceled")

    def _finish(self, phase, code, message):
        self.phase, self.error_code, self.message = phase, code, message

    @property
    def hold(self):
        """After an abort the arm holds where it is (as arm_driver does)."""
        return self.phase != self.ACTIVE
