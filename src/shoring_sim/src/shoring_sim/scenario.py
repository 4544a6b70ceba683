"""Scenario files: the map, the world description, the robot's start and what the world holds.

Schema (``scenarios/test_willow.yaml`` is a complete example)::

    map: ../maps/willow-full.yaml      # map_server YAML (+ image), relative to this file
    world: test_willow_world.yaml      # shoring_grounding world YAML; its frame must be map
    robot_start: {x: 10.0, y: 10.0, yaw: 0.0}      # map frame, m and rad
    obstacles:                                     # boxes standing on the floor
      - {name: crate, x: 3.0, y: 4.0, yaw: 0.0, size_m: [0.4, 0.4, 0.5]}
    initial_state:                     # optional; default: every block on its heap slot
      heap: [a, b, c, d]               # blocks on the heap, slot i = i-th entry ...
      heap_slots: [1, 2, 3, 4]         # ... unless heap_slots says (1-based, same length)
      tower:                           # blocks already standing in the tower
        - {block: a, level: 1, direction: 1, slot: 1}
    faults:                            # optional; each fires once
      - {type: block_slip, block: c, after_grasp_s: 2.0}
      - {type: obstacle_appears, trigger_topic: /planner/plan, name: box,
         x: 1.0, y: 2.0, yaw: 0.0, size_m: [0.4, 0.4, 0.5]}
      - {type: arm_goal_fails, goal_index: 3}

Paths are relative to the scenario file, absolute, or ``package://pkg/path``. Every error is a
:class:`ScenarioError` naming the file, the line and the key.
"""

import math
import os
from dataclasses import dataclass, field

from shoring_common.yamldoc import YamlDocument, YamlFileError, read_text

from shoring_grounding.grounding import GroundingError, direction_id
from shoring_grounding.world import WorldFileError, load_world

from .occupancy import MapFileError, load_map

TOP_KEYS = {"map", "world", "robot_start", "obstacles", "initial_state", "faults"}
OBSTACLE_KEYS = {"name", "x", "y", "yaw", "size_m"}
FAULT_KEYS = {
    "block_slip": {"type", "block", "after_grasp_s"},
    "obstacle_appears": {"type", "trigger_topic"} | OBSTACLE_KEYS,
    "arm_goal_fails": {"type", "goal_index"},
}


class ScenarioError(YamlFileError):
    """A scenario file is malformed; ``str()`` reads ``FILE:LINE: key 'K': what is wrong``."""


@dataclass(frozen=True)
class Obstacle:
    name: str
    x_m: float
    y_m: float
    yaw_rad: float
    size_m: tuple[float, float, float]


@dataclass(frozen=True)
class TowerBlock:
    block: str
    level: int
    direction: int  # 1 east, 2 north
    slot: int


@dataclass(frozen=True)
class Fault:
    type: str
    block: str | None = None
    after_grasp_s: float = 0.0
    trigger_topic: str | None = None
    obstacle: Obstacle | None = None
    goal_index: int = 0


@dataclass
class Scenario:
    source: str
    map_path: str
    world_path: str
    world: object  # shoring_grounding.world.World
    grid: object  # occupancy.OccupancyMap
    robot_start: tuple[float, float, float]
    obstacles: list[Obstacle] = field(default_factory=list)
    heap: dict[str, int] = field(default_factory=dict)  # block -> heap slot (1-based)
    tower: list[TowerBlock] = field(default_factory=list)
    faults: list[Fault] = field(default_factory=list)


def resolve_path(text, base_dir, find_package=None):
    """A path of a scenario: absolute, relative to ``base_dir``, or ``package://pkg/rest``."""
    if text.startswith("package://"):
        package, _, rest = text[len("package://") :].partition("/")
        if find_package is None:
            find_package = _find_package
        return os.path.join(find_package(package), rest)
    return text if os.path.isabs(text) else os.path.normpath(os.path.join(base_dir, text))


def _find_package(name):
    import rospkg  # plain Python (no master, no node); only needed for package:// paths

    try:
        return rospkg.RosPack().get_path(name)
    except rospkg.ResourceNotFound:
        raise FileNotFoundError(f"package {name!r} is not on ROS_PACKAGE_PATH") from None


