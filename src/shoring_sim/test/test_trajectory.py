"""Goal checks and tolerances as arm_driver's TrajectoryExecutor."""

import math

import pytest

from shoring_sim import trajectory as t

LIMITS = {f"j{i}": t.JointLimits(f"j{i}", -2.0, 2.0, 1.0, 10.0) for i in (1, 2)}


def goal(points, **kw):
    return t.TrajectoryGoal(["j1", "j2"], [t.TrajectoryPoint(*p) for p in points], **kw)


@pytest.mark.parametrize(
    "g, code, text",
    [
        (t.TrajectoryGoal([], []), t.INVALID_JOINTS, "no joint names"),
        (
            t.TrajectoryGoal(["j1", "x"], [t.TrajectoryPoint([0, 0], [], 1)]),
            t.INVALID_JOINTS,
            "unknown joint 'x'",
        ),
        (
            t.TrajectoryGoal(["j1", "j1"], [t.TrajectoryPoint([0, 0], [], 1)]),
            t.INVALID_JOINTS,
            "named twice",
        ),
        (goal([]), t.INVALID_GOAL, "no points"),
        (goal([([0], [], 1)]), t.INVALID_GOAL, "1 positions for 2"),
        (goal([([0, 0], [], 1), ([0, 0], [], 1)]), t.INVALID_GOAL, "increase strictly"),
        (goal([([0, math.nan], [], 1)]), t.INVALID_GOAL, "outside its limits"),
        (goal([([0, 2.5], [], 1)]), t.INVALID_GOAL, "outside its limits"),
        (goal([([0, 0], [0, 3.0], 1)]), t.INVALID_GOAL, "exceeds its limit"),
    ],
)
def test_rejections(g, code, text):
    with pytest.raises(t.GoalRejected) as info:
        t.validate(g, LIMITS)
        t.with_start(g, {"j1": 0.0, "j2": 0.0}, LIMITS)
    assert info.value.code == code and text in info.value.message


def test_a_segment_too_fast_for_the_joint_is_rejected():
    g = goal([([1.5, 0], [], 1.0)])
    t.validate(g, LIMITS)
    with pytest.raises(t.GoalRejected, match="segment to point 0 needs 1.5 rad/s on j1"):
        t.with_start(g, {"j1": 0.0, "j2": 0.0}, LIMITS)


def test_sampling_is_linear_or_hermite():
    points = [t.TrajectoryPoint([0.0], [], 0.0), t.TrajectoryPoint([1.0], [], 2.0)]
    assert t.sample(points, 0.5) == ([0.25], [0.5])
    hermite = [t.TrajectoryPoint([0.0], [0.0], 0.0), t.TrajectoryPoint([1.0], [0.0], 2.0)]
    q, v = t.sample(hermite, 1.0)
    assert q[0] == pytest.approx(0.5) and v[0] == pytest.approx(0.75)
    assert t.sample(hermite, 5.0) == ([1.0], [0.0])


def run(g, track):
    points = t.with_start(g, {"j1": 0.0, "j2": 0.0}, LIMITS)
    r = t.TrajectoryRun(g, points, 0.0, t.TrajectoryDefaults())
    time_s = 0.0
    while r.phase == r.ACTIVE and time_s < 10:
        desired, _ = t.sample(points, time_s)
        r.update(time_s, {"j1": track(desired[0], time_s), "j2": desired[1]})
        time_s += 0.01
    return r


def test_goal_tolerance_after_the_goal_time_tolerance():
    g = goal([([1.0, 0.0], [], 1.0)])
    assert run(g, lambda q, _: q).phase == "succeeded"
    late = run(g, lambda q, _: q - 0.05)  # 0.05 rad short for ever
    assert late.phase == "aborted" and late.error_code == t.GOAL_TOLERANCE_VIOLATED
    assert "j1" in late.message and "0.5 s after the end" in late.message
    loose = run(
        goal([([1.0, 0.0], [], 1.0)], goal_tolerance_rad={"j1": 0.1}), lambda q, _: q - 0.05
    )
    assert loose.phase == "succeeded"


def test_path_tolerance_only_when_asked():
    off = lambda q, time_s: q + (0.2 if 0.3 < time_s < 0.5 else 0.0)  # noqa: E731
    assert run(goal([([1.0, 0.0], [], 1.0)]), off).phase == "succeeded"
    r = run(goal([([1.0, 0.0], [], 1.0)], path_tolerance_rad={"j1": 0.1}), off)
    assert r.error_code == t.PATH_TOLERANCE_VIOLATED and "j1" in r.message


def test_an_injected_fault_aborts_with_path_tolerance_violated():
    g = goal([([1.0, 0.0], [], 1.0)])
    points = t.with_start(g, {"j1": 0.0, "j2": 0.0}, LIMITS)
    r = t.TrajectoryRun(g, points, 0.0, t.TrajectoryDefaults(), fail_at_s=0.5)
    r.update(0.4, {"j1": 0.4, "j2": 0.0})
    assert r.phase == "active"
    r.update(0.5, {"j1": 0.5, "j2": 0.0})
    assert r.error_code == t.PATH_TOLERANCE_VIOLATED and "injected" in r.message
