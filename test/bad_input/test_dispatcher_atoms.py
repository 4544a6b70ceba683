"""Malformed atoms in a GeometricCheck state are refused like malformed actions, by name."""

import pytest

dispatcher = pytest.importorskip("shoring_grounding.ros.dispatcher")

GOOD = (
    ("position", "tower", "n", 1),
    ("block", "a", "heap", 0, 0),
    ("direction", 1, 0),
    ("free", 1, 1),
    ("constructing", 1),
)


def test_a_shoring_state_passes():
    assert dispatcher.checked_atoms(GOOD) == GOOD


@pytest.mark.parametrize(
    "atom, fragment",
    [
        (("block", "a", "heap", 0), "block takes 4 arguments, got 3"),
        (("position", "tower", "n"), "position takes 3 arguments, got 2"),
        (("direction", 1, 0, 7), "direction takes 2 arguments, got 3"),
        (("blok", "a", "heap", 0, 0), "unknown atom blok(a,heap,0,0)"),
        (("free", "", 1), "empty argument"),
    ],
)
def test_malformed_atoms_are_refused_by_name(atom, fragment):
    with pytest.raises(dispatcher.DispatchError, match="malformed state") as error:
        dispatcher.checked_atoms(GOOD + (atom,))
    assert fragment in str(error.value)
