"""PDDL export: the files parse with an independent parser and say what our problems say."""

import json
import random

import pytest
from conftest import problem_path
from pddl_sim import PddlWorld
from shoring_common.terms import ANONYMOUS

from shoring_task_planner.cli import main
from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.grounding import ground
from shoring_task_planner.pddl_export import export_problem, pddl_object, write_pddl
from shoring_task_planner.problem_io import load_problem, load_problem_text
from shoring_task_planner.search import SearchOptions, run_search
from shoring_task_planner.strips import DomainError, Problem
from shoring_task_planner.verifiers import make_verifier

FILES = [
    "shoring_table6_1_variant1.yaml",
    "shoring_table6_1_variant4.yaml",
    "jenga_two_levels.yaml",
    "logistics_table6_3_variant1.yaml",
    "logistics_table6_3_variant2.yaml",
    "logistics_table6_3_variant3.yaml",
]


def _mapped(atom):
    return (atom[0].lower(),) + tuple(pddl_object(a).lower() for a in atom[1:])


def _world(problem, tmp_path):
    domain_path, problem_path_ = write_pddl(problem, str(tmp_path / problem.name))
    return PddlWorld(domain_path, problem_path_)


def _generated():
    text = make_problem_text(3, 2, 8, 2, ["possiblePos(tower,n,3)", "possiblePos(heap,b2,1)"])
    return load_problem_text(text, "generated.yaml")


def _problems():
    return [load_problem(problem_path(name)) for name in FILES] + [_generated()]


@pytest.mark.parametrize("index", range(len(FILES) + 1))
def test_objects_init_goal_and_actions_correspond(index, tmp_path):
    problem = _problems()[index]
    world = _world(problem, tmp_path)
    static = {a for a in world.init if a[0] == "succ"}
    assert world.init - static == {_mapped(a) for a in problem.init}
    assert set(world.goal[0]) == {_mapped(a) for a in problem.goal}
    assert set(world.actions) == {op.name.lower() for op in problem.domain.operators}
    symbols = {pddl_object(a).lower() for a in problem.init + problem.goal for a in a[1:]}
    assert symbols <= set(world.object_types)
    for op in problem.domain.operators:
        params = world.actions[op.name.lower()][0]
        assert len(params) >= len(op.head) - 1


def _ours(task, state):
    """Our ground task's successors, as PDDL tuples."""
    out = set()
    for op in task.applicable(state):
        head = _mapped(op.action)
        out.add((head, frozenset(_mapped(a) for a in op.apply(state))))
    return out


@pytest.mark.parametrize("index", range(len(FILES) + 1))
def test_successors_equal_ours_on_random_walks(index, tmp_path):
    """Every state on the walks has the same actions, with the same successors, in the
    parsed PDDL as in our ground task: the export keeps the semantics of `_`, negative
    preconditions and succ."""
    problem = _problems()[index]
    world = _world(problem, tmp_path)
    task = ground(problem)
    arity = {op.name.lower(): len(op.head) - 1 for op in problem.domain.operators}
    static = frozenset(a for a in world.init if a[0] == "succ")
    rng = random.Random(index)
    compared = 0
    for _ in range(6):
        state = task.initial
        for _ in range(25):
            ours = _ours(task, state)
            theirs = {
                (h, s - static)
                for h, s in world.successors(frozenset(_mapped(a) for a in state) | static, arity)
            }
            assert theirs == ours
            compared += 1
            options = task.applicable(state)
            if not options:
                break
            state = rng.choice(options).apply(state)
    assert compared >= 6


# A* with h_max needs minutes for the Jenga and the generated 8-position towers (BENCHMARKS).
CASES = [(s, i) for s in ("dfs", "gbfs") for i in range(len(FILES) + 1)]
CASES += [("astar", i) for i in (0, 1, 3, 4, 5)]


