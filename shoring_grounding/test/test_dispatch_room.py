"""The rostest room: its world's tower, heap and robot positions lie in the map's free space,
except the one robot position that stands in the pillar on purpose."""

import pytest
import yaml
from conftest import config_path

from shoring_grounding.grounding import Grounding
from shoring_grounding.world import load_world


def read_map():
    info = yaml.safe_load(open(config_path("dispatch_room.yaml")))
    with open(config_path(info["image"]), "rb") as f:
        data = f.read()
    fields, offset = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; skip comments
        line_end = data.index(b"\n", offset)
        line = data[offset:line_end].split(b"#")[0].split()
        fields += line
        offset = line_end + 1
    assert fields[0] == b"P5"
    width, height = int(fields[1]), int(fields[2])
    return info, width, height, data[offset:]


@pytest.fixture(scope="module")
def room():
    info, width, height, pixels = read_map()
    resolution = info["resolution"]
    ox, oy = info["origin"][:2]

    def value(x, y):
        col, row = int((x - ox) / resolution), int((y - oy) / resolution)
        assert 0 <= col < width and 0 <= row < height, (x, y)
        return pixels[(height - 1 - row) * width + col]  # image rows run from the top

    return value


@pytest.fixture(scope="module")
def grounding():
    return Grounding(load_world(config_path("dispatch_room_world.yaml")))


def test_the_world_frame_is_the_map(grounding):
    assert grounding.world.frame == "map"


def test_map_is_a_walled_20_m_room():
    info, width, height, pixels = read_map()
    assert (width, height, info["resolution"]) == (400, 400, 0.05)
    assert pixels[0] == 0 and pixels[200 * 400 + 200] == 254


def test_tower_heap_and_robot_positions_are_free_but_one(grounding, room):
    frames = [f for f in grounding.frames if f.startswith(("mpos_", "h1_slot_", "t1_l1_"))]
    assert len(frames) == 4 + 4 * 2 + 4 + 4
    blocked = []
    for frame in frames:
        pose = grounding.pose(frame)
        if room(pose.x, pose.y) != 254:
            blocked.append(frame)
    assert blocked == ["mpos_c_2"]  # inside the pillar, for the "no path" test
