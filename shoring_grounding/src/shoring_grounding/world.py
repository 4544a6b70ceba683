"""The world description (YAML): areas, tower, heap, blocks, gripper; validated on load.

Schema (``config/thesis_example.yaml`` is a complete example)::

    frame: world                       # fixed frame (= map); default world
    block_size_m: [0.10, 0.60, 0.10]   # width, length, height (the RoboCup Rescue block)
    blocks: [a, b, c, d]               # block names; heap slots are assigned in this order
    areas:                             # each: pose [x, y, yaw] of its corner in the fixed
      tower_area: {pose: [10, 2, 0], size_m: [6, 6]}   # frame, size along its x and y
      heap_area:  {pose: [0, 2, 0],  size_m: [4, 4]}
    tower:
      name: t1
      area: tower_area
      pose: [3.0, 3.0, -0.785398]      # in the area frame
      blocks_per_level: 2              # 2 shoring tower, 3 Jenga tower
      max_levels: 4                    # levels that get slot frames
      robot_positions: 4               # manipulation positions around the tower
      standoff_m: 0.9                  # tower centre to robot base
      robot_faces_tower: true          # false: the yaw of the thesis's T_r1 (no rotation)
      pole: {radius_m: 0.05, height_m: 1.5}   # optional, at the tower's centre
    heap:
      name: h1
      area: heap_area
      pose: [2.0, 2.0, 0.0]            # in the area frame
      slots: [[0, -0.6, 0], [0, 0, 0], [0, 0.6, 0]]   # block poses [x, y, yaw] in h1
      grab_positions: 2                # robot positions per heap block
      standoff_m: 0.8                  # block centre to robot base
    gripper:
      grasp_height_offset_m: 0.0       # tool point above the block's centre
"""

import math
from dataclasses import dataclass

from shoring_common.yamldoc import YamlDocument, YamlFileError, read_text

from .transforms import transform


class WorldFileError(YamlFileError):
    """A world description is malformed; the message names the file, line and key."""


@dataclass(frozen=True)
class Area:
    name: str
    pose: tuple[float, float, float]  # x_m, y_m, yaw_rad of the area's corner
    size_m: tuple[float, float]


@dataclass(frozen=True)
class Pole:
    radius_m: float
    height_m: float


@dataclass(frozen=True)
class Tower:
    name: str
    area: str
    pose: tuple[float, float, float]
    blocks_per_level: int = 2
    max_levels: int = 4
    robot_positions: int = 4
    standoff_m: float = 0.9
    robot_faces_tower: bool = True
    pole: Pole | None = None


@dataclass(frozen=True)
class Heap:
    name: str
    area: str
    pose: tuple[float, float, float]
    slots: tuple[tuple[float, float, float], ...]
    grab_positions: int = 2
    standoff_m: float = 0.8


@dataclass(frozen=True)
class World:
    frame: str
    block_size_m: tuple[float, float, float]  # width, length, height
    blocks: tuple[str, ...]
    areas: dict[str, Area]
    tower: Tower
    heap: Heap
    grasp_height_offset_m: float = 0.0

    @property
    def block_width_m(self):
        return self.block_size_m[0]

    @property
    def block_length_m(self):
        return self.block_size_m[1]

    @property
    def block_height_m(self):
        return self.block_size_m[2]

    def heap_slot_of(self, block):
        """Index (0-based) of the heap slot that holds ``block`` at the start."""
        try:
            return self.blocks.index(block)
        except ValueError:
            known = ", ".join(self.blocks)
            raise KeyError(f"unknown block {block!r} (the world has {known})") from None


# Bounds that keep every derived quantity small: a ceiling needs tens of levels, not millions.
MAX_COORDINATE_M = 1.0e4
MAX_STANDOFF_M = 10.0
MAX_LEVELS = 200
MAX_PER_LEVEL = 16
MAX_POSITIONS = 64

TOP_KEYS = {"frame", "block_size_m", "blocks", "areas", "tower", "heap", "gripper"}
TOWER_KEYS = {
    "name",
    "area",
    "pose",
    "blocks_per_level",
    "max_levels",
    "robot_positions",
    "standoff_m",
    "robot_faces_tower",
    "pole",
}
HEAP_KEYS = {"name", "area", "pose", "slots", "grab_positions", "standoff_m"}


