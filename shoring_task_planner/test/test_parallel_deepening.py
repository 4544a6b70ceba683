"""Parallel iterative deepening (pid): the plan and counts of id, from parallel processes that
share the subtrees of each bound."""

import json
import multiprocessing
import os
import random
import signal
import sys
import threading
import time
import zlib

import pytest
from conftest import problem_path

from shoring_task_planner.cli import main
from shoring_task_planner.domains.shoring import ThesisPlacementRule
from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.problem_io import load_problem, load_problem_text
from shoring_task_planner.search import (
    SearchLimits,
    SearchOptions,
    parallel_iterative_deepening,
    run_search,
)
from shoring_task_planner.strips import Domain, Operator, Problem
from shoring_task_planner.verifiers import CachingVerifier


def assert_same_as_id(sequential, parallel):
    assert parallel.status == sequential.status
    assert parallel.plan == sequential.plan
    assert parallel.length_bound == sequential.length_bound
    for count in ("planning_steps", "geometric_checks", "rejected", "expansions"):
        assert getattr(parallel, count) == getattr(sequential, count), count
    assert [
        (i.length_bound, i.planning_steps, i.geometric_checks, i.found) for i in parallel.iterations
    ] == [
        (i.length_bound, i.planning_steps, i.geometric_checks, i.found)
        for i in sequential.iterations
    ]
    assert parallel.extra["parallel"]["counts"] == "id"
    assert parallel.extra["parallel"]["work_steps"] >= parallel.planning_steps


@pytest.fixture
def no_hang():
    """A test that waits for a stopped worker would hang: fail it instead."""

    def expire(*_):
        raise TimeoutError("parallel deepening did not return: a worker was not stopped")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(120)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize("workers,subtrees", [(1, None), (2, None), (3, None), (2, 1), (2, 40)])
def test_pid_finds_the_plan_of_id_table_6_4(workers, subtrees):
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    sequential = run_search("id", problem)
    parallel = parallel_iterative_deepening(problem, workers=workers, subtrees=subtrees)
    assert parallel.found and parallel.length_bound == 9
    assert_same_as_id(sequential, parallel)
    if subtrees != 1:  # bound 8 (827,142 of the 1,343,142 steps) was shared out
        assert parallel.extra["parallel"]["split_depths"]["8"] >= 1


@pytest.mark.parametrize(
    "name", ["shoring_table6_1_variant3.yaml", "shoring_table6_1_variant4.yaml"]
)
def test_pid_with_the_thesis_rule_in_its_workers(name):
    problem = load_problem(problem_path(name))
    sequential = run_search("id", problem, verifier=ThesisPlacementRule())
    parallel = run_search("pid", problem, verifier=ThesisPlacementRule(), workers=2)
    assert parallel.found and sequential.rejected > 0
    assert_same_as_id(sequential, parallel)


class HashedVerifier:
    """Rejects a fixed share of (state, action) pairs, the same in every process."""

    def __init__(self, seed, share):
        self.seed, self.share = seed, share

    def __call__(self, state, action):
        key = zlib.crc32(repr((self.seed, sorted(state.atoms()), action)).encode())
        return key % 1000 >= self.share * 1000


def test_pid_equals_id_on_random_small_problems():
    rng = random.Random(11)
    for case in range(12):
        positions = rng.choice([4, 6, 8])
        infeasible = [
            f"possiblePos(tower,n,{i})" for i in range(2, positions + 1) if rng.random() < 0.25
        ]
        text = make_problem_text(1, 2, positions, rng.randint(1, 3), infeasible)
        problem = load_problem_text(text, f"random_{case}.yaml")
        options = SearchOptions.parse(rng.choice(["length,toggle,action", "length,action"]))
        verifier = HashedVerifier(case, rng.choice([0.0, 0.2, 0.4]))
        bound = rng.randint(5, 10)
        sequential = run_search("id", problem, options, verifier, length_bound=bound)
        parallel = parallel_iterative_deepening(
            problem,
            options,
            verifier,
            length_bound=bound,
            workers=rng.randint(1, 3),
            subtrees=rng.choice([None, 1, 3, 50]),
        )
        assert_same_as_id(sequential, parallel)


class CountingVerifier:
    """Counts the checks it is asked and turns down (its COUNTERS), in whichever process."""

    COUNTERS = ("asked", "turned_down")

    def __init__(self, verifier):
        self.verifier = verifier
        self.asked = self.turned_down = 0

    def __call__(self, state, action):
        self.asked += 1
        feasible = self.verifier(state, action)
        self.turned_down += not feasible
        return feasible


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_pid_verifier_counts_cover_the_workers(workers):
    """Bounds 1..6, all exhausted, each one subtree: the workers search the same trees as
    id, so the verifier is asked the same checks as by id, though in other processes."""
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    sequential = CountingVerifier(HashedVerifier(3, 0.2))
    expected = run_search("id", problem, verifier=sequential, length_bound=6)
    assert expected.status == "exhausted" and sequential.turned_down > 0
    parallel = CountingVerifier(HashedVerifier(3, 0.2))
    result = parallel_iterative_deepening(
        problem, verifier=parallel, length_bound=6, workers=workers, subtrees=1
    )
    assert_same_as_id(expected, result)
    assert (parallel.asked, parallel.turned_down) == (sequential.asked, sequential.turned_down)
    assert parallel.asked == expected.geometric_checks
    assert result.extra["parallel"]["stopped_runs"] == 0


