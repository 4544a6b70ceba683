"""ParentAnsweredVerifier: pid's workers ask their checks of the parent, one at a time."""

import multiprocessing
import os
import threading

import pytest
from conftest import problem_path
from test_parallel_deepening import assert_same_as_id, no_hang  # noqa: F401 - a fixture

from shoring_task_planner import parent_checks
from shoring_task_planner.domains.shoring import ThesisPlacementRule
from shoring_task_planner.parent_checks import ParentAnsweredVerifier
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchOptions, Verdict, run_search
from shoring_task_planner.verifiers import CachingVerifier

pytestmark = pytest.mark.usefixtures("no_hang")  # a worker or thread left waiting fails


class ParentOnlyRule:
    """The thesis rule, as a client that works in its own process only (as the node's action
    client): a call from another process is written to ``strays`` and fails; ``most_at_once``
    is the most calls that were under way at one time."""

    def __init__(self, strays):
        self.rule = ThesisPlacementRule()
        self.owner = os.getpid()
        self.strays = strays
        self.calls = 0
        self.in_flight = 0
        self.most_at_once = 0
        self._lock = threading.Lock()

    def __call__(self, state, action):
        if os.getpid() != self.owner:
            with open(self.strays, "a") as stray:
                stray.write(f"{os.getpid()} {action}\n")
            raise RuntimeError("asked from a forked process")
        with self._lock:
            self.calls += 1
            self.in_flight += 1
            self.most_at_once = max(self.most_at_once, self.in_flight)
        try:
            return self.rule(state, action)
        finally:
            with self._lock:
                self.in_flight -= 1


@pytest.mark.parametrize("cache", [False, True])
def test_pid_asks_the_parent_and_plans_as_id(tmp_path, cache):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    options = SearchOptions.parse("length,toggle,action")
    sequential = run_search("id", problem, options, ThesisPlacementRule())
    strays = tmp_path / "strays.txt"
    inner = ParentOnlyRule(strays)
    forwarder = ParentAnsweredVerifier(inner, problem.domain)
    verifier = CachingVerifier(forwarder) if cache else forwarder
    try:
        parallel = run_search("pid", problem, options, verifier, workers=2)
    finally:
        forwarder.close()
    assert_same_as_id(sequential, parallel)
    assert parallel.found and len(parallel.plan) == 18
    assert not strays.exists(), strays.read_text()
    assert forwarder.answered > 0  # the workers' checks did come back to the parent
    assert inner.calls >= forwarder.answered
    assert inner.most_at_once == 1
    if cache:  # the workers' cache counts come back too: every check is a call or a hit
        assert verifier.calls + verifier.hits >= parallel.geometric_checks
        # a stopped worker's counts are lost, its checks were asked all the same
        assert verifier.calls <= inner.calls
        if parallel.extra["parallel"]["stopped_runs"] == 0:
            assert verifier.calls == inner.calls
    else:
        assert inner.calls >= parallel.geometric_checks


def test_a_fault_of_the_parents_verifier_ends_pid_naming_it():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    parent = os.getpid()

    def failing(state, action):
        if os.getpid() == parent and threading.current_thread() is not threading.main_thread():
            raise ConnectionError("geometric check server /gc died")
        return ThesisPlacementRule()(state, action)

    forwarder = ParentAnsweredVerifier(failing, problem.domain)
    try:
        with pytest.raises(RuntimeError, match=r"worker \d+ .*failed.*ParentCheckError.*/gc died"):
            run_search("pid", problem, SearchOptions.parse("length"), forwarder, workers=2)
    finally:
        forwarder.close()
    assert isinstance(forwarder.fault, ConnectionError)


class Gate:
    """A verifier that holds its first call until ``release`` is set."""

    def __init__(self):
        self.asked = []
        self.started = threading.Event()
        self.release = threading.Event()

    def __call__(self, state, action):
        self.asked.append(action)
        self.started.set()
        assert self.release.wait(30)
        return Verdict(True)


def test_a_stopped_workers_query_is_dropped():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    state = problem.initial_state()
    gate = Gate()
    forwarder = ParentAnsweredVerifier(gate, problem.domain)
    first_end, first_key = forwarder.open_channel()
    second_end, second_key = forwarder.open_channel()
    try:
        first_end.send((state.table, ("a",)))
        assert gate.started.wait(30)  # being asked
        second_end.send((state.table, ("b",)))  # waits behind it
        forwarder.close_channel(second_key)  # its worker is stopped: not asked
        forwarder.close_channel(first_key)  # stopped while being asked: answer not sent
        gate.release.set()
        with pytest.raises(EOFError):
            first_end.recv()
    finally:
        gate.release.set()
        forwarder.close()
    assert gate.asked == [("a",)]
    assert forwarder.dropped == 1 and forwarder.answered == 0


