"""LM-cut: the compiled module (src_cpp/, ``shoring_lmcut``) against the Python reference, on
hand-made relaxed tasks with known values and on every state of breadth-first searches; and A*
with deferred evaluation against eager A* (the same optimal plan costs, fewer evaluations)."""

import json
import os
import random
import sys
from collections import deque

import pytest
from conftest import PROBLEMS, problem_path
from pddl_sim import PddlWorld
from plan_checks import reaches_goal

from shoring_task_planner import heuristics
from shoring_task_planner.cli import main
from shoring_task_planner.domains import shoring
from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.heuristics import LMCut, make_heuristic
from shoring_task_planner.int_task import IntTask
from shoring_task_planner.pddl_import import load_pddl
from shoring_task_planner.problem_io import load_problem, load_problem_text
from shoring_task_planner.search import SearchOptions, run_search

NONE = SearchOptions.parse("none")
INF = float("inf")
LOGISTICS = [f"logistics_table6_3_variant{i}.yaml" for i in (1, 2, 3)]


def _built_here():
    """Whether this package was built by catkin (its devel space is on sys.path): then the
    module must be there, and its absence is a failure rather than a reason to skip."""
    return any(
        "dist-packages" in entry
        and os.path.isfile(os.path.join(entry, "shoring_task_planner", "__init__.py"))
        for entry in sys.path
    )


@pytest.fixture
def compiled():
    if heuristics.shoring_lmcut is None:
        if _built_here():
            pytest.fail("the workspace is built but the module shoring_lmcut is missing")
        pytest.skip("shoring_lmcut is not built (make build PKGS=shoring_task_planner)")
    return heuristics.CompiledLMCut


def tower(levels, per_level=2, positions=8):
    return load_problem_text(make_problem_text(levels, per_level, positions, 2), f"t{levels}.yaml")


def ipc(directory, instance):
    paths = (
        os.path.join(PROBLEMS, "ipc", directory, "domain.pddl"),
        os.path.join(PROBLEMS, "ipc", directory, instance),
    )
    return load_pddl(*paths), paths


# -- hand-made relaxed tasks: facts 0..n-1, node n the goal, node n + 1 the start ------------

A, B, C = 0, 1, 2
# (name, n_facts, pre, add, cost, {state: LM-cut})
HAND_MADE = [
    # a -> b -> c, goal c: two cuts of cost 1.
    ("chain", 3, [(A,), (B,), (C,)], [(B,), (C,), (3,)], [1, 1, 0], {1: 2, 2: 1, 0: INF}),
    # The same with a first action of cost 0: it is never in a cut.
    ("zero cost", 3, [(A,), (B,), (C,)], [(B,), (C,), (3,)], [0, 1, 0], {1: 1, 2: 1, 4: 0}),
    # Costs above 1: one cut of cost 3 and one of 2.
    ("costs", 3, [(A,), (B,), (C,)], [(B,), (C,), (3,)], [3, 2, 0], {1: 5, 2: 2}),
    # Two goals b and c, each reached from a: hmax 1, LM-cut 2 (= h+).
    ("two goals", 3, [(A,), (A,), (B, C)], [(B,), (C,), (3,)], [1, 1, 0], {1: 2, 3: 1, 2: INF}),
    # ... and an action that gives both: LM-cut 1 (= h+), whichever goal supports the goal.
    (
        "shared achiever",
        3,
        [(A,), (A,), (A,), (B, C)],
        [(B,), (C,), (B, C), (3,)],
        [1, 1, 1, 0],
        {1: 1, 3: 1},
    ),
    # An action without a precondition (from the start node) makes a from nothing.
    ("free action", 3, [(4,), (A,), (B,), (C,)], [(A,), (B,), (C,), (3,)], [1, 1, 1, 0], {0: 3}),
    # The goal c has no achiever: unreachable from every state without it.
    ("unreachable", 3, [(A,), (C,)], [(B,), (3,)], [1, 0], {1: INF, 3: INF, 4: 0}),
    # A goal without conditions (its operator needs the start node only).
    ("empty goal", 1, [(2,)], [(1,)], [0], {0: 0, 1: 0}),
]


