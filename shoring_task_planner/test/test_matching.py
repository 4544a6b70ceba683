"""The compiled matcher must enumerate exactly what the Prolog-transcribing reference does."""

import random

import pytest
from shoring_common.terms import parse_pattern

from shoring_task_planner.domains import logistics, shoring
from shoring_task_planner.matching import (
    compile_condition,
    compile_operator,
    reference_bindings,
    substitute,
)
from shoring_task_planner.strips import Operator, State


def _reference(op, atoms):
    for binding in reference_bindings(op.positive, op.negative, atoms):
        yield (
            substitute(op.head, binding),
            tuple(substitute(p, binding) for p in op.delete),
            tuple(substitute(p, binding) for p in op.add),
        )


def _compiled(op, domain, atoms):
    slot_of = domain.predicate_index()
    table = State.from_atoms(domain, atoms).table
    for action, deletes, adds in compile_operator(op, slot_of)(table):
        yield action, tuple(a for _, a in deletes), tuple(a for _, a in adds)


def _random_shoring_atoms(rng):
    names = ["a", "b", "c"]
    pool = []
    for _ in range(rng.randint(0, 14)):
        kind = rng.choice(PREDICATE_MAKERS)
        pool.append(kind(rng, names))
    return pool


PREDICATE_MAKERS = [
    lambda r, n: ("position", r.choice(["tower", "heap"]), r.choice(n + ["n"]), r.randint(1, 3)),
    lambda r, n: ("possiblePos", r.choice(["tower", "heap"]), r.choice(n + ["n"]), r.randint(1, 3)),
    lambda r, n: (
        "block",
        r.choice(n),
        r.choice(["heap", "grab", "tower"]),
        r.randint(0, 2),
        r.randint(0, 2),
    ),
    lambda r, n: ("free", r.randint(0, 3), r.randint(1, 2)),
    lambda r, n: ("direction", r.randint(0, 3), r.randint(0, 2)),
    lambda r, n: ("possibleDir", r.randint(1, 2)),
    lambda r, n: ("constructing", r.randint(0, 3)),
    lambda r, n: ("done", r.randint(0, 3)),
]


@pytest.mark.parametrize("k", [2, 3])
def test_compiled_equals_reference_on_random_shoring_states(k):
    rng = random.Random(1234 + k)
    domain = shoring.domain(blocks_per_level=k, grab_positions=2)
    nonempty = 0
    for _ in range(3000):
        atoms = _random_shoring_atoms(rng)
        for op in domain.operators:
            expected = list(_reference(op, atoms))
            assert list(_compiled(op, domain, atoms)) == expected, (op.name, atoms)
            nonempty += bool(expected)
    assert nonempty > 200  # the random states do exercise the operators


def test_compiled_equals_reference_on_random_logistics_states():
    rng = random.Random(99)
    domain = logistics.domain()
    cities, vehicles = ["city1", "city2"], ["truck1", "truck2", "plane1"]
    makers = [
        lambda: ("package", rng.choice("ab"), rng.choice(cities + vehicles), rng.randint(0, 2)),
        lambda: ("truck", rng.choice(["truck1", "truck2"]), rng.choice(cities), rng.randint(1, 2)),
        lambda: ("pos", rng.choice(cities), rng.randint(1, 2)),
        lambda: ("plane", "plane1", rng.choice(cities), rng.randint(1, 2)),
        lambda: ("airport", rng.choice(cities), rng.randint(1, 2)),
    ]
    for _ in range(3000):
        atoms = [rng.choice(makers)() for _ in range(rng.randint(0, 10))]
        for op in domain.operators:
            assert list(_compiled(op, domain, atoms)) == list(_reference(op, atoms))


def test_bindings_follow_state_order():
    domain = shoring.domain()
    move = domain.operators[-1]
    atoms = [
        ("position", "tower", "n", 1),
        ("possiblePos", "heap", "b", 1),
        ("possiblePos", "tower", "n", 2),
        ("possiblePos", "heap", "a", 1),
    ]
    actions = [a for a, _, _ in _compiled(move, domain, atoms)]
    # the tower position is excluded by the negative precondition position(PLACE,_,_)
    assert actions == [("moveTo", "heap", "b", 1), ("moveTo", "heap", "a", 1)]


def test_a_negative_item_with_free_variables_fails_on_any_match():
    op = Operator.from_text("go(X)", ["at(X)"], ["busy(_,Y)"], [], [])
    domain_atoms = {"at": 1, "busy": 2}
    from shoring_task_planner.strips import Domain

    domain = Domain("t", (op,), domain_atoms)
    assert list(_compiled(op, domain, [("at", 1), ("busy", 5, 7)])) == []
    assert [a for a, _, _ in _compiled(op, domain, [("at", 1)])] == [("go", 1)]


def test_repeated_variable_must_match_the_same_value():
    from shoring_task_planner.strips import Domain

    op = Operator.from_text("same(X)", ["pair(X,X)"], [], [], [])
    domain = Domain("t", (op,), {"pair": 2})
    atoms = [("pair", 1, 2), ("pair", 3, 3)]
    assert [a for a, _, _ in _compiled(op, domain, atoms)] == [("same", 3)]


def test_successor_binds_the_predecessor():
    from shoring_task_planner.strips import Domain

    op = Operator.from_text("next(P)", ["done(P)", "constructing(succ(P))"], [], [], [])
    domain = Domain("t", (op,), {"done": 1, "constructing": 1})
    atoms = [("done", 0), ("done", 1), ("constructing", 2)]
    assert [a for a, _, _ in _compiled(op, domain, atoms)] == [("next", 1)]


def test_condition_holds():
    domain = shoring.domain()
    holds = compile_condition((parse_pattern("done(2)"),), (), domain.predicate_index())
    assert holds(State.from_atoms(domain, [("done", 2)]).table)
    assert not holds(State.from_atoms(domain, [("done", 1)]).table)