class _Doc(YamlDocument):
    def __init__(self, text, source):
        super().__init__(text, source, ScenarioError)

    def finite(self, path, minimum=None, exclusive=False):
        value = self.number(path, minimum=minimum, exclusive=exclusive)
        if not math.isfinite(value):
            raise self.error(path, f"must be finite, got {value!r}")
        return value

    def text(self, path):
        value = self.get(path)
        if not isinstance(value, str) or not value:
            raise self.error(path, f"must be a non-empty string, got {value!r}")
        return value

    def items(self, path):
        value = self.get(path, required=False, default=[])
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.error(path, "must be a list")
        return value


def _file(doc, key, base_dir, find_package):
    text = doc.text((key,))
    try:
        path = resolve_path(text, base_dir, find_package)
    except FileNotFoundError as error:
        raise doc.error((key,), str(error)) from None
    if not os.path.isfile(path):
        raise doc.error((key,), f"no such file: {path}")
    return path


def _obstacle(doc, path):
    fault_keys = {"type", "trigger_topic"} if path[0] == "faults" else set()
    doc.check_keys(path, OBSTACLE_KEYS | fault_keys)
    size = doc.get(path + ("size_m",))
    if not isinstance(size, list) or len(size) != 3:
        raise doc.error(path + ("size_m",), f"must be a list of 3 numbers, got {size!r}")
    sizes = tuple(doc.finite(path + ("size_m", i), minimum=0.0, exclusive=True) for i in range(3))
    return Obstacle(
        name=doc.text(path + ("name",)),
        x_m=doc.finite(path + ("x",)),
        y_m=doc.finite(path + ("y",)),
        yaw_rad=doc.finite(path + ("yaw",)) if doc.get(path + ("yaw",), False) is not None else 0.0,
        size_m=sizes,
    )


def _block_name(doc, path, world):
    name = doc.get(path)
    if not isinstance(name, str) or name not in world.blocks:
        raise doc.error(path, f"unknown block {name!r} (the world has {', '.join(world.blocks)})")
    return name


def _initial_state(doc, world):
    if doc.get(("initial_state",), required=False) is None:
        return {b: world.heap_slot_of(b) + 1 for b in world.blocks}, []
    doc.check_keys(("initial_state",), {"heap", "heap_slots", "tower"})
    placed = set()
    heap_names = []
    for i, _ in enumerate(doc.items(("initial_state", "heap"))):
        name = _block_name(doc, ("initial_state", "heap", i), world)
        if name in placed:
            raise doc.error(("initial_state", "heap", i), f"block {name!r} is named twice")
        placed.add(name)
        heap_names.append(name)
    slots_given = doc.get(("initial_state", "heap_slots"), required=False)
    count = len(world.heap.slots)
    if slots_given is None:
        if len(heap_names) > count:
            raise doc.error(
                ("initial_state", "heap"), f"{len(heap_names)} blocks for {count} heap slots"
            )
        slots = list(range(1, len(heap_names) + 1))
    else:
        items = doc.items(("initial_state", "heap_slots"))
        if len(items) != len(heap_names):
            raise doc.error(
                ("initial_state", "heap_slots"),
                f"has {len(items)} slots for {len(heap_names)} heap blocks",
            )
        slots = []
        for i in range(len(items)):
            path = ("initial_state", "heap_slots", i)
            slot = doc.integer(path, 1)
            if slot > count:
                raise doc.error(path, f"heap slot {slot} does not exist (the heap has {count})")
            if slot in slots:
                raise doc.error(path, f"heap slot {slot} is used twice")
            slots.append(slot)
    tower, taken = [], set()
    for i, _ in enumerate(doc.items(("initial_state", "tower"))):
        path = ("initial_state", "tower", i)
        doc.check_keys(path, {"block", "level", "direction", "slot"})
        name = _block_name(doc, path + ("block",), world)
        if name in placed:
            raise doc.error(path + ("block",), f"block {name!r} is placed twice")
        placed.add(name)
        level = doc.integer(path + ("level",), 1)
        if level > world.tower.max_levels:
            raise doc.error(
                path + ("level",), f"level {level} above the tower's {world.tower.max_levels}"
            )
        try:
            direction = direction_id(doc.get(path + ("direction",)))
        except GroundingError as error:
            raise doc.error(path + ("direction",), str(error)) from None
        slot = doc.integer(path + ("slot",), 1)
        if slot > world.tower.blocks_per_level:
            raise doc.error(
                path + ("slot",),
                f"slot {slot} does not exist (a level has {world.tower.blocks_per_level})",
            )
        if (level, slot) in taken:
            raise doc.error(path, f"level {level} slot {slot} holds two blocks")
        taken.add((level, slot))
        tower.append(TowerBlock(name, level, direction, slot))
    return dict(zip(heap_names, slots)), tower


