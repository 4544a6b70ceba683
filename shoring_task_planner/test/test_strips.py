import pytest

from shoring_task_planner.domains import shoring
from shoring_task_planner.strips import DomainError, Operator, Problem, State, apply_effects


def test_add_list_goes_in_front_in_its_order_and_absent_deletes_are_skipped():
    domain = shoring.domain()
    state = State.from_atoms(domain, [("done", 0), ("constructing", 1)])
    slot = domain.predicate_index()
    table = apply_effects(
        state.table,
        deletes=[(slot["constructing"], ("constructing", 1)), (slot["done"], ("done", 7))],
        adds=[(slot["done"], ("done", 1)), (slot["done"], ("done", 2))],
    )
    after = State(domain, table)
    assert after.of("done") == (("done", 1), ("done", 2), ("done", 0))
    assert after.of("constructing") == ()


def test_state_is_immutable_and_hashable():
    domain = shoring.domain()
    a = State.from_atoms(domain, [("done", 0)])
    b = State.from_atoms(domain, [("done", 0)])
    assert a == b and hash(a) == hash(b)
    assert ("done", 0) in a and ("done", 1) not in a
    assert a.as_set() == frozenset({("done", 0)})


def test_unbound_variable_in_effects_is_rejected():
    with pytest.raises(DomainError, match="variable Y"):
        Operator.from_text("op(X)", ["p(X)"], [], [], ["q(Y)"])


def test_anonymous_variable_in_delete_list_is_rejected():
    with pytest.raises(DomainError, match="may not contain '_'"):
        Operator.from_text("op(X)", ["p(X)"], [], ["p(_)"], [])


def test_unknown_predicate_and_wrong_arity_are_named():
    domain = shoring.domain()
    with pytest.raises(DomainError, match="unknown predicate 'blok'"):
        Problem("p", domain, (("blok", "a"),), (("done", 1),))
    with pytest.raises(DomainError, match="takes 1"):
        Problem("p", domain, (("done", 1, 2),), (("done", 1),))


def test_empty_goal_is_rejected():
    with pytest.raises(DomainError, match="goal is empty"):
        Problem("p", shoring.domain(), (("done", 0),), ())