def test_pid_counts_of_a_caching_verifier_cover_the_worker():
    """One worker forked before any check: its cache sees the checks of id in id's order."""
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    sequential = CachingVerifier(CountingVerifier(HashedVerifier(5, 0.2)))
    run_search("id", problem, verifier=sequential, length_bound=6)
    parallel = CachingVerifier(CountingVerifier(HashedVerifier(5, 0.2)))
    parallel_iterative_deepening(problem, verifier=parallel, length_bound=6, workers=1, subtrees=1)
    assert sequential.hits > 0
    assert (parallel.calls, parallel.hits) == (sequential.calls, sequential.hits)
    assert parallel.verifier.asked == sequential.verifier.asked == sequential.calls


def test_cli_pid_reports_the_verifier_calls_of_every_process(capsys):
    """Per-process caches can only ask more than id's one cache, never fewer."""
    path = problem_path("shoring_table6_1_variant3.yaml")
    common = ["--verifier", "thesis", "--cache-checks", "--max-length", "7", "--json"]
    main([path, "--search", "id", *common])
    expected = json.loads(capsys.readouterr().out)
    main([path, "--search", "pid", "--workers", "2", *common])
    summary = json.loads(capsys.readouterr().out)
    assert summary["geometric_checks"] == expected["geometric_checks"]
    assert summary["verifier_calls"] >= expected["verifier_calls"] > 0
    assert summary["parallel"]["stopped_runs"] == 0


def test_pid_reports_no_plan_within_the_bound():
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    result = parallel_iterative_deepening(problem, length_bound=5, workers=2, subtrees=8)
    assert result.status == "exhausted"
    assert "no plan with at most 6 actions (bounds 1..5 tried)" in result.message
    assert [i.length_bound for i in result.iterations] == [1, 2, 3, 4, 5]
    assert_same_as_id(run_search("id", problem, length_bound=5), result)


def test_pid_stops_at_the_time_cap_and_names_it():
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    options = SearchOptions.parse("length,toggle")  # 7 million steps without the cap
    result = run_search("pid", problem, options, limits=SearchLimits(max_seconds=0.3), workers=2)
    assert result.status == "capped" and result.message == "time cap of 0.3 s reached"
    assert multiprocessing.active_children() == []


def test_pid_settings_are_checked():
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    with pytest.raises(ValueError, match="workers must be an integer in \\[1, 64\\]"):
        run_search("pid", problem, workers=0)
    with pytest.raises(ValueError, match="workers applies to the searches pid, not id"):
        run_search("id", problem, workers=2)
    with pytest.raises(ValueError, match="subtrees must be a positive integer, got 0"):
        parallel_iterative_deepening(problem, subtrees=0)