@pytest.mark.parametrize(("search", "index"), CASES)
def test_our_plans_are_valid_on_the_parsed_pddl(search, index, tmp_path):
    problem = _problems()[index]
    world = _world(problem, tmp_path)
    verifier = make_verifier("none", problem)
    result = run_search(search, problem, SearchOptions(), verifier)
    if not result.found:  # dfs within the thesis's bound: logistics variant 3 has none
        assert search == "dfs"
        return
    plan = [(a[0],) + tuple(pddl_object(x) for x in a[1:]) for a in result.plan]
    assert world.validate(plan)
    assert not world.validate(plan[:-1])  # the last step is needed: the check can fail


def test_a_wrong_plan_is_refused(tmp_path):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    world = _world(problem, tmp_path)
    plan = run_search("astar", problem).plan
    swapped = [plan[1], plan[0]] + list(plan[2:])
    assert not world.validate([(a[0],) + tuple(pddl_object(x) for x in a[1:]) for a in swapped])


def test_requirements_are_what_is_used():
    shoring, _ = export_problem(load_problem(problem_path("shoring_table6_1_variant4.yaml")))
    assert "(:requirements :strips :typing :negative-preconditions)" in shoring
    assert "(succ ?pre_lev ?pre_lev_1)" in shoring
    logistics, problem_text = export_problem(
        load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    )
    assert "(:requirements :strips :typing :negative-preconditions)" in logistics
    assert "succ" not in logistics and "succ" not in problem_text


def test_a_goal_with_a_variable_is_refused():
    base = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    problem = Problem("var_goal", base.domain, base.init, (("package", "a", ANONYMOUS, 1),))
    with pytest.raises(DomainError, match="goal package\\(a,_,1\\) has a variable"):
        export_problem(problem)


def test_cli_writes_both_files(tmp_path, capsys):
    out_dir = tmp_path / "out"
    status = main([problem_path("jenga_two_levels.yaml"), "--pddl-out", str(out_dir), "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert status == 0
    assert sorted(p.name for p in out_dir.iterdir()) == ["domain.pddl", "problem.pddl"]
    assert summary["pddl"] == [str(out_dir / "domain.pddl"), str(out_dir / "problem.pddl")]


def test_cli_pddl_out_into_a_file_exits_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    status = main([problem_path("jenga_two_levels.yaml"), "--pddl-out", str(blocker)])
    assert status == 2
    assert str(blocker) in capsys.readouterr().err


@pytest.mark.parametrize(
    "name", ["shoring_table6_1_variant4.yaml", "logistics_table6_3_variant3.yaml"]
)
def test_positive_export_keeps_the_semantics(name, tmp_path):
    """Without :negative-preconditions (for pyperplan) a complement not-P stands for the
    negation: the successors equal ours on random walks, and not-P(x) never holds with P(x)."""
    problem = load_problem(problem_path(name))
    paths = write_pddl(problem, str(tmp_path), negative_preconditions=False)
    domain_text = open(paths[0]).read()
    assert ":negative-preconditions" not in domain_text and "(not-" in domain_text
    world = PddlWorld(*paths)
    task = ground(problem)
    arity = {op.name.lower(): len(op.head) - 1 for op in problem.domain.operators}
    static = frozenset(a for a in world.init if a[0] == "succ")
    rng = random.Random(7)
    for _ in range(4):
        state, pddl_state = task.initial, world.init
        for _ in range(20):
            ours = _ours(task, state)
            theirs = world.successors(pddl_state, arity)
            assert {
                (h, frozenset(a for a in s if not a[0].startswith("not-")) - static)
                for h, s in theirs
            } == ours
            complements = [a for a in pddl_state if a[0].startswith("not-")]
            assert all((a[0][4:],) + a[1:] not in pddl_state for a in complements)
            if not theirs:
                break
            head, pddl_state = rng.choice(sorted(theirs, key=repr))
            state = next(
                op.apply(state)
                for op in task.applicable(state)
                if _mapped(op.action) == head
                and frozenset(_mapped(a) for a in op.apply(state))
                == frozenset(a for a in pddl_state if not a[0].startswith("not-")) - static
            )
