"""Fewer geometric checks: lazy checking, the grounded-query cache, failure generalisation."""

import pytest
from conftest import problem_path
from plan_checks import reaches_goal, replay
from shoring_common.terms import parse_atom

from shoring_task_planner.domains import shoring
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchOptions, Verdict, run_search
from shoring_task_planner.strips import State
from shoring_task_planner.verifiers import CachingVerifier

NONE = SearchOptions.parse("none")
VARIANT_4 = "shoring_table6_1_variant4.yaml"


class CountingRule:
    """The thesis rule, counting the calls; with ``keyed`` it names its grounded query."""

    def __init__(self, keyed=True, accept_all=False):
        self.rule = shoring.ThesisPlacementRule()
        self.accept_all = accept_all
        self.asked = []
        if keyed:
            self.query_key = self.rule.query_key

    def __call__(self, state, action):
        self.asked.append((state.as_set(), action))
        return Verdict(True) if self.accept_all else self.rule(state, action)


def _accepted_by_the_rule(problem, plan):
    rule = shoring.ThesisPlacementRule()
    for i, action in enumerate(plan):
        state = State.from_atoms(problem.domain, tuple(replay(problem, plan[:i])))
        if not rule(state, action).feasible:
            return False
    return True


@pytest.mark.parametrize("search", ["astar", "gbfs", "wastar"])
def test_variant_4_needs_at_most_16_checks_when_none_fail(search):
    # Table 6.2 variant 4: the thesis's search asks 31 checks in 92 steps. Lazily, one
    # check for each geometric action of the plan (16 of 18; finishLevel moves nothing).
    problem = load_problem(problem_path(VARIANT_4))
    verifier = CountingRule(keyed=False, accept_all=True)
    result = run_search(search, problem, NONE, verifier)
    assert result.found and len(result.plan) == 18
    assert result.geometric_checks == len(verifier.asked) <= 16
    assert result.rejected == 0 and result.extra["plans"] == 1


@pytest.mark.parametrize("search", ["astar", "gbfs"])
def test_lazy_checks_repair_the_plan_around_rejected_puts(search):
    problem = load_problem(problem_path(VARIANT_4))
    verifier = CountingRule(keyed=True)
    result = run_search(search, problem, NONE, verifier)
    assert result.found and reaches_goal(problem, result.plan)
    assert _accepted_by_the_rule(problem, result.plan)
    assert result.extra["plans"] == result.rejected + 1  # one plan more than rejections
    # Keyed by the grounded query: never the same (position, direction, slot) twice.
    keys = [verifier.query_key(State.from_atoms(problem.domain, s), a) for s, a in verifier.asked]
    assert len(keys) == len(set(keys)) == result.geometric_checks <= 16


def test_eager_checks_ask_more_than_lazy_ones():
    problem = load_problem(problem_path(VARIANT_4))
    counts = {}
    for checks in ("eager", "lazy"):
        verifier = CountingRule(keyed=False)
        result = run_search("gbfs", problem, NONE, verifier, checks=checks)
        assert result.found and _accepted_by_the_rule(problem, result.plan)
        assert result.extra["checks"] == checks
        counts[checks] = result.geometric_checks
    assert counts["lazy"] < counts["eager"]


def test_failure_generalisation_prunes_every_put_of_the_same_slot():
    # One rejected put at (position 1, direction 1, slot 2) answers every such put.
    problem = load_problem(problem_path(VARIANT_4))
    verifier = CountingRule(keyed=True)
    run_search("gbfs", problem, NONE, verifier)
    puts = [
        verifier.query_key(State.from_atoms(problem.domain, s), a)
        for s, a in verifier.asked
        if a[0] in ("putFirst", "putParallel")
    ]
    assert len(puts) == len(set(puts))


def test_caching_verifier_keys_by_the_grounded_query_when_the_verifier_names_it():
    problem = load_problem(problem_path(VARIANT_4))
    state = problem.initial_state()
    inner = CountingRule(keyed=True)
    cached = CachingVerifier(inner)
    at_1 = State.from_atoms(problem.domain, state.atoms())
    put_a = parse_atom("putFirst(a,1,1,1)")
    put_b = parse_atom("putFirst(b,1,1,1)")  # another block, the same geometry
    assert cached(at_1, put_a).feasible and cached(at_1, put_b).feasible
    assert cached.calls == 1 and cached.hits == 1
    plain = CachingVerifier(CountingRule(keyed=False))
    plain(at_1, put_a), plain(at_1, put_b)
    assert plain.calls == 2 and plain.hits == 0


def test_cli_reports_the_check_mode(capsys):
    import json

    from shoring_task_planner.cli import main

    args = [problem_path(VARIANT_4), "--search", "gbfs", "--opt", "none", "--verifier", "thesis"]
    assert main([*args, "--checks", "eager", "--json"]) == 0
    eager = json.loads(capsys.readouterr().out)
    assert main([*args, "--json"]) == 0
    lazy = json.loads(capsys.readouterr().out)
    assert eager["checks"] == "eager" and lazy["checks"] == "lazy"
    assert lazy["geometric_checks"] <= 16 < eager["geometric_checks"]
    with pytest.raises(SystemExit) as exit_info:
        main([problem_path(VARIANT_4), "--checks", "lazy"])
    assert exit_info.value.code == 2 and "argument --checks" in capsys.readouterr().err