@pytest.mark.parametrize(
    "name, n_facts, pre, add, cost, values", HAND_MADE, ids=[case[0] for case in HAND_MADE]
)
def test_lmcut_of_hand_made_tasks(compiled, name, n_facts, pre, add, cost, values):
    for cls in (LMCut, compiled):
        h = cls.from_tables(n_facts, pre, add, cost)
        assert {state: h(state) for state in values} == values, cls.__name__


def test_the_compiled_module_refuses_bad_tables_naming_the_problem(compiled):
    core = heuristics.shoring_lmcut.LMCut
    with pytest.raises(ValueError, match="node 7 is not in"):
        core(5, 3, 3, 4, [(7,)], [(3,)], [1])
    with pytest.raises(ValueError, match="differ in length"):
        core(5, 3, 3, 4, [(0,)], [(3,), (1,)], [1])
    with pytest.raises(ValueError, match="cost of operator 0 is -1"):
        core(5, 3, 3, 4, [(0,)], [(3,)], [-1])
    with pytest.raises(ValueError, match="no precondition"):
        core(5, 3, 3, 4, [()], [(3,)], [1])
    with pytest.raises(ValueError, match="bad sizes"):
        core(5, 3, 1, 4, [(0,)], [(3,)], [1])
    # 1074 operators of the highest cost add up past 2^30: h_max values could overflow 32 bits
    many = 1074
    with pytest.raises(ValueError, match=r"costs add up to 1074000000, above \d+: .*32-bit"):
        core(5, 3, 3, 4, [(0,)] * many, [(3,)] * many, [1000000] * many)
    assert core(5, 3, 3, 4, [(0,)] * 1073, [(3,)] * 1073, [1000000] * 1073)(bytes([1]), ()) == (
        1000000
    )
    h = core(5, 3, 3, 4, [(0,)], [(3,)], [1])
    assert h(bytes([1]), ()) == 1
    with pytest.raises(ValueError, match="beyond the task's 3 facts"):
        h(bytes([8]), ())
    with pytest.raises(ValueError, match="left_out: operator 5"):
        h(bytes([1]), (5,))


# -- the same values on the states of real tasks ----------------------------------------------