def _ask_and_report(forwarder, child_end, state):
    forwarder.attach(child_end)
    forwarder(state, ("a",))


def test_a_worker_exits_when_its_parent_end_is_gone():
    """A dead parent leaves the worker's pipe closed, as closing the parent's end does."""
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    gate = Gate()
    forwarder = ParentAnsweredVerifier(gate, problem.domain)
    child_end, key = forwarder.open_channel()
    worker = multiprocessing.get_context("fork").Process(
        target=_ask_and_report, args=(forwarder, child_end, problem.initial_state())
    )
    worker.start()
    child_end.close()
    try:
        assert gate.started.wait(30)  # the worker waits for its answer
        forwarder.close_channel(key)
        worker.join(30)
        assert worker.exitcode == 3
    finally:
        gate.release.set()
        forwarder.close()
        if worker.is_alive():
            worker.kill()


def test_only_the_owner_opens_channels():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    forwarder = ParentAnsweredVerifier(ThesisPlacementRule(), problem.domain)
    child_end, _key = forwarder.open_channel()
    forwarder.close()
    forwarder.attach(child_end)
    with pytest.raises(RuntimeError, match="only the process"):
        forwarder.open_channel()


class HeldEnd:
    """A parent end whose recv() waits for ``release`` (``fail``: then raises TypeError, as a
    recv() whose connection is closed under it does); ``closed_in_recv`` is set when close()
    comes while a recv() is under way."""

    def __init__(self, end, fail=False):
        self.end = end
        self.fail = fail
        self.reading = threading.Event()
        self.release = threading.Event()
        self.in_recv = False
        self.closed_in_recv = False

    def fileno(self):
        return self.end.fileno()

    def recv(self):
        self.in_recv = True
        self.reading.set()
        try:
            assert self.release.wait(30)
            if self.fail:
                raise TypeError("'NoneType' object cannot be interpreted as an integer")
            return self.end.recv()
        finally:
            self.in_recv = False

    def send(self, message):
        self.end.send(message)

    def close(self):
        self.closed_in_recv |= self.in_recv
        self.end.close()


def _held_pipes(monkeypatch, **held):
    made, real_pipe = [], multiprocessing.Pipe

    def pipe():
        parent_end, child_end = real_pipe()
        made.append(HeldEnd(parent_end, **held))
        return made[-1], child_end

    monkeypatch.setattr(parent_checks.multiprocessing, "Pipe", pipe)
    return made


def test_a_channel_closed_while_its_query_is_read_is_closed_after_the_read(monkeypatch):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    state = problem.initial_state()
    made = _held_pipes(monkeypatch)
    forwarder = ParentAnsweredVerifier(lambda state, action: Verdict(True), problem.domain)
    child_end, key = forwarder.open_channel()
    try:
        child_end.send((state.table, ("a",)))
        assert made[0].reading.wait(30)
        forwarder.close_channel(key)  # the worker is stopped while its query is read
        made[0].release.set()
        with pytest.raises(EOFError):  # closed once read, and no answer
            child_end.recv()
        assert not made[0].closed_in_recv
        assert forwarder.dropped == 1 and forwarder.answered == 0
        made.clear()
        monkeypatch.undo()
        other_end, _key = forwarder.open_channel()  # the thread answers the next worker
        other_end.send((state.table, ("b",)))
        assert other_end.recv() == ("verdict", Verdict(True))
    finally:
        for end in made:
            end.release.set()
        forwarder.close()


def test_a_failed_read_closes_that_channel_and_the_thread_goes_on(monkeypatch, caplog):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    state = problem.initial_state()
    made = _held_pipes(monkeypatch, fail=True)
    forwarder = ParentAnsweredVerifier(lambda state, action: Verdict(True), problem.domain)
    child_end, _key = forwarder.open_channel()
    try:
        child_end.send((state.table, ("a",)))
        made[0].release.set()
        # its worker sees its pipe closed (reset: its query was not read) and exits
        with pytest.raises((EOFError, ConnectionResetError)):
            child_end.recv()
        monkeypatch.undo()
        other_end, _key = forwarder.open_channel()
        other_end.send((state.table, ("b",)))
        assert other_end.recv() == ("verdict", Verdict(True))
    finally:
        made[0].release.set()
        forwarder.close()
    assert "answering a worker's query failed" in caplog.text
    assert "TypeError" in caplog.text
