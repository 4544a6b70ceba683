import math
import threading

import pytest
from shoring_common.polling import wait_until


class FakeClock:
    """A clock that advances only when the waiter sleeps, so no test depends on real time."""

    def __init__(self):
        self.now_s = 0.0
        self.sleeps = []

    def __call__(self):
        return self.now_s

    def sleep(self, seconds):
        self.sleeps.append(seconds)
        self.now_s += seconds


def test_returns_the_first_truthy_value_of_the_condition():
    clock = FakeClock()
    values = iter([None, [], ["scan"]])
    found = wait_until(lambda: next(values), 10.0, poll_s=0.5, clock=clock, sleep=clock.sleep)
    assert found == ["scan"]
    assert clock.sleeps == [0.5, 0.5]


def test_gives_up_after_the_timeout_with_none():
    clock = FakeClock()
    assert wait_until(lambda: False, 1.0, poll_s=0.25, clock=clock, sleep=clock.sleep) is None
    assert clock.now_s == pytest.approx(1.0)


def test_a_zero_timeout_still_looks_once():
    clock = FakeClock()
    assert wait_until(lambda: "there", 0.0, clock=clock, sleep=clock.sleep) == "there"
    assert wait_until(lambda: None, 0.0, clock=clock, sleep=clock.sleep) is None
    assert clock.sleeps == []


def test_stop_ends_the_wait_early():
    clock = FakeClock()
    assert (
        wait_until(lambda: None, 100.0, clock=clock, sleep=clock.sleep, stop=lambda: True) is None
    )
    assert clock.sleeps == []


def test_the_condition_runs_under_the_lock():
    lock = threading.Lock()
    held = []
    wait_until(lambda: held.append(lock.locked()) or True, 1.0, lock=lock)
    assert held == [True]


@pytest.mark.parametrize(
    "field,value",
    [("timeout_s", math.nan), ("timeout_s", -1.0), ("poll_s", math.inf), ("poll_s", "0.1")],
)
def test_bad_durations_are_refused_by_name(field, value):
    kwargs = {"timeout_s": 1.0, "poll_s": 0.1, field: value}
    with pytest.raises(ValueError, match=field):
        wait_until(lambda: True, **kwargs)