def _search_states(task, count, seed):
    """Canonical states of a breadth-first search from the initial state, then of random walks
    (deeper states): what A* evaluates."""
    start = task.canonical(task.initial)
    seen, queue = {start}, deque([start])
    while queue and len(seen) < count:
        state = queue.popleft()
        for op in task.expansion_ops(state):
            successor = task.canonical(op.apply(state))
            if successor not in seen:
                seen.add(successor)
                queue.append(successor)
    rng = random.Random(seed)
    states = list(seen)
    for _ in range(count // 40):
        state = task.initial
        for _ in range(40):
            ops = task.applicable(state)
            if not ops:
                break
            state = rng.choice(ops).apply(state)
            states.append(state)
    return states


CASES = [
    ("tower 2", lambda: tower(2)),
    ("tower 3, 4 positions", lambda: tower(3, positions=4)),
    ("jenga", lambda: load_problem(problem_path("jenga_two_levels.yaml"))),
    ("logistics 1", lambda: load_problem(problem_path("logistics_table6_3_variant1.yaml"))),
    ("logistics 3", lambda: load_problem(problem_path("logistics_table6_3_variant3.yaml"))),
    ("blocks 6-0", lambda: ipc("blocks", "probBLOCKS-6-0.pddl")[0]),
    ("logistics 4-0", lambda: ipc("logistics00", "problogistics-4-0.pddl")[0]),
]


@pytest.mark.parametrize("name, make", CASES, ids=[case[0] for case in CASES])
def test_compiled_lmcut_equals_the_reference_on_searched_states(compiled, name, make):
    task = IntTask(make())
    reference, fast = LMCut(task), compiled(task)
    assert type(make_heuristic("lmcut", task)) is compiled  # what the searches use
    states = _search_states(task, 400, seed=3)
    values = [reference(s) for s in states]
    assert [fast(s) for s in states] == values
    assert len(set(values)) > 2  # the states differ in h, not one value everywhere


# -- A* with deferred evaluation ------------------------------------------------------------

RULE = shoring.ThesisPlacementRule()
# (name, problem, verifier, optimal plan length)
OPTIMAL = [
    ("tower 1", lambda: tower(1), RULE, 9),
    ("tower 2", lambda: tower(2), RULE, 18),
    ("variant 4", lambda: load_problem(problem_path("shoring_table6_1_variant4.yaml")), RULE, 18),
    ("logistics 1", lambda: load_problem(problem_path(LOGISTICS[0])), None, 10),
    ("logistics 2", lambda: load_problem(problem_path(LOGISTICS[1])), None, 7),
    ("logistics 3", lambda: load_problem(problem_path(LOGISTICS[2])), None, 10),
    ("blocks 4-0", lambda: ipc("blocks", "probBLOCKS-4-0.pddl")[0], None, 6),
    ("blocks 5-0", lambda: ipc("blocks", "probBLOCKS-5-0.pddl")[0], None, 12),
    ("blocks 6-0", lambda: ipc("blocks", "probBLOCKS-6-0.pddl")[0], None, 12),
    ("logistics 4-0", lambda: ipc("logistics00", "problogistics-4-0.pddl")[0], None, 20),
]


@pytest.mark.parametrize("name, make, verifier, optimal", OPTIMAL, ids=[c[0] for c in OPTIMAL])
def test_deferred_astar_finds_the_optimal_length_with_fewer_evaluations(
    name, make, verifier, optimal
):
    problem = make()
    results = {
        evaluation: run_search(
            "astar", problem, NONE, verifier, heuristic="lmcut", evaluation=evaluation
        )
        for evaluation in ("eager", "deferred")
    }
    for evaluation, result in results.items():
        assert result.found and len(result.plan) == optimal, evaluation
        assert reaches_goal(problem, result.plan), evaluation
        assert result.extra["evaluation"] == evaluation
    eager, deferred = results["eager"], results["deferred"]
    assert deferred.extra["evaluations"] <= eager.extra["evaluations"]
    # Ties are broken on estimates, so the expansions differ a little (the bound is stated
    # in the package README).
    assert deferred.expansions <= 1.25 * eager.expansions + 5


@pytest.mark.parametrize(
    "instance, optimal", [("problogistics-5-0.pddl", 27), ("problogistics-6-0.pddl", 25)]
)
def test_deferred_astar_proves_ipc_logistics_optimal(instance, optimal):
    problem, paths = ipc("logistics00", instance)
    eager = run_search("astar", problem, NONE, None, heuristic="lmcut")
    assert eager.extra["evaluation"] == "eager"  # the default
    result = run_search("astar", problem, NONE, None, heuristic="lmcut", evaluation="deferred")
    assert result.found and len(result.plan) == len(eager.plan) == optimal
    assert PddlWorld(*paths).validate(result.plan)
    assert result.extra["evaluations"] <= eager.extra["evaluations"]


@pytest.mark.parametrize("heuristic", ["hmax", "blind", "trips"])
@pytest.mark.parametrize("checks", ["lazy", "eager"])
def test_deferred_evaluation_keeps_other_admissible_heuristics_optimal(heuristic, checks):
    problem = tower(2)
    result = run_search(
        "astar", problem, NONE, RULE, heuristic=heuristic, checks=checks, evaluation="deferred"
    )
    assert result.found and len(result.plan) == 18 and reaches_goal(problem, result.plan)


def test_deferred_astar_proves_a_length_bound_unreachable():
    result = run_search(
        "astar",
        tower(3),
        SearchOptions.parse("length"),
        RULE,
        length_bound=25,
        heuristic="lmcut",
        evaluation="deferred",
    )
    assert result.status == "exhausted" and "26 actions" in result.message


def test_cli_evaluation_flag(capsys):
    path = problem_path("logistics_table6_3_variant3.yaml")
    base = [path, "--search", "astar", "--heuristic", "lmcut", "--opt", "none", "--json"]
    for evaluation in ("eager", "deferred"):
        assert main(base + ["--evaluation", evaluation]) == 0
        summary = json.loads(capsys.readouterr().out)
        assert summary["evaluation"] == evaluation and summary["length"] == 10
        assert summary["evaluations"] > 0
    with pytest.raises(SystemExit) as exit_info:
        main([path, "--search", "gbfs", "--evaluation", "deferred"])
    assert exit_info.value.code == 2
    assert "argument --evaluation" in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown evaluation 'lazy'"):
        run_search("astar", load_problem(path), NONE, None, evaluation="lazy")
