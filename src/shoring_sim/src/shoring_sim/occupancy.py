"""map_server maps (YAML + PGM) as an occupancy grid, and the grid as a few wall boxes.

The YAML has map_server's keys (image, resolution, origin, negate, occupied_thresh,
free_thresh); the image is a binary or ASCII PGM (P5/P2). A cell is occupied, as map_server
decides it, when its occupancy probability p = (255 - value) / 255 (p = value / 255 with
``negate``) exceeds ``occupied_thresh``. Row 0 of :attr:`OccupancyMap.occupied` is the
bottom row of the image (the smallest y), so cell (row, col) covers
x in [origin_x + col * res, origin_x + (col + 1) * res) and the same for y.

:func:`wall_boxes` merges the occupied cells into rectangles: each row's runs of occupied
cells, then runs of equal extent in consecutive rows into one rectangle. Every occupied cell is
covered exactly once and no free cell is covered.
"""

import math
import os
from dataclasses import dataclass

import numpy as np
import yaml


class MapFileError(ValueError):
    """A map YAML or image that cannot be used; the message names the file and key."""

    def __init__(self, source, message, key=None):
        self.source, self.key = source, key
        key_part = f" key '{key}':" if key else ""
        super().__init__(f"{source}:{key_part} {message}")


@dataclass(frozen=True)
class OccupancyMap:
    occupied: np.ndarray  # bool [rows, cols], row 0 at the smallest y
    resolution_m: float
    origin_xy_m: tuple[float, float]
    source: str = "<memory>"

    @property
    def rows(self):
        return self.occupied.shape[0]

    @property
    def cols(self):
        return self.occupied.shape[1]

    @property
    def size_m(self):
        return (self.cols * self.resolution_m, self.rows * self.resolution_m)

    def cell_of(self, x_m, y_m):
        """(row, col) of the cell holding the point; may lie outside the grid."""
        col = math.floor((x_m - self.origin_xy_m[0]) / self.resolution_m)
        row = math.floor((y_m - self.origin_xy_m[1]) / self.resolution_m)
        return row, col

    def is_occupied(self, x_m, y_m):
        """True for an occupied cell; points outside the map count as free."""
        row, col = self.cell_of(x_m, y_m)
        if 0 <= row < self.rows and 0 <= col < self.cols:
            return bool(self.occupied[row, col])
        return False

    def any_occupied_in(self, x_min, y_min, x_max, y_max):
        """True when an occupied cell overlaps the axis-aligned rectangle."""
        r0, c0 = self.cell_of(x_min, y_min)
        r1, c1 = self.cell_of(x_max, y_max)
        r0, c0 = max(r0, 0), max(c0, 0)
        r1, c1 = min(r1, self.rows - 1), min(c1, self.cols - 1)
        if r0 > r1 or c0 > c1:
            return False
        return bool(self.occupied[r0 : r1 + 1, c0 : c1 + 1].any())


def read_pgm(path):
    """The pixels of a P5 (8 or 16 bit) or P2 PGM as a uint array [rows, cols], row 0 on top."""
    try:
        with open(path, "rb") as stream:
            data = stream.read()
    except OSError as error:
        raise MapFileError(path, f"cannot read the image: {error.strerror}") from None
    tokens, pos = [], 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos : pos + 1].isspace():
            pos += 1
        if pos < len(data) and data[pos : pos + 1] == b"#":
            while pos < len(data) and data[pos : pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos : pos + 1].isspace():
            pos += 1
        if start == pos:
            raise MapFileError(path, "truncated PGM header")
        tokens.append(data[start:pos])
    magic = tokens[0]
    if magic not in (b"P5", b"P2"):
        raise MapFileError(path, f"not a PGM image (magic {magic!r}; P5 or P2 expected)")
    try:
        width, height, maxval = (int(t) for t in tokens[1:])
    except ValueError:
        raise MapFileError(path, "PGM header holds no width, height and maxval") from None
    if width <= 0 or height <= 0 or not 0 < maxval < 65536:
        raise MapFileError(path, f"bad PGM size {width} x {height} or maxval {maxval}")
    if magic == b"P2":
        values = np.array(data[pos:].split(), dtype=np.int64)
    else:
        pos += 1  # the single whitespace after maxval
        dtype = np.uint8 if maxval < 256 else np.dtype(">u2")
        values = np.frombuffer(data, dtype=dtype, count=width * height, offset=pos)
    if values.size < width * height:
        raise MapFileError(path, f"PGM holds {values.size} pixels, {width * height} expected")
    return values[: width * height].reshape(height, width).astype(np.int64), maxval


def _number(doc, key, source, minimum=None, maximum=None):
    value = doc.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MapFileError(source, f"must be a finite number, got {value!r}", key)
    if (minimum is not None and value <= minimum) or (maximum is not None and value > maximum):
        raise MapFileError(source, f"must be in ({minimum}, {maximum}], got {value!r}", key)
    return float(value)


