"""Scenario files: the test scenarios load; each bad input is named by file, line and key."""

import os

import pytest
from conftest import package_path
from shoring_sim.scenario import ScenarioError, load_scenario, load_scenario_text, resolve_path

GOOD = """\
map: ../maps/willow-full.yaml
world: test_room_world.yaml
robot_start: {x: 22.3, y: 11.0, yaw: 3.14}
obstacles:
  - {name: crate, x: 24.0, y: 10.0, yaw: 0.0, size_m: [0.4, 0.4, 0.5]}
initial_state:
  heap: [a, b]
  heap_slots: [2, 1]
  tower:
    - {block: c, level: 1, direction: 1, slot: 1}
    - {block: d, level: 2, direction: north, slot: 2}
faults:
  - {type: block_slip, block: c, after_grasp_s: 2.0}
  - {type: obstacle_appears, trigger_topic: /planner/plan, name: box, x: 1, y: 2, yaw: 0,
     size_m: [0.4, 0.4, 0.5]}
  - {type: arm_goal_fails, goal_index: 3}
"""


def load(text):
    return load_scenario_text(text, package_path("scenarios", "inline.yaml"))


def test_every_test_scenario_loads():
    folder = package_path("scenarios")
    names = sorted(n for n in os.listdir(folder) if n.startswith("test_") and "world" not in n)
    assert names
    for name in names:
        scenario = load_scenario(os.path.join(folder, name))
        assert scenario.world.frame == "map"


def test_a_full_scenario():
    s = load(GOOD)
    assert s.heap == {"a": 2, "b": 1}
    assert [(t.block, t.level, t.direction, t.slot) for t in s.tower] == [
        ("c", 1, 1, 1),
        ("d", 2, 2, 2),
    ]
    assert s.obstacles[0].size_m == (0.4, 0.4, 0.5)
    assert [f.type for f in s.faults] == ["block_slip", "obstacle_appears", "arm_goal_fails"]
    assert s.faults[1].obstacle.name == "box" and s.faults[2].goal_index == 3
    assert s.robot_start == (22.3, 11.0, 3.14)


def test_default_initial_state_puts_every_block_on_its_heap_slot():
    s = load(GOOD.split("obstacles:")[0])
    assert s.heap == {"a": 1, "b": 2, "c": 3, "d": 4} and s.tower == []


def test_package_paths_resolve():
    assert (
        resolve_path("package://p/x/y.yaml", "/", lambda name: f"/opt/{name}") == "/opt/p/x/y.yaml"
    )
    assert resolve_path("a.yaml", "/base") == "/base/a.yaml"


BAD = [
    ("map: ../maps/willow-full.yaml", "map: ../maps/nowhere.yaml", "map", "no such file"),
    ("world: test_room_world.yaml", "world: ../maps/willow-full.yaml", "world", ""),
    (
        "robot_start: {x: 22.3, y: 11.0, yaw: 3.14}",
        "robot_start: {x: .nan, y: 1, yaw: 0}",
        "robot_start.x",
        "finite",
    ),
    (
        "robot_start: {x: 22.3, y: 11.0, yaw: 3.14}",
        "robot_start: {x: 1, y: 1}",
        "robot_start.yaw",
        "missing",
    ),
    (
        "robot_start: {x: 22.3, y: 11.0, yaw: 3.14}",
        "robot_start: {x: 1, y: 1, yaw: 0, z: 2}",
        "robot_start.z",
        "unknown key",
    ),
    (
        "size_m: [0.4, 0.4, 0.5]}",
        "size_m: [0.4, -0.4, 0.5]}",
        "obstacles.0.size_m.1",
        "greater than 0",
    ),
    ("name: crate,", "name: a,", "obstacles.0.name", "used twice"),
    ("heap: [a, b]", "heap: [a, z]", "initial_state.heap.1", "unknown block 'z'"),
    ("heap: [a, b]", "heap: [a, a]", "initial_state.heap.1", "named twice"),
    ("heap_slots: [2, 1]", "heap_slots: [2, 9]", "initial_state.heap_slots.1", "does not exist"),
    ("heap_slots: [2, 1]", "heap_slots: [2]", "initial_state.heap_slots", "1 slots for 2"),
    ("{block: c, level: 1,", "{block: a, level: 1,", "initial_state.tower.0.block", "placed twice"),
    (
        "level: 2, direction: north",
        "level: 9, direction: north",
        "initial_state.tower.1.level",
        "above",
    ),
    ("direction: north", "direction: up", "initial_state.tower.1.direction", "unknown direction"),
    (
        "direction: north, slot: 2",
        "direction: north, slot: 3",
        "initial_state.tower.1.slot",
        "does not exist",
    ),
    (
        "level: 2, direction: north, slot: 2",
        "level: 1, direction: north, slot: 1",
        "initial_state.tower.1",
        "holds two",
    ),
    ("type: block_slip, block: c", "type: block_fly, block: c", "faults.0.type", "unknown fault"),
    ("after_grasp_s: 2.0", "after_grasp_s: -1", "faults.0.after_grasp_s", "at least 0"),
    ("goal_index: 3", "goal_index: 0", "faults.2.goal_index", "at least 1"),
    ("trigger_topic: /planner/plan,", "trigger_topic: '',", "faults.1.trigger_topic", "non-empty"),
    ("faults:", "fault:", "fault", "unknown key"),
]


@pytest.mark.parametrize("old, new, key, reason", BAD, ids=[b[2] + ":" + b[3] for b in BAD])
def test_bad_input_names_file_and_key(old, new, key, reason):
    assert old in GOOD
    with pytest.raises(ScenarioError) as info:
        load(GOOD.replace(old, new, 1))
    text = str(info.value)
    assert "inline.yaml" in text
    assert f"key '{key}'" in text
    assert reason in text


def test_a_world_not_in_map_is_refused(tmp_path):
    world = open(package_path("scenarios", "test_room_world.yaml")).read()
    (tmp_path / "w.yaml").write_text(world.replace("frame: map", "frame: world"))
    text = GOOD.replace("world: test_room_world.yaml", f"world: {tmp_path / 'w.yaml'}")
    with pytest.raises(ScenarioError, match="frame must be map"):
        load(text)


def test_yaml_syntax_error_names_the_line():
    with pytest.raises(ScenarioError, match=r"inline.yaml:\d+"):
        load("map: [unclosed\n")
