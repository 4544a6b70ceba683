"""Bad arguments and problem files end with exit 2 and a message that names them."""

import os
import subprocess
import sys

import pytest
from conftest import problem_path

from shoring_task_planner.cli import main

DEMO = problem_path("shoring_table6_1_variant4.yaml")
SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--max-seconds", "nan"], "--max-seconds: must be a finite number above 0, got 'nan'"),
        (["--max-seconds", "inf"], "--max-seconds: must be a finite number above 0"),
        (["--max-seconds", "-1"], "--max-seconds: must be a finite number above 0"),
        (["--max-length", "-1"], "--max-length: must be in [0, 100000], got -1"),
        (["--max-length", "100000000"], "--max-length: must be in [0, 100000]"),
        (["--max-depth", "0"], "--max-depth: must be in [1, 1000000], got 0"),
        (["--max-depth", "abc"], "--max-depth: must be an integer, got 'abc'"),
    ],
)
def test_bad_arguments_exit_2_naming_the_option(capsys, args, fragment):
    with pytest.raises(SystemExit) as caught:
        main([DEMO, *args])
    assert caught.value.code == 2
    assert fragment in capsys.readouterr().err


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("domain: [shoring]\n", "key 'domain': unknown domain ['shoring']"),
        (
            "domain: shoring\ntower: {blocks: [a, b], height: 100000000}\n",
            "key 'tower.height': must be at most 200",
        ),
        (
            "domain: shoring\ntower: {blocks: [a, b], height: 1, robot_positions: 100000000}\n",
            "key 'tower.robot_positions': must be at most 64",
        ),
        (
            "domain: shoring\ntower: {blocks: [a, b], height: 1, grab_positions: 100000000}\n",
            "key 'tower.grab_positions': must be at most 64",
        ),
        (
            "domain: shoring\nlength_bound: 3000000000\ntower: {blocks: [a, b], height: 1}\n",
            "key 'length_bound': must be at most 100000",
        ),
        ("a: &x [*x]\n", "an alias refers to itself"),
    ],
)
def test_bad_problem_files_exit_2_naming_the_key(tmp_path, capsys, text, fragment):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert main([str(path)]) == 2
    assert fragment in capsys.readouterr().err


def test_a_problem_file_that_is_not_utf8_exits_2(tmp_path, capsys):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"domain: shoring\nname: caf\xe9\n")
    assert main([str(path)]) == 2
    assert "is not UTF-8 text" in capsys.readouterr().err


def test_a_reader_that_leaves_early_is_no_error():
    # `plan ... | head -1`: the pipe closes after the first line; no traceback, normal exit.
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]); from shoring_task_planner.cli import main;"
        " raise SystemExit(main([sys.argv[2], '--verifier', 'thesis']))"
    )
    plan = subprocess.Popen(
        [sys.executable, "-c", code, SRC, DEMO], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    plan.stdout.read(10)
    plan.stdout.close()
    _, err = plan.communicate(timeout=60)
    assert plan.returncode == 0, err.decode()
    assert b"Traceback" not in err