class _WorldDocument(YamlDocument):
    def __init__(self, text, source):
        super().__init__(text, source, WorldFileError)

    def vector(self, path, length, positive=False, required=True, default=None):
        value = self.get(path, required, default)
        if (
            not isinstance(value, (list, tuple))
            or len(value) != length
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)
        ):
            raise self.error(path, f"must be a list of {length} numbers, got {value!r}")
        if not all(math.isfinite(v) for v in value):
            raise self.error(path, f"every value must be a finite number, got {list(value)}")
        if any(abs(v) > MAX_COORDINATE_M for v in value):
            raise self.error(
                path, f"every value must be within +-{MAX_COORDINATE_M:g}, got {list(value)}"
            )
        if positive and any(v <= 0 for v in value):
            raise self.error(path, f"every value must be positive, got {list(value)}")
        return tuple(float(v) for v in value)

    def name(self, path, default=None):
        value = self.get(path, default is None, default)
        if not isinstance(value, str) or not value.isidentifier():
            raise self.error(path, f"must be a name (letters, digits, _), got {value!r}")
        return value

    def flag(self, path, default):
        value = self.get(path, False, default)
        if not isinstance(value, bool):
            raise self.error(path, f"must be true or false, got {value!r}")
        return value


def _areas(doc):
    areas = doc.get(("areas",))
    if not isinstance(areas, dict) or not areas:
        raise doc.error(("areas",), "must map area names to {pose, size_m}")
    result = {}
    for name in areas:
        if not isinstance(name, str) or not name.isidentifier():
            raise doc.error(("areas", name), f"area name must be a frame name, got {name!r}")
        doc.check_keys(("areas", name), {"pose", "size_m"})
        result[name] = Area(
            name=name,
            pose=doc.vector(("areas", name, "pose"), 3),
            size_m=doc.vector(("areas", name, "size_m"), 2, positive=True),
        )
    return result


def _area_name(doc, path, areas):
    name = doc.get(path)
    if name not in areas:
        raise doc.error(path, f"unknown area {name!r} (areas: {', '.join(areas)})")
    return name


def _pole(doc):
    if doc.get(("tower", "pole"), required=False) is None:
        return None
    doc.check_keys(("tower", "pole"), {"radius_m", "height_m"})
    return Pole(
        radius_m=doc.number(("tower", "pole", "radius_m"), 0.0, exclusive=True),
        height_m=doc.number(("tower", "pole", "height_m"), 0.0, exclusive=True),
    )


def _tower(doc, areas):
    doc.check_keys(("tower",), TOWER_KEYS)
    return Tower(
        name=doc.name(("tower", "name"), default="t1"),
        area=_area_name(doc, ("tower", "area"), areas),
        pose=doc.vector(("tower", "pose"), 3),
        blocks_per_level=doc.integer(("tower", "blocks_per_level"), 1, False, 2, MAX_PER_LEVEL),
        max_levels=doc.integer(("tower", "max_levels"), 1, False, 4, MAX_LEVELS),
        robot_positions=doc.integer(("tower", "robot_positions"), 1, False, 4, MAX_POSITIONS),
        standoff_m=doc.number(
            ("tower", "standoff_m"), 0.0, False, 0.9, exclusive=True, maximum=MAX_STANDOFF_M
        ),
        robot_faces_tower=doc.flag(("tower", "robot_faces_tower"), True),
        pole=_pole(doc),
    )


def _heap(doc, areas):
    doc.check_keys(("heap",), HEAP_KEYS)
    slots = doc.get(("heap", "slots"))
    if not isinstance(slots, list) or not slots:
        raise doc.error(("heap", "slots"), "must be a list of block poses [x, y, yaw]")
    return Heap(
        name=doc.name(("heap", "name"), default="h1"),
        area=_area_name(doc, ("heap", "area"), areas),
        pose=doc.vector(("heap", "pose"), 3),
        slots=tuple(doc.vector(("heap", "slots", i), 3) for i in range(len(slots))),
        grab_positions=doc.integer(("heap", "grab_positions"), 1, False, 2, MAX_POSITIONS),
        standoff_m=doc.number(
            ("heap", "standoff_m"), 0.0, False, 0.8, exclusive=True, maximum=MAX_STANDOFF_M
        ),
    )


def _blocks(doc):
    names = doc.get(("blocks",))
    if not isinstance(names, list) or not names:
        raise doc.error(("blocks",), "must be a non-empty list of block names")
    for i, name in enumerate(names):
        if not isinstance(name, str) or not name[:1].islower() or not name.isidentifier():
            raise doc.error(("blocks", i), f"must be a lower-case name, got {name!r}")
        if names.index(name) != i:
            raise doc.error(("blocks", i), f"block {name!r} is named twice")
    return tuple(names)