def _faults(doc, world):
    faults = []
    for i, item in enumerate(doc.items(("faults",))):
        path = ("faults", i)
        if not isinstance(item, dict):
            raise doc.error(path, "must be a mapping")
        kind = doc.get(path + ("type",))
        if kind not in FAULT_KEYS:
            raise doc.error(
                path + ("type",), f"unknown fault {kind!r} (known: {', '.join(sorted(FAULT_KEYS))})"
            )
        doc.check_keys(path, FAULT_KEYS[kind])
        if kind == "block_slip":
            faults.append(
                Fault(
                    kind,
                    block=_block_name(doc, path + ("block",), world),
                    after_grasp_s=doc.finite(path + ("after_grasp_s",), minimum=0.0),
                )
            )
        elif kind == "obstacle_appears":
            topic = doc.text(path + ("trigger_topic",))
            faults.append(Fault(kind, trigger_topic=topic, obstacle=_obstacle(doc, path)))
        else:
            faults.append(Fault(kind, goal_index=doc.integer(path + ("goal_index",), 1)))
    return faults


def load_scenario_text(text, source="<string>", find_package=None):
    """A :class:`Scenario` from YAML text; relative paths are relative to ``source``'s folder."""
    doc = _Doc(text, source)
    doc.check_keys((), TOP_KEYS)
    base_dir = os.path.dirname(os.path.abspath(source)) if source != "<string>" else os.getcwd()
    map_path = _file(doc, "map", base_dir, find_package)
    try:
        grid = load_map(map_path)
    except MapFileError as error:
        raise doc.error(("map",), str(error)) from None
    world_path = _file(doc, "world", base_dir, find_package)
    try:
        world = load_world(world_path)
    except WorldFileError as error:
        raise doc.error(("world",), str(error)) from None
    if world.frame != "map":
        raise doc.error(("world",), f"the world's frame must be map, it is {world.frame!r}")
    doc.check_keys(("robot_start",), {"x", "y", "yaw"})
    start = tuple(doc.finite(("robot_start", k)) for k in ("x", "y", "yaw"))
    obstacles, names = [], set()
    for i, _ in enumerate(doc.items(("obstacles",))):
        obstacle = _obstacle(doc, ("obstacles", i))
        if obstacle.name in names or obstacle.name in world.blocks:
            raise doc.error(("obstacles", i, "name"), f"name {obstacle.name!r} is used twice")
        names.add(obstacle.name)
        obstacles.append(obstacle)
    heap, tower = _initial_state(doc, world)
    faults = _faults(doc, world)
    for fault in faults:
        if fault.obstacle and (fault.obstacle.name in names or fault.obstacle.name in world.blocks):
            raise doc.error(("faults",), f"obstacle name {fault.obstacle.name!r} is used twice")
    return Scenario(
        source=source,
        map_path=map_path,
        world_path=world_path,
        world=world,
        grid=grid,
        robot_start=start,
        obstacles=obstacles,
        heap=heap,
        tower=tower,
        faults=faults,
    )


def load_scenario(path, find_package=None):
    """A :class:`Scenario` from a file; raises :class:`ScenarioError` naming file and key."""
    return load_scenario_text(read_text(path, ScenarioError), path, find_package)
