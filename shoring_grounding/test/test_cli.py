"""The pose and draw_world commands: output, JSON and exit status."""

import json

import pytest
from conftest import config_path

from shoring_grounding.cli import draw_main, pose_main

WORLD = config_path("thesis_example.yaml")


def _pose(capsys, *args):
    status = pose_main([WORLD, *args])
    out, err = capsys.readouterr()
    return status, out, err


def test_block_on_the_tower_in_the_world(capsys):
    status, out, _ = _pose(capsys, "block(a,tower,1,1)", "--json")
    pose = json.loads(out)
    assert status == 0 and pose["frame"] == "t1_l1_east_1"
    assert (pose["x"], pose["y"]) == pytest.approx((13.1768, 4.8232), abs=5e-5)
    assert set(pose["quaternion"]) == {"x", "y", "z", "w"}


def test_block_in_the_robot_frame(capsys):
    status, out, _ = _pose(capsys, "tpos(t1,1,east,1)", "--in", "position(tower,n,1)", "--json")
    pose = json.loads(out)
    assert status == 0 and pose["relative_to"] == "mpos_t1_1"
    assert (pose["x"], pose["y"], pose["z"]) == pytest.approx((0.65, 0.0, 0.05), abs=1e-9)


def test_text_output(capsys):
    status, out, _ = _pose(capsys, "position(tower,n,2)")
    assert status == 0 and "yaw" in out and "quaternion" in out


def test_state_file_gives_the_direction(capsys, tmp_path):
    state = tmp_path / "state.yaml"
    state.write_text("state:\n  - direction(1,2)\n  - block(a,tower,1,1)\n")
    _, out, _ = _pose(capsys, "block(a,tower,1,1)", "--state", str(state), "--json")
    assert json.loads(out)["frame"] == "t1_l1_north_1"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["blok(a)"], "no position that can be grounded"),
        (["tpos(t1,9,east,1)"], "names no position"),
        (["mpos(t1,1)", "--in", "nowhere"], "neither a frame"),
    ],
)
def test_unknown_atoms_exit_2(capsys, args, fragment):
    status, _, err = _pose(capsys, *args)
    assert status == 2 and fragment in err


@pytest.mark.parametrize(
    "old, new, key",
    [
        ("[0.10, 0.60, 0.10]", "[0.10, -0.60, 0.10]", "block_size_m"),
        ("area: tower_area", "area: nowhere", "tower.area"),
        ("- [0.0, -0.8, 0.0]", "- [0.05, -1.3, 0.0]", "heap.slots.1"),
        ("pose: [3.0, 3.0, -0.7853981633974483]", "pose: [5.9, 3.0, 0.0]", "tower.pose"),
    ],
)
def test_bad_world_file_exits_2_with_the_key(capsys, tmp_path, old, new, key):
    # negative size, unknown area, overlapping heap slots, a tower that does not fit its area
    bad = tmp_path / "world.yaml"
    bad.write_text(open(WORLD).read().replace(old, new, 1))
    status = pose_main([str(bad), "mpos(t1,1)"])
    assert status == 2 and f"key '{key}'" in capsys.readouterr().err


def test_bad_state_file_exits_2(capsys, tmp_path):
    state = tmp_path / "state.yaml"
    state.write_text("state:\n  - block(a,tower\n")
    status, _, err = _pose(capsys, "mpos(t1,1)", "--state", str(state))
    assert status == 2 and "state.0" in err


def test_draw_world_writes_a_png(capsys, tmp_path):
    out = tmp_path / "world.png"
    state = tmp_path / "state.yaml"
    state.write_text(
        "state:\n  - direction(1,1)\n  - block(a,tower,1,1)\n  - position(tower,n,1)\n"
    )
    assert draw_main([WORLD, str(out), "--state", str(state)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_draw_world_bad_output_exits_2(capsys, tmp_path):
    assert draw_main([WORLD, str(tmp_path / "missing" / "x.png")]) == 2
