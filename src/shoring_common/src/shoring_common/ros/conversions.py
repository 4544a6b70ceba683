"""Atoms, actions and states to shoring_msgs messages and back (no rospy calls)."""

import re

from shoring_msgs.msg import AbstractAction, AbstractState, Atom

_INTEGER = re.compile(r"-?\d+")


def _arg_to_text(arg):
    return str(arg)


def _text_to_arg(text):
    return int(text) if _INTEGER.fullmatch(text) else text


def atom_to_msg(atom):
    return Atom(name=atom[0], args=[_arg_to_text(a) for a in atom[1:]])


def msg_to_atom(msg):
    return (msg.name, *(_text_to_arg(a) for a in msg.args))


def state_to_msg(state):
    """A planner State (or any iterable of atoms) as shoring_msgs/AbstractState."""
    atoms = state.atoms() if hasattr(state, "atoms") else tuple(state)
    return AbstractState(atoms=[atom_to_msg(a) for a in atoms])


def msg_to_atoms(msg):
    return tuple(msg_to_atom(a) for a in msg.atoms)


def action_to_msg(action):
    return AbstractAction(name=action[0], args=[_arg_to_text(a) for a in action[1:]])


def msg_to_action(msg):
    return (msg.name, *(_text_to_arg(a) for a in msg.args))
