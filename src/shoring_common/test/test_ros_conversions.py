"""Atoms, actions and states as shoring_msgs messages and back (needs the built messages)."""

import math

import pytest

pytest.importorskip("shoring_msgs.msg", reason="shoring_msgs is not built (run make test)")

from shoring_common.ros.conversions import (  # noqa: E402
    action_to_msg,
    atom_to_msg,
    msg_to_action,
    msg_to_atom,
    msg_to_atoms,
    state_to_msg,
)

from shoring_msgs.msg import Atom  # noqa: E402


def test_atom_round_trip_keeps_integers_and_constants():
    atom = ("block", "a", "tower", 2, 1)
    msg = atom_to_msg(atom)
    assert msg.name == "block" and msg.args == ["a", "tower", "2", "1"]
    assert msg_to_atom(msg) == atom


def test_negative_integers_stay_integers_and_other_text_stays_text():
    msg = Atom(name="at", args=["-3", "3.5", "b1", "nan"])
    assert msg_to_atom(msg) == ("at", -3, "3.5", "b1", "nan")
    assert not any(isinstance(a, float) and math.isnan(a) for a in msg_to_atom(msg))


def test_state_round_trip():
    state = {("block", "a", "heap", 0, 0), ("empty", "hand"), ("constructing", 1)}
    assert set(msg_to_atoms(state_to_msg(state))) == state


def test_action_round_trip():
    action = ("putParallel", "b", "a", 1, 2, 1)
    assert msg_to_action(action_to_msg(action)) == action
