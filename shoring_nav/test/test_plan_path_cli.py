"""The plan_path CLI: JSON fields, exit status 0 (found), 1 (no path), 2 (bad input)."""

import json
import os
import subprocess

import pytest

PLAN_PATH = os.environ.get("PLAN_PATH", "plan_path")
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
WILLOW = os.path.join(DATA, "willow-full.yaml")
ROOM = os.path.join(DATA, "room.yaml")


def run(*args):
    proc = subprocess.run([PLAN_PATH, *map(str, args)], capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout, proc.stderr


def test_found_on_willow():
    code, out, _ = run(WILLOW, 10, 10, 0, 40, 45, 1.57, "--json")
    assert code == 0
    result = json.loads(out)
    assert result["found"] is True
    assert result["reason"] == ""
    assert 46.0 < result["length_m"] < 70.0  # straight line 46.1 m
    assert result["seconds"] > 0


def test_print_path_ends_at_goal_with_its_orientation():
    code, out, _ = run(ROOM, 1.0, 1.0, 0, 9.0, 1.0, 0.7, "--json", "--print-path", "--astar")
    assert code == 0
    path = json.loads(out)["path"]
    assert path[0][:2] == pytest.approx([1.0, 1.0])
    assert path[-1] == pytest.approx([9.0, 1.0, 0.7])


def test_goal_in_a_wall_is_named():
    code, out, _ = run(ROOM, 1.0, 1.0, 0, 0.02, 3.0, 0, "--json")
    assert code == 1
    result = json.loads(out)
    assert result["found"] is False
    assert result["reason"] == "goal_in_obstacle"
    assert "(0.020, 3.000)" in result["message"]


def test_start_in_a_wall_is_named():
    code, out, _ = run(ROOM, 7.8, 4.25, 0, 1.0, 1.0, 0, "--json")  # inside the shelf
    assert code == 1
    assert json.loads(out)["reason"] == "start_in_obstacle"


def test_footprint_radius_is_used():
    # (1.0, 0.5) lies 0.4 m above the bottom wall's edge: free for a 0.3 m robot, not for 0.5 m.
    code, _, _ = run(ROOM, 1.0, 0.5, 0, 5.0, 3.0, 0, "--json", "--footprint-radius", "0.3")
    assert code == 0
    code, out, _ = run(ROOM, 1.0, 0.5, 0, 5.0, 3.0, 0, "--json", "--footprint-radius", "0.5")
    assert code == 1
    assert json.loads(out)["reason"] == "start_in_obstacle"


def test_bad_input_exits_2():
    code, out, err = run("/nonexistent/map.yaml", 0, 0, 0, 1, 1, 0, "--json")
    assert code == 2
    assert json.loads(out)["reason"] == "bad_input"
    assert "/nonexistent/map.yaml" in err
    code, _, err = run(WILLOW, 1, 2, 3)
    assert code == 2
    assert "expected MAP.yaml and 6 numbers" in err
    code, _, err = run(WILLOW, 1, 2, 3, 4, 5, "x")
    assert code == 2
    assert "not a number: 'x'" in err
