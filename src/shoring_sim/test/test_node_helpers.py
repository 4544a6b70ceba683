"""The node's pure helpers (needs the built shoring_msgs and rospy, as the node does)."""

import math

import numpy as np
import pytest

pytest.importorskip("shoring_msgs.msg")
from shoring_sim.ros.sim_node import map_to_odom, next_multiple, sim_time  # noqa: E402

from shoring_grounding.transforms import transform  # noqa: E402


def test_map_to_odom_matches_the_matrix_product():
    rng = np.random.default_rng(5)
    for _ in range(200):
        truth = (rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-math.pi, math.pi))
        odom = (rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-math.pi, math.pi))
        expected = transform(truth[0], truth[1], 0.0, truth[2]) @ np.linalg.inv(
            transform(odom[0], odom[1], 0.0, odom[2])
        )
        x, y, yaw = map_to_odom(truth, odom)
        assert x == pytest.approx(expected[0, 3], abs=1e-9)
        assert y == pytest.approx(expected[1, 3], abs=1e-9)
        assert math.cos(yaw) == pytest.approx(expected[0, 0], abs=1e-9)
        assert math.sin(yaw) == pytest.approx(expected[1, 0], abs=1e-9)
        # applied to the base's odom pose it gives the true pose
        base = transform(x, y, 0.0, yaw) @ transform(odom[0], odom[1], 0.0, odom[2])
        assert base[0, 3] == pytest.approx(truth[0], abs=1e-9)


def test_topics_with_related_rates_fall_due_at_the_same_steps():
    dt, due = 0.005, {0.02: [], 0.04: [], 1 / 30: []}
    next_at = dict.fromkeys(due, 0.0)
    for step in range(1, 100_001):  # 500 s of 5 ms steps
        now = step * dt
        for period in due:
            if now + 1e-9 >= next_at[period]:
                next_at[period] = next_multiple(now, period)
                due[period].append(step)
    # every scan step is an odom step, after 500 s too (the first of each at the first step)
    assert set(due[0.04]) <= set(due[0.02])
    assert due[0.04][-3:] == [99_984, 99_992, 100_000]
    for period, steps in due.items():  # each keeps its rate (1 / 30 s is no multiple of 5 ms)
        assert len(steps) == pytest.approx(500.0 / period, abs=1)


def test_stamps_of_a_period_are_a_whole_period_apart():
    """robot_state_publisher takes a joint_states message only a whole period (40 ms at 25 Hz)
    after the last one: stamps made of 5 ms steps must not come out a nanosecond short."""
    dt, every = 0.005, 8
    stamps = [sim_time(step * dt).to_nsec() for step in range(0, 200_001, every)]  # 1000 s
    assert set(np.diff(stamps)) == {40_000_000}
    assert sim_time(1234.5).secs == 1234 and sim_time(1234.5).nsecs == 500_000_000
