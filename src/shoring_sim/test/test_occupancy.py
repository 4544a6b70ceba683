"""Maps to wall boxes: every occupied cell covered once, no free cell covered, few boxes."""

import numpy as np
import pytest
from conftest import package_path
from shoring_sim.occupancy import MapFileError, cell_boxes, load_map, upsample, wall_boxes


def coverage(boxes, shape):
    count = np.zeros(shape, dtype=int)
    for b in boxes:
        count[b.row0 : b.row1, b.col0 : b.col1] += 1
    return count


def test_random_grids_are_covered_exactly():
    rng = np.random.default_rng(7)
    for density in (0.05, 0.3, 0.7):
        grid = rng.random((40, 60)) < density
        count = coverage(cell_boxes(grid), grid.shape)
        np.testing.assert_array_equal(count, grid.astype(int))  # each occupied once, free never


def test_a_wall_is_one_box():
    grid = np.zeros((20, 30), dtype=bool)
    grid[5:15, 10:12] = True  # a 10 x 2 cell wall
    grid[0, :] = True  # a full row
    boxes = cell_boxes(grid)
    assert len(boxes) == 2
    assert sorted(b.cells for b in boxes) == [20, 30]


def test_willow_map_is_covered_by_few_boxes():
    grid = load_map(package_path("maps", "willow-full.yaml"))
    assert grid.occupied.shape == (587, 540)
    assert grid.resolution_m == pytest.approx(0.1)
    occupied = int(grid.occupied.sum())
    boxes = cell_boxes(grid.occupied)
    np.testing.assert_array_equal(coverage(boxes, grid.occupied.shape), grid.occupied.astype(int))
    assert sum(b.cells for b in boxes) == occupied
    assert len(boxes) < occupied / 2  # rows merged: far fewer boxes than cells
    fine = upsample(grid, 2)
    assert int(fine.occupied.sum()) == 4 * occupied
    assert len(cell_boxes(fine.occupied)) == len(boxes)  # the same walls, the same boxes


def test_wall_boxes_are_in_map_coordinates(tmp_path):
    pgm = tmp_path / "m.pgm"
    pixels = np.full((4, 5), 254, dtype=np.uint8)
    pixels[0, 1] = 0  # top row of the image: the largest y
    pgm.write_bytes(b"P5\n# a comment\n5 4\n255\n" + pixels.tobytes())
    (tmp_path / "m.yaml").write_text(
        "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    grid = load_map(str(tmp_path / "m.yaml"))
    (box,) = wall_boxes(grid)
    assert box.center_xy_m == pytest.approx((-1.0 + 0.75, 2.0 + 3 * 0.5 + 0.25))
    assert box.size_xy_m == pytest.approx((0.5, 0.5))
    assert grid.is_occupied(-0.25, 3.9) and not grid.is_occupied(0.25, 3.9)


@pytest.mark.parametrize(
    "text, key",
    [
        ("image: m.pgm\norigin: [0, 0, 0]\n", "resolution"),
        ("image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", "resolution"),
        ("image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n", "origin"),
        ("image: m.pgm\nresolution: 0.1\norigin: [0, .inf, 0]\n", "origin"),
        (
            "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 2\n",
            "occupied_thresh",
        ),
        ("resolution: 0.1\norigin: [0, 0, 0]\n", "image"),
    ],
)
def test_bad_map_files_name_the_key(tmp_path, text, key):
    (tmp_path / "m.pgm").write_bytes(b"P5 1 1 255\n\x00")
    (tmp_path / "m.yaml").write_text(text)
    with pytest.raises(MapFileError, match=f"key '{key}'"):
        load_map(str(tmp_path / "m.yaml"))


def test_a_missing_image_names_the_file(tmp_path):
    (tmp_path / "m.yaml").write_text("image: gone.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFileError, match="gone.pgm"):
        load_map(str(tmp_path / "m.yaml"))
