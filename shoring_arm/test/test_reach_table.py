"""reach_table: its answers agree with direct plan_query calls; the committed tables are current.

Needs the built plan_queries and plan_query (rosrun, from the devel space) and
shoring_task_planner's table reader.
"""

import json
import math
import os
import subprocess
import sys
from importlib.machinery import SourceFileLoader
from importlib.util import module_from_spec, spec_from_loader

import numpy as np
import pytest
import yaml

from shoring_task_planner.reach import load_reach_table

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
SCRIPT = os.path.join(HERE, "..", "scripts", "reach_table")
URDF = os.path.join(ROOT, "src", "shoring_description", "urdf", "shoring_robot.urdf")
CONFIG = os.path.join(HERE, "..", "config", "arm_planner.yaml")
TABLES = os.path.join(ROOT, "shoring_task_planner", "problems", "reach")
PATHS = ["--urdf", URDF, "--config", CONFIG]


def load_tool():
    loader = SourceFileLoader("reach_table", SCRIPT)
    module = module_from_spec(spec_from_loader("reach_table", loader))
    loader.exec_module(module)
    return module


def named(name):
    with open(CONFIG, encoding="utf-8") as stream:
        return yaml.safe_load(stream)["named_configurations"][name]


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    out = tmp_path_factory.mktemp("reach") / "table.yaml"
    args = ["--levels", "9", "--tower-positions", "4", "--grab-positions", "2", *PATHS, str(out)]
    done = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return load_reach_table(str(out))


# -- the geometry written out again, as matrices (the tool uses plane trigonometry) ----------


def frame(x, y, z, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, z], [0, 0, 0, 1.0]])


def robot_frame(n, count, standoff_m):
    angle = 2 * math.pi * (n - 1) / count
    return frame(standoff_m * math.cos(angle), standoff_m * math.sin(angle), 0, angle + math.pi)


def slot_frame(level, direction, slot):
    offset = 0.25 if slot == 1 else -0.25  # two 0.10 x 0.60 blocks per level
    z = (level - 0.5) * 0.10
    return frame(offset, 0, z, 0) if direction == 1 else frame(0, offset, z, math.pi / 2)


def seen_from(robot, matrix):
    local = np.linalg.inv(robot) @ matrix
    return [local[0, 3], local[1, 3], local[2, 3], math.atan2(local[1, 0], local[0, 0])]


def plan_query(operation, target, blocks, start):
    command = ["rosrun", "shoring_arm", "plan_query", f"--{operation}"]
    command += [f"{v:.6f}" for v in target]
    for block in blocks:
        command += ["--block"] + [f"{v:.6f}" for v in block]
    command += ["--start"] + [str(q) for q in start] + PATHS + ["--json"]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr
    answer = json.loads(done.stdout)
    return "ok" if answer["success"] else answer["reason"]


def direct_place(position, direction, slot, others, level):
    robot = robot_frame(position, 4, 0.9)
    blocks = []
    for lower in range(1, level):
        lower_direction = direction if (level - lower) % 2 == 0 else 3 - direction
        blocks += [slot_frame(lower, lower_direction, n) for n in (1, 2)]
    if others == "filled":
        blocks.append(slot_frame(level, direction, 3 - slot))
    target = seen_from(robot, slot_frame(level, direction, slot))
    return plan_query("place", target, [seen_from(robot, b) for b in blocks], named("transport"))


SAMPLES = [  # position, direction, slot, others, level
    (1, 1, 1, "empty", 1),
    (1, 1, 1, "filled", 7),
    (1, 1, 1, "empty", 8),
    (1, 1, 1, "filled", 9),
    (1, 1, 2, "empty", 3),
    (2, 2, 1, "filled", 4),
    (2, 1, 1, "empty", 2),
    (3, 1, 2, "empty", 6),
    (3, 1, 2, "filled", 8),
    (4, 2, 2, "filled", 5),
    (4, 2, 1, "empty", 5),
]


def test_the_table_agrees_with_direct_plan_query_calls(table):
    seen = set()
    for position, direction, slot, others, level in SAMPLES:
        direct = direct_place(position, direction, slot, others, level)
        assert table.place_reason(position, level, direction, slot, others) == direct, (
            position,
            direction,
            slot,
            others,
            level,
        )
        seen.add(direct)
    # The samples cover a reachable slot and both ways of missing one.
    assert {"ok", "approach_blocked", "no_ik_solution"} <= seen


def test_the_heap_grasps_agree_with_direct_plan_query_calls(table):
    block = frame(0, 0, 0.05, 0)
    neighbours = [frame(0, -0.8, 0.05, 0), frame(0, 0.8, 0.05, 0)]
    for grab in (1, 2):
        robot = robot_frame(grab, 2, 0.8)
        direct = plan_query(
            "pick",
            seen_from(robot, block),
            [seen_from(robot, b) for b in neighbours],
            named("home"),
        )
        assert table.picks[grab] == direct


def test_the_table_records_the_geometry_it_was_made_for(table):
    g = table.geometry
    assert g["arm_mount_m"] == [0.3, 0.0, 0.36]  # the URDF's arm_mount_joint
    assert g["place_start_rad"] == named("transport") and g["pick_start_rad"] == named("home")
    for n, pose in enumerate(g["tower_robot_poses"], start=1):
        matrix = robot_frame(n, 4, 0.9)
        assert pose[:2] == pytest.approx(matrix[:2, 3], abs=1e-6)


@pytest.mark.parametrize("name", sorted(os.listdir(TABLES)))
def test_the_committed_tables_fit_the_current_robot(name):
    # A table made before the URDF's arm mount, the named configurations or the grounding
    # conventions changed is refused: make it again with the command in its made_by.
    tool = load_tool()
    path = os.path.join(TABLES, name)
    with open(path, encoding="utf-8") as stream:
        made_by = yaml.safe_load(stream)["made_by"].split()
    assert made_by[0] == "reach_table"
    args = tool.build_parser().parse_args(made_by[1:] + PATHS + ["-"])
    expected = tool.geometry(args, URDF, CONFIG)
    assert load_reach_table(path, expected_geometry=expected).levels == args.levels


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--levels", "0", "-"], "argument --levels: must be in [1, 200]"),
        (["--levels", "2", "--standoff-m", "nan", "-"], "argument --standoff-m"),
        (
            ["--levels", "2", "--plan-queries", "/nonexistent/plan_queries", *PATHS, "-"],
            "cannot run",
        ),
        (["--levels", "2", "--urdf", "/nonexistent.urdf", "--config", CONFIG, "-"], "URDF"),
    ],
)
def test_bad_input_exits_2_naming_it(args, fragment):
    done = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    assert done.returncode == 2
    assert fragment in done.stderr