def test_cli_pid_and_workers_flag(capsys):
    path = problem_path("logistics_table6_3_variant1.yaml")
    assert main([path, "--search", "pid", "--workers", "2", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["search"] == "pid" and summary["length"] == 10
    assert summary["iterations"][-1]["found"]
    assert summary["parallel"]["counts"] == "id" and summary["parallel"]["workers"] == 2
    with pytest.raises(SystemExit) as stop:
        main([path, "--search", "dfs", "--workers", "2"])
    assert stop.value.code == 2
    assert "--workers: applies to --search pid, not dfs" in capsys.readouterr().err


def test_options_other_than_length_pass_through():
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    options = SearchOptions.parse("toggle")
    sequential = run_search("id", problem, options)
    parallel = parallel_iterative_deepening(problem, options, workers=2, subtrees=20)
    assert_same_as_id(sequential, parallel)


def test_bounds_above_a_plan_are_stopped_and_the_smallest_bound_wins():
    """Bounds 8-12 start at once; plans exist from bound 9 on, so the runs above the first
    plan found are stopped, and the result is still bound 9's plan."""
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    sequential = run_search("id", problem, length_bound=12)
    for _ in range(3):
        parallel = parallel_iterative_deepening(problem, length_bound=12, start=8, workers=5)
        assert parallel.found and parallel.plan == sequential.plan
        assert [i.length_bound for i in parallel.iterations] == [8, 9]
        assert parallel.iterations[1].planning_steps == sequential.iterations[-1].planning_steps
    assert multiprocessing.active_children() == []


def fork_domain(first, second):
    """From s, go(s,X) leads to a (then the goal g) or to b (then a corridor t1, t2, ...); the
    link listed first is searched first."""
    go = Operator.from_text("go(X,Y)", ["at(X)", "link(X,Y)"], [], ["at(X)"], ["at(Y)"])
    domain = Domain("fork", (go,), {"at": 1, "link": 2})
    links = [f"link(s,{first})", f"link(s,{second})", "link(a,g)", "link(b,t1)"]
    links += [f"link(t{i},t{i + 1})" for i in range(1, 6)]
    atoms = [("at", "s")] + [("link", *text[5:-1].split(",")) for text in links]
    return Problem("fork", domain, tuple(atoms), (("at", "g"),), length_bound=3)


class TrapVerifier:
    """Accepts everything, except that a worker process asked about go(b,t1) acts."""

    def __init__(self, act):
        self.parent = os.getpid()
        self.act = act

    def __call__(self, state, action):
        if action == ("go", "b", "t1") and os.getpid() != self.parent:
            self.act()
        return True


def test_a_worker_in_a_later_subtree_is_stopped_when_the_answer_is_known(no_hang):
    """The plan is below go(s,a), the first subtree; the worker given the second one hangs
    in its verifier. pid returns the plan all the same: that worker was stopped."""
    problem = fork_domain("a", "b")
    options = SearchOptions.parse("none")
    sequential = run_search("id", problem, options)
    parallel = parallel_iterative_deepening(
        problem, options, TrapVerifier(lambda: time.sleep(3600)), workers=2, subtrees=2
    )
    assert parallel.plan == sequential.plan == (("go", "s", "a"), ("go", "a", "g"))
    assert parallel.extra["parallel"]["split_depths"]["1"] == 1
    assert multiprocessing.active_children() == []


def test_a_plan_in_a_later_subtree_waits_for_the_earlier_ones(no_hang):
    """Here the corridor below go(s,b) comes first and has no plan; the plan below go(s,a) is
    found at once by the other worker, but the answer waits until the first is exhausted."""
    problem = fork_domain("b", "a")
    options = SearchOptions.parse("none")
    slow = TrapVerifier(lambda: time.sleep(0.5))
    sequential = run_search("id", problem, options, slow)
    parallel = parallel_iterative_deepening(problem, options, slow, workers=2, subtrees=2)
    assert_same_as_id(sequential, parallel)
    assert parallel.plan == (("go", "s", "a"), ("go", "a", "g"))


def test_a_worker_that_dies_is_named_in_the_error(no_hang):
    problem = fork_domain("b", "a")
    with pytest.raises(RuntimeError) as error:
        parallel_iterative_deepening(
            problem,
            SearchOptions.parse("none"),
            TrapVerifier(lambda: os._exit(7)),
            workers=2,
            subtrees=2,
        )
    assert "parallel deepening: worker 1 (pid " in str(
        error.value
    ) and ") died (exit code 7) searching bound 1, subtree 0 (the first below go(s,b))" in str(
        error.value
    )
    assert multiprocessing.active_children() == []


def test_a_worker_that_raises_is_named_in_the_error(no_hang):
    def fail():
        raise KeyError("no such slot")

    problem = fork_domain("b", "a")
    with pytest.raises(
        RuntimeError,
        match=r"worker 1 \(pid \d+\) failed searching bound 1, "
        r"subtree 0 \(the first below go\(s,b\)\): KeyError: 'no such slot'",
    ):
        parallel_iterative_deepening(
            problem, SearchOptions.parse("none"), TrapVerifier(fail), workers=2, subtrees=2
        )


def test_pid_adds_worker_counts_without_losing_the_threads():
    """The parent adds its workers' counts while the answering thread of a
    ParentAnsweredVerifier counts in the cache behind it: no increment of either is lost, and
    a counter a worker did not change is not written at all."""
    from shoring_task_planner.search.parallel_deepening import _add_counts

    class Frozen:
        COUNTERS = ("untouched",)

        def __init__(self, verifier):
            self.verifier = verifier
            self.untouched = 0

        def add_counts(self, added):
            raise AssertionError(f"added {added} though the workers added nothing")

    class Accepting:
        def query_key(self, state, action):
            return action

        def __call__(self, state, action):
            return True

    cache = CachingVerifier(Accepting())
    chain = Frozen(cache)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as the interpreter can
    per_thread, threads = 20000, 2
    try:
        counters = [
            threading.Thread(target=lambda t=t: [cache(None, (t, i)) for i in range(per_thread)])
            for t in range(threads)
        ]
        for thread in counters:
            thread.start()
        for _ in range(per_thread):
            _add_counts(chain, {(0, "untouched"): 0, (1, "calls"): 1, (1, "hits"): 0})
        for thread in counters:
            thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert cache.calls == (threads + 1) * per_thread
    assert cache.hits == 0
