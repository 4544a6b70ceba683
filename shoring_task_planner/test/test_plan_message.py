"""A search result as shoring_msgs/Plan, and the planner node's problem parameter."""

import pytest

pytest.importorskip("shoring_msgs.msg", reason="shoring_msgs is not built (run make test)")

from conftest import problem_path  # noqa: E402

from shoring_task_planner.problem_io import ProblemFileError, load_problem  # noqa: E402
from shoring_task_planner.ros.plan_message import result_to_plan_msg  # noqa: E402
from shoring_task_planner.ros.planner_node import (  # noqa: E402
    PlannerConfigError,
    load_problem_from_parameters,
)
from shoring_task_planner.search import SearchOptions, depth_first  # noqa: E402
from shoring_task_planner.verifiers import make_verifier  # noqa: E402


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


@pytest.mark.parametrize(
    "search, params, expected",
    [
        ("dfs", {"heuristic": "hff", "weight": 3.0}, {}),
        ("astar", {}, {"heuristic": None, "checks": "lazy"}),
        ("gbfs", {"heuristic": "hadd"}, {"heuristic": "hadd", "checks": "lazy"}),
        (
            "wastar",
            {"weight": 1.5, "checks": "eager"},
            {"heuristic": None, "weight": 1.5, "checks": "eager"},
        ),
    ],
)
def test_node_search_settings_pass_what_the_search_takes(search, params, expected):
    from types import SimpleNamespace

    from shoring_task_planner.ros.planner_node import PlannerNode

    node = SimpleNamespace(search=search)
    assert PlannerNode._search_settings(node, params) == expected


@pytest.mark.parametrize(
    "params, fragment",
    [
        ({"heuristic": "lmcut2"}, "~heuristic: unknown heuristic 'lmcut2' (choose from hadd"),
        ({"weight": float("nan")}, "~weight: weight must be finite and at least 1"),
        ({"weight": 0.5}, "~weight: weight must be finite and at least 1"),
        ({"weight": "heavy"}, "~weight: weight must be a number"),
        ({"checks": "sometimes"}, "~checks: unknown check mode 'sometimes' (choose from lazy"),
    ],
)
def test_node_bad_search_settings_name_the_parameter(params, fragment):
    from types import SimpleNamespace

    from shoring_task_planner.ros.planner_node import PlannerNode

    with pytest.raises(PlannerConfigError) as error:
        PlannerNode._search_settings(SimpleNamespace(search="wastar"), params)
    assert fragment in str(error.value)
