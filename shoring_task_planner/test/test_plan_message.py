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


REACH_P4 = problem_path("reach/lwa4p_l20_k2_p4_g2.yaml")


def test_node_offline_verifier_takes_a_reach_table():
    from shoring_task_planner.reach import ReachVerifier
    from shoring_task_planner.ros.planner_node import offline_verifier_from_parameters
    from shoring_task_planner.verifiers import AllOf

    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    name, verifier = offline_verifier_from_parameters(
        {"offline_verifier": f"reach:{REACH_P4}"}, problem
    )
    assert name == f"reach:{REACH_P4}" and isinstance(verifier, ReachVerifier)
    spec = f"thesis+reach:{REACH_P4}"
    _, verifier = offline_verifier_from_parameters({"offline_verifier": spec}, problem)
    assert isinstance(verifier, AllOf) and verifier.impossibility(problem) is None
    assert offline_verifier_from_parameters({"offline_verifier": "none"}, problem) == ("none", None)


def _bad_table(tmp_path):
    with open(REACH_P4, encoding="utf-8") as stream:
        text = stream.read().replace("reasons: [ok, ok, ok", "reasons: [okay, ok, ok", 1)
    path = tmp_path / "table.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    "spec, fragment",
    [
        ("reach:", "~offline_verifier: verifier reach: needs a table file"),
        (
            "reach:/nowhere/table.yaml",
            "~offline_verifier: /nowhere/table.yaml: cannot read the file",
        ),
        ("thesis+reach:BAD", "table.yaml:22: key 'places.0.reasons.0': must be one of ok,"),
        ("geometry", "~offline_verifier: unknown verifier 'geometry' (choose from none, thesis"),
        (3, "~offline_verifier is 3: give a text"),
        (
            f"reach:{REACH_P4}",
            "key 'geometry.tower_positions': the table is for 4 tower positions, problem "
            "shoring_2x2_p8_g2 has 8",
        ),
    ],
)
def test_node_offline_verifier_errors_name_the_parameter_and_the_key(tmp_path, spec, fragment):
    from shoring_task_planner.generate import make_problem_text
    from shoring_task_planner.problem_io import load_problem_text
    from shoring_task_planner.ros.planner_node import offline_verifier_from_parameters

    if isinstance(spec, str):
        spec = spec.replace("BAD", _bad_table(tmp_path))
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    if "tower_positions" in fragment:
        problem = load_problem_text(make_problem_text(2, 2, 8, 2), "p8.yaml")
    with pytest.raises(PlannerConfigError) as error:
        offline_verifier_from_parameters({"offline_verifier": spec}, problem)
    assert fragment in str(error.value)
    assert str(error.value).startswith("~offline_verifier")


def test_rejected_actions_keep_the_reach_tables_impossibility():
    """A replan that turns actions down (one failed when it was executed) only takes plans
    away: what the reach table proves impossible stays so, and is answered before a search."""
    from shoring_task_planner.generate import make_problem_text
    from shoring_task_planner.problem_io import load_problem_text
    from shoring_task_planner.ros.planner_node import (
        RejectingVerifier,
        offline_verifier_from_parameters,
    )

    problem = load_problem_text(make_problem_text(8, 2, 4, 2), "tower8.yaml")
    _, reach = offline_verifier_from_parameters({"offline_verifier": f"reach:{REACH_P4}"}, problem)
    expected = reach.impossibility(problem)
    assert expected is not None and expected.level == 8
    rejecting = RejectingVerifier(reach, [("moveTo", "tower", "n", 1)])
    assert rejecting.impossibility(problem).message == expected.message
    # a verifier that proves nothing, or none at all: the search decides
    thesis = RejectingVerifier(make_verifier("thesis", problem), [("moveTo", "tower", "n", 1)])
    assert thesis.impossibility(problem) is None
    assert RejectingVerifier(None, []).impossibility(problem) is None
