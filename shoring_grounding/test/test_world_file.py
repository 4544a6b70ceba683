"""A bad world file gives one error that names the key and the line."""

import pytest
from conftest import config_path

from shoring_grounding.world import WorldFileError, load_world, load_world_text

TEXT = open(config_path("thesis_example.yaml")).read()


def _error(old, new):
    assert old in TEXT, old
    with pytest.raises(WorldFileError) as info:
        load_world_text(TEXT.replace(old, new, 1), "bad.yaml")
    return info.value


def test_the_example_loads():
    world = load_world(config_path("thesis_example.yaml"))
    assert world.block_size_m == (0.1, 0.6, 0.1)
    assert world.tower.standoff_m == 0.9 and world.heap.grab_positions == 2


def test_negative_block_size():
    error = _error("[0.10, 0.60, 0.10]", "[0.10, -0.60, 0.10]")
    assert error.key == "block_size_m" and "positive" in str(error) and error.line == 6


def test_negative_area_size():
    error = _error("size_m: [6.0, 6.0]", "size_m: [6.0, -1.0]")
    assert error.key == "areas.tower_area.size_m"


def test_unknown_area():
    error = _error("  area: tower_area", "  area: towr_area")
    assert error.key == "tower.area" and "unknown area 'towr_area'" in str(error)


def test_overlapping_heap_slots():
    error = _error("- [0.0, -0.8, 0.0]", "- [0.05, -1.3, 0.0]")
    assert error.key == "heap.slots.1" and "overlaps heap slot 1" in str(error)


def test_heap_slot_outside_its_area():
    error = _error("- [0.0, 1.6, 0.0]", "- [0.0, 1.9, 0.0]")
    assert error.key == "heap.slots.4" and "outside area" in str(error)


def test_tower_that_does_not_fit_its_area():
    error = _error("pose: [3.0, 3.0, -0.7853981633974483]", "pose: [5.9, 3.0, 0.0]")
    assert error.key == "tower.pose" and "does not fit" in str(error)


def test_too_many_blocks_per_level():
    error = _error("blocks_per_level: 2", "blocks_per_level: 7")
    assert error.key == "tower.blocks_per_level"


def test_pole_wider_than_the_hole():
    text = TEXT.replace(
        "  robot_faces_tower: true",
        "  robot_faces_tower: true\n  pole: {radius_m: 0.3, height_m: 1.0}",
    )
    with pytest.raises(WorldFileError) as info:
        load_world_text(text, "bad.yaml")
    assert info.value.key == "tower.pole.radius_m"


def test_a_thin_pole_is_fine():
    text = TEXT.replace(
        "  robot_faces_tower: true",
        "  robot_faces_tower: true\n  pole: {radius_m: 0.05, height_m: 1.0}",
    )
    assert load_world_text(text, "ok.yaml").tower.pole.radius_m == 0.05


def test_too_few_heap_slots():
    error = _error("blocks: [a, b, c, d, e]", "blocks: [a, b, c, d, e, f]")
    assert error.key == "heap.slots" and "6 blocks need 6 heap slots" in str(error)


def test_block_named_twice():
    assert "named twice" in str(_error("blocks: [a, b, c, d, e]", "blocks: [a, b, a, d, e]"))


def test_missing_key():
    error = _error("  name: h1\n  area: heap_area\n", "  name: h1\n")
    assert error.key == "heap.area" and "missing key" in str(error)


def test_unknown_key():
    assert _error("  grab_positions: 2", "  grab_position: 2").key == "heap.grab_position"


def test_bad_vector():
    error = _error("  pose: [2.0, 2.0, 0.0]\n  slots", "  pose: [2.0, 2.0]\n  slots")
    assert error.key == "heap.pose" and "list of 3 numbers" in str(error)


def test_yaml_that_does_not_parse():
    error = _error("blocks: [a, b, c, d, e]", "blocks: [a, b, c")
    assert "YAML does not parse" in str(error)


def test_unreadable_file():
    with pytest.raises(WorldFileError, match="cannot read"):
        load_world("/nonexistent/world.yaml")