def _rectangle(pose, size_x, size_y):
    """Corners of a size_x * size_y rectangle centred at pose (x, y, yaw)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    half = [(-size_x / 2, -size_y / 2), (size_x / 2, -size_y / 2)]
    half += [(size_x / 2, size_y / 2), (-size_x / 2, size_y / 2)]
    return [(x + c * u - s * v, y + s * u + c * v) for u, v in half]


def _overlap(a, b):
    """Separating-axis test of two convex polygons (touching edges do not overlap)."""
    for polygon in (a, b):
        for i in range(len(polygon)):
            (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % len(polygon)]
            axis = (y1 - y2, x2 - x1)
            pa = [axis[0] * x + axis[1] * y for x, y in a]
            pb = [axis[0] * x + axis[1] * y for x, y in b]
            if max(pa) <= min(pb) + 1e-9 or max(pb) <= min(pa) + 1e-9:
                return False
    return True


def _inside(points, area, pose_in_area):
    """Are ``points`` (in the frame at ``pose_in_area``) inside the area's rectangle?"""
    frame = transform(pose_in_area[0], pose_in_area[1], 0.0, pose_in_area[2])
    for x, y in points:
        u, v = (frame @ [x, y, 0.0, 1.0])[:2]
        if not (-1e-9 <= u <= area.size_m[0] + 1e-9 and -1e-9 <= v <= area.size_m[1] + 1e-9):
            return False
    return True


def _check_frame_names(doc, world):
    """Areas, tower and heap become tf frames under the fixed frame: one name each."""
    owners = {world.frame: ("frame",)}
    named = [(area, ("areas", area)) for area in world.areas]
    named += [(world.tower.name, ("tower", "name")), (world.heap.name, ("heap", "name"))]
    for name, path in named:
        if name in owners:
            first = ".".join(str(p) for p in owners[name])
            raise doc.error(path, f"frame name {name!r} is already used by {first}")
        owners[name] = path


def _validate(doc, world):
    width, length, _ = world.block_size_m
    tower, heap = world.tower, world.heap
    _check_frame_names(doc, world)
    footprint = _rectangle((0.0, 0.0, 0.0), length, length)
    area_x, area_y = world.areas[tower.area].size_m
    if not _inside(footprint, world.areas[tower.area], tower.pose):
        raise doc.error(
            ("tower", "pose"),
            f"the tower ({length:g} m square) does not fit in area {tower.area!r} "
            f"(size {area_x:g} x {area_y:g} m)",
        )
    if tower.blocks_per_level * width > length + 1e-9:
        raise doc.error(
            ("tower", "blocks_per_level"),
            f"{tower.blocks_per_level} blocks of width {width:g} m do not fit side by side "
            f"under a block of length {length:g} m",
        )
    if tower.pole is not None:
        hole_m = length - 2 * width
        if tower.blocks_per_level != 2 or tower.pole.radius_m * 2 >= hole_m:
            raise doc.error(
                ("tower", "pole", "radius_m"),
                f"a pole of radius {tower.pole.radius_m:g} m needs a hollow tower of 2 blocks "
                f"per level with a hole wider than its diameter (hole {hole_m:g} m)",
            )
    if len(heap.slots) < len(world.blocks):
        raise doc.error(
            ("heap", "slots"),
            f"{len(world.blocks)} blocks need {len(world.blocks)} heap slots, "
            f"only {len(heap.slots)} are given",
        )
    rectangles = [_rectangle(slot, width, length) for slot in heap.slots]
    for i, rectangle in enumerate(rectangles):
        if not _inside(rectangle, world.areas[heap.area], heap.pose):
            raise doc.error(
                ("heap", "slots", i), f"heap slot {i + 1} lies outside area {heap.area!r}"
            )
        for j in range(i):
            if _overlap(rectangle, rectangles[j]):
                raise doc.error(
                    ("heap", "slots", i), f"heap slot {i + 1} overlaps heap slot {j + 1}"
                )


def load_world_text(text, source="<string>"):
    doc = _WorldDocument(text, source)
    doc.check_keys((), TOP_KEYS)
    areas = _areas(doc)
    if doc.get(("gripper",), required=False) is not None:
        doc.check_keys(("gripper",), {"grasp_height_offset_m"})
    world = World(
        frame=doc.name(("frame",), default="world"),
        block_size_m=doc.vector(("block_size_m",), 3, True, False, (0.10, 0.60, 0.10)),
        blocks=_blocks(doc),
        areas=areas,
        tower=_tower(doc, areas),
        heap=_heap(doc, areas),
        grasp_height_offset_m=doc.number(
            ("gripper", "grasp_height_offset_m"), -1.0, False, 0.0, maximum=1.0
        ),
    )
    _validate(doc, world)
    return world


def load_world(path):
    """Load and validate a world file; raises :class:`WorldFileError` naming the key."""
    return load_world_text(read_text(path, WorldFileError), path)
