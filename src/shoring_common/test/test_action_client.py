"""wait_for_result: a result that the simple client's callback dropped still counts."""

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


class FakeClient:
    """A SimpleActionClient whose DONE transition was dropped after ``done_after`` waits."""

    def __init__(self, clock, done_after=None, simple_done=False):
        self.clock, self.done_after, self.simple_done = clock, done_after, simple_done
        self.gh = FakeHandle()
        self.waits_s = []

    def wait_for_result(self, duration):
        self.waits_s.append(duration.to_sec())
        self.clock.t_s += duration.to_sec()
        if self.done_after is not None and len(self.waits_s) >= self.done_after:
            self.gh.state = actionlib.CommState.DONE
        return self.simple_done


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


def test_the_simple_clients_own_answer_is_taken_at_once():
    clock = FakeClock()
    client = FakeClient(clock, simple_done=True)
    assert wait_for_result(client, 5.0, now=clock)
    assert len(client.waits_s) == 1


def test_a_client_that_never_sent_a_goal_just_waits():
    clock = FakeClock()
    client = FakeClient(clock)
    client.gh = None
    assert not wait_for_result(client, 0.5, now=clock, slice_s=0.2)
