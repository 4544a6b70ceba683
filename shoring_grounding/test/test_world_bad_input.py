"""World files that would hang, crash or mislead the grounding are refused by name."""

import pytest
from conftest import config_path

from shoring_grounding.grounding import Grounding, GroundingError
from shoring_grounding.world import WorldFileError, load_world_text

with open(config_path("thesis_example.yaml")) as stream:
    TEXT = stream.read()


def refused(old, new):
    assert old in TEXT, old
    with pytest.raises(WorldFileError) as caught:
        load_world_text(TEXT.replace(old, new, 1), "bad.yaml")
    return str(caught.value)


@pytest.mark.parametrize(
    "old, new, fragment",
    [
        (
            "[10.0, 2.0, 0.0]",
            "[.nan, 2.0, 0.0]",
            "key 'areas.tower_area.pose': every value must be a finite",
        ),
        (
            "[0.10, 0.60, 0.10]",
            "[0.10, 0.60, .inf]",
            "key 'block_size_m': every value must be a finite",
        ),
        (
            "[3.0, 3.0, -0.7853981633974483]",
            "[3.0, 1.0e+9, 0.0]",
            "key 'tower.pose': every value must be within",
        ),
        ("standoff_m: 0.9", "standoff_m: .nan", "key 'tower.standoff_m': must be a finite number"),
        ("standoff_m: 0.9", "standoff_m: 1000000.0", "key 'tower.standoff_m': must be at most 10"),
        ("max_levels: 4", "max_levels: 100000000", "key 'tower.max_levels': must be at most 200"),
        (
            "robot_positions: 4",
            "robot_positions: 100000000",
            "key 'tower.robot_positions': must be at most 64",
        ),
        (
            "grab_positions: 2",
            "grab_positions: 100000000",
            "key 'heap.grab_positions': must be at most 64",
        ),
        ("grasp_height_offset_m: 0.0", "grasp_height_offset_m: .nan", "must be a finite number"),
        (
            "name: t1",
            "name: tower_area",
            "key 'tower.name': frame name 'tower_area' is already used by areas.tower_area",
        ),
        ("name: h1", "name: heap_area", "key 'heap.name': frame name 'heap_area' is already used"),
        ("name: h1", "name: t1", "key 'heap.name': frame name 't1' is already used by tower.name"),
        (
            "name: t1",
            "name: world",
            "key 'tower.name': frame name 'world' is already used by frame",
        ),
    ],
)
def test_bad_values_are_named(old, new, fragment):
    assert fragment in refused(old, new)


def test_a_generated_frame_that_clashes_is_refused():
    # heap h1's slot frames are h1_slot_N; a tower named h1_slot_1 collides with the first.
    text = TEXT.replace("name: t1", "name: h1_slot_1", 1)
    with pytest.raises(GroundingError, match="frame name 'h1_slot_1' is used twice"):
        Grounding(load_world_text(text, "clash.yaml"))
