"""Atoms, states and results as shoring_msgs messages and back (needs the built messages)."""

import pytest

pytest.importorskip("shoring_msgs.msg", reason="shoring_msgs is not built (run make test)")

from conftest import problem_path  # noqa: E402

from shoring_task_planner.problem_io import ProblemFileError, load_problem  # noqa: E402
from shoring_task_planner.ros.conversions import (  # noqa: E402
    action_to_msg,
    atom_to_msg,
    msg_to_action,
    msg_to_atom,
    msg_to_atoms,
    result_to_plan_msg,
    state_to_msg,
)
from shoring_task_planner.ros.planner_node import (  # noqa: E402
    PlannerConfigError,
    load_problem_from_parameters,
)
from shoring_task_planner.search import SearchOptions, depth_first  # noqa: E402
from shoring_task_planner.verifiers import make_verifier  # noqa: E402


def test_atom_round_trip_keeps_integers_and_constants():
    atom = ("block", "a", "tower", 2, 1)
    msg = atom_to_msg(atom)
    assert msg.name == "block" and msg.args == ["a", "tower", "2", "1"]
    assert msg_to_atom(msg) == atom


def test_state_round_trip():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    state = problem.initial_state()
    assert set(msg_to_atoms(state_to_msg(state))) == state.as_set()


def test_action_round_trip():
    action = ("putParallel", "b", "a", 1, 2, 1)
    assert msg_to_action(action_to_msg(action)) == action


def test_plan_message_carries_the_result():
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    result = depth_first(problem, SearchOptions(), make_verifier("thesis", problem))
    msg = result_to_plan_msg(result, "thesis (offline)")
    assert msg.found and msg.length == 18 and msg.length_bound == 18
    assert msg.action_strings[0] == "moveTo(heap,a,1)"
    assert msg.actions[3].name == "putFirst" and msg.actions[3].args == ["a", "1", "1", "1"]
    assert (msg.planning_steps, msg.geometric_checks, msg.verifier_calls) == (92, 31, 31)
    assert msg.optimizations == ["length", "toggle", "action"]


def test_inline_problem_parameter():
    params = {"problem": {"domain": "shoring", "tower": {"blocks": ["a", "b"], "height": 1}}}
    problem = load_problem_from_parameters(params)
    assert problem.length_bound == 9


def test_inline_problem_errors_name_the_key():
    with pytest.raises(ProblemFileError, match="tower.height"):
        load_problem_from_parameters({"problem": {"domain": "shoring", "tower": {"blocks": ["a"]}}})


def test_no_problem_parameter():
    with pytest.raises(PlannerConfigError, match="problem_file"):
        load_problem_from_parameters({})
