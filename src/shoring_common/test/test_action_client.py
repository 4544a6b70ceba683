"""wait_for_result: only the goal handle's own state ends the wait."""

import threading

import pytest

actionlib = pytest.importorskip("actionlib", reason="actionlib is not installed")

from shoring_common.ros.action_client import wait_for_result  # noqa: E402


class FakeClock:
    def __init__(self):
        self.t_s = 100.0

    def __call__(self):
        return self.t_s


class FakeHandle:
    def __init__(self):
        self.state = actionlib.CommState.ACTIVE

    def get_comm_state(self):
        return self.state


class FakeCondition:
    """The simple client's done condition; each wait advances the fake clock."""

    def __init__(self, client):
        self.client = client
        self.lock = threading.Lock()

    def __enter__(self):
        self.lock.acquire()
        return self

    def __exit__(self, *exc):
        self.lock.release()

    def wait(self, duration_s):
        client = self.client
        client.waits_s.append(duration_s)
        client.clock.t_s += duration_s
        if client.done_after is not None and len(client.waits_s) >= client.done_after:
            client.gh.state = actionlib.CommState.DONE


class FakeClient:
    """A SimpleActionClient whose goal handle turns DONE after ``done_after`` waits; its
    ``simple_state`` is whatever a test sets (it must not matter)."""

    def __init__(self, clock, done_after=None, simple_state=actionlib.SimpleGoalState.PENDING):
        self.clock, self.done_after = clock, done_after
        self.simple_state = simple_state
        self.gh = FakeHandle()
        self.waits_s = []
        self.done_condition = FakeCondition(self)


def test_a_done_goal_handle_ends_the_wait_although_the_simple_state_never_changed():
    clock = FakeClock()
    client = FakeClient(clock, done_after=3)
    assert wait_for_result(client, 30.0, now=clock, slice_s=0.2)
    assert len(client.waits_s) == 3
    assert clock.t_s == pytest.approx(100.6)


def test_no_result_is_false_after_the_timeout_and_no_slice_overruns_it():
    clock = FakeClock()
    client = FakeClient(clock)
    assert not wait_for_result(client, 1.0, now=clock, slice_s=0.3)
    assert clock.t_s == pytest.approx(101.0)
    assert client.waits_s[-1] == pytest.approx(0.1)


def test_a_simple_state_done_left_by_the_previous_goal_does_not_end_the_wait():
    clock = FakeClock()
    client = FakeClient(clock, done_after=5, simple_state=actionlib.SimpleGoalState.DONE)
    assert wait_for_result(client, 5.0, now=clock, slice_s=0.1)
    assert len(client.waits_s) == 5


def test_a_done_handle_is_taken_without_waiting():
    clock = FakeClock()
    client = FakeClient(clock)
    client.gh.state = actionlib.CommState.DONE
    assert wait_for_result(client, 5.0, now=clock)
    assert client.waits_s == []


def test_a_client_that_never_sent_a_goal_just_waits():
    clock = FakeClock()
    client = FakeClient(clock)
    client.gh = None
    assert not wait_for_result(client, 0.5, now=clock, slice_s=0.2)