def load_map(path):
    """An :class:`OccupancyMap` from a map_server YAML file; errors name the file and key."""
    try:
        with open(path, encoding="utf-8") as stream:
            doc = yaml.safe_load(stream)
    except OSError as error:
        raise MapFileError(path, f"cannot read the file: {error.strerror}") from None
    except yaml.YAMLError as error:
        raise MapFileError(path, f"YAML does not parse: {error}") from None
    if not isinstance(doc, dict):
        raise MapFileError(path, "the file must hold a mapping of keys")
    for key in ("image", "resolution", "origin"):
        if key not in doc:
            raise MapFileError(path, "missing key", key)
    resolution = _number(doc, "resolution", path, minimum=0.0, maximum=10.0)
    origin = doc["origin"]
    if (
        not isinstance(origin, list)
        or len(origin) != 3
        or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in origin
        )
    ):
        raise MapFileError(path, f"must be a list of 3 finite numbers, got {origin!r}", "origin")
    if origin[2] != 0:
        raise MapFileError(path, "a rotated map (yaw != 0) is not supported", "origin")
    occupied_thresh = _number(
        {**{"occupied_thresh": 0.65}, **doc}, "occupied_thresh", path, 0.0, 1.0
    )
    negate = doc.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise MapFileError(path, f"must be 0 or 1, got {negate!r}", "negate")
    image = doc["image"]
    if not isinstance(image, str) or not image:
        raise MapFileError(path, f"must be a file name, got {image!r}", "image")
    image_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(path), image)
    pixels, maxval = read_pgm(image_path)
    value = pixels.astype(np.float64) / maxval
    probability = value if negate else 1.0 - value
    occupied = probability > occupied_thresh
    return OccupancyMap(
        occupied=np.ascontiguousarray(occupied[::-1]),
        resolution_m=resolution,
        origin_xy_m=(float(origin[0]), float(origin[1])),
        source=path,
    )


@dataclass(frozen=True)
class CellBox:
    """Occupied cells rows [row0, row1) x cols [col0, col1)."""

    row0: int
    col0: int
    row1: int
    col1: int

    @property
    def cells(self):
        return (self.row1 - self.row0) * (self.col1 - self.col0)


def cell_boxes(occupied):
    """Rectangles covering exactly the True cells: row runs, merged down equal columns."""
    occupied = np.asarray(occupied, dtype=bool)
    boxes = []
    open_runs = {}  # (col0, col1) -> row0 of the rectangle growing through the previous row
    rows, cols = occupied.shape
    padded = np.zeros(cols + 2, dtype=np.int8)
    for row in range(rows + 1):
        runs = set()
        if row < rows:
            padded[1:-1] = occupied[row]
            edges = np.flatnonzero(np.diff(padded))
            runs = set(zip(edges[0::2].tolist(), edges[1::2].tolist()))
        for run in list(open_runs):
            if run not in runs:
                boxes.append(CellBox(open_runs.pop(run), run[0], row, run[1]))
        for run in runs:
            open_runs.setdefault(run, row)
    return boxes


@dataclass(frozen=True)
class WallBox:
    """A wall box on the floor: centre (x, y) and full size (x, y) in metres."""

    center_xy_m: tuple[float, float]
    size_xy_m: tuple[float, float]


def wall_boxes(grid):
    """The occupied cells of an :class:`OccupancyMap` as merged boxes in map coordinates."""
    res, (ox, oy) = grid.resolution_m, grid.origin_xy_m
    return [
        WallBox(
            center_xy_m=(ox + (b.col0 + b.col1) * res / 2, oy + (b.row0 + b.row1) * res / 2),
            size_xy_m=((b.col1 - b.col0) * res, (b.row1 - b.row0) * res),
        )
        for b in cell_boxes(grid.occupied)
    ]


def upsample(grid, factor):
    """The same map at resolution / factor (each cell split into factor x factor cells)."""
    occupied = np.repeat(np.repeat(grid.occupied, factor, axis=0), factor, axis=1)
    return OccupancyMap(occupied, grid.resolution_m / factor, grid.origin_xy_m, grid.source)


def cells_near_occupied(occupied, reach_cells):
    """True for each cell with an occupied cell at most ``reach_cells`` rows and columns away
    (a square window, from 2-D prefix sums of the occupied cells)."""
    rows, cols = occupied.shape
    sums = np.zeros((rows + 1, cols + 1), np.int64)
    sums[1:, 1:] = occupied.astype(np.int64).cumsum(axis=0).cumsum(axis=1)
    r, c = np.arange(rows), np.arange(cols)
    r0, r1 = np.clip(r - reach_cells, 0, rows), np.clip(r + reach_cells + 1, 0, rows)
    c0, c1 = np.clip(c - reach_cells, 0, cols), np.clip(c + reach_cells + 1, 0, cols)
    total = (
        sums[np.ix_(r1, c1)] - sums[np.ix_(r0, c1)] - sums[np.ix_(r1, c0)] + sums[np.ix_(r0, c0)]
    )
    return total > 0
