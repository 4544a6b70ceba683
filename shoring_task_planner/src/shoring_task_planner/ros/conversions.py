"""Atoms, actions, states and results to shoring_msgs messages and back (no rospy calls)."""

import re

from shoring_msgs.msg import AbstractAction, AbstractState, Atom, Plan

from ..terms import format_term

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


def result_to_plan_msg(result, verifier_name, stamp=None, verifier_calls=None):
    """A SearchResult as shoring_msgs/Plan; ``verifier_calls`` defaults to every check."""
    msg = Plan()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.found = result.found
    msg.actions = [action_to_msg(a) for a in result.plan]
    msg.action_strings = [format_term(a) for a in result.plan]
    msg.length = len(result.plan)
    msg.length_bound = -1 if result.length_bound is None else result.length_bound
    msg.planning_steps = result.planning_steps
    msg.geometric_checks = result.geometric_checks
    msg.verifier_calls = result.geometric_checks if verifier_calls is None else verifier_calls
    msg.seconds = result.seconds
    msg.search = result.search
    msg.optimizations = list(result.options.names())
    msg.verifier = verifier_name
    msg.message = result.message
    return msg
