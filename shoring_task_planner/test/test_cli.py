"""The plan command: output, JSON keys and exit status."""

import json

import pytest
from conftest import problem_path

from shoring_task_planner.cli import main


def _run(capsys, *args):
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_plans_the_demo_tower(capsys):
    status, out, _ = _run(
        capsys, problem_path("shoring_table6_1_variant4.yaml"), "--verifier", "thesis"
    )
    assert status == 0
    assert "plan (18 actions)" in out and "planning steps:   92" in out


def test_json_has_the_documented_keys(capsys):
    status, out, _ = _run(
        capsys, problem_path("shoring_table6_1_variant4.yaml"), "--verifier", "thesis", "--json"
    )
    summary = json.loads(out)
    assert status == 0
    assert summary["plan"][0] == "moveTo(heap,a,1)"
    assert summary["length"] == 18
    assert summary["planning_steps"] == 92
    assert summary["geometric_checks"] == 31
    assert summary["seconds"] >= 0


def test_no_plan_within_bound_exits_1_and_names_the_bound(capsys):
    status, out, err = _run(
        capsys, problem_path("logistics_table6_3_variant3.yaml"), "--max-length", "5"
    )
    assert status == 1
    assert "length bound 5" in err


def test_iterative_deepening_reports_every_bound(capsys):
    status, out, _ = _run(
        capsys, problem_path("logistics_table6_3_variant3.yaml"), "--search", "id", "--json"
    )
    summary = json.loads(out)
    assert status == 0 and summary["planning_steps"] == 1_343_142
    assert [it["length_bound"] for it in summary["iterations"]] == list(range(1, 10))


def test_runaway_exits_1(capsys):
    status, _, err = _run(
        capsys,
        problem_path("shoring_table6_1_variant3.yaml"),
        "--opt",
        "none",
        "--verifier",
        "thesis",
        "--max-depth",
        "200",
    )
    assert status == 1 and "depth reached 200" in err


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["/no/such/file.yaml"], "cannot read"),
        (
            [problem_path("shoring_table6_1_variant4.yaml"), "--opt", "lenght"],
            "unknown optimization",
        ),
    ],
)
def test_bad_input_exits_2(capsys, args, fragment):
    status, _, err = _run(capsys, *args)
    assert status == 2 and fragment in err


GOOD_TOWER = "domain: shoring\ntower:\n  blocks: [a, b, c, d]\n  height: 2\n"
LOGISTICS = "domain: logistics\nlength_bound: 3\ninit:\n  - pos(c,1)\ngoal:\n  - pos(c,1)\n"


@pytest.mark.parametrize(
    "text, fragment",
    [
        (GOOD_TOWER.replace("  height: 2\n", ""), "key 'tower.height': missing key"),
        (
            LOGISTICS.replace("  - pos(c,1)\ngoal", "  - pakage(c,1)\ngoal"),
            "unknown predicate 'pakage'",
        ),
        (GOOD_TOWER.replace("height: 2", "height: 0"), "key 'tower.height': must be at least 1"),
        (GOOD_TOWER.replace("[a, b, c, d]", "[a, b, a, d]"), "block 'a' is named twice"),
        (GOOD_TOWER.replace("[a, b, c, d]", "[a, b, c, d"), "YAML does not parse"),
    ],
    ids=["missing key", "unknown predicate", "zero levels", "block twice", "bad YAML"],
)
def test_bad_problem_file_exits_2_naming_file_and_problem(capsys, tmp_path, text, fragment):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    status, _, err = _run(capsys, str(bad))
    assert status == 2 and fragment in err and str(bad) in err


def test_cache_checks_reports_the_calls_that_reached_the_verifier(capsys):
    args = [problem_path("shoring_table6_1_variant3.yaml"), "--opt", "length,toggle"]
    _, out, _ = _run(capsys, *args, "--verifier", "thesis", "--cache-checks", "--json")
    summary = json.loads(out)
    assert summary["planning_steps"] == 347_912 and summary["geometric_checks"] == 78_373
    assert summary["verifier_calls"] == 14  # one per grounded query (thesis rule)
    _, out, _ = _run(capsys, *args, "--verifier", "thesis", "--json")
    assert json.loads(out)["verifier_calls"] == 78_373
