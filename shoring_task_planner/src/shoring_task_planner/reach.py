"""The arm-reach verifier: the planner's geometric checks answered from a reachability table.

A reachability table (written by ``rosrun shoring_arm reach_table``, format below) says for
every tower position, level, direction and slot whether the LWA4P can place a block there,
and for every heap grab position whether it can pick a block, with the arm planner's
reason when it cannot (``no_ik_solution``, ``approach_blocked``, ...). The verifier answers
``putFirst``/``putParallel`` and ``grabFromHeap`` from it; ``moveTo`` and ``finishLevel``
are feasible. Before any search, :meth:`ReachVerifier.impossibility` proves a tower
impossible when some level cannot be placed from any tower position the problem has.

Table format (YAML)::

    format: shoring_reach_table 1
    made_by: reach_table --levels 12 ...      # optional, free text
    geometry:                                 # what the table was computed for
      levels: 12                              # levels 1..12 are in every row
      blocks_per_level: 2
      tower_positions: 4
      grab_positions: 2
      block_size_m: [0.10, 0.60, 0.10]        # width, length, height
      tower_standoff_m: 0.9                   # tower centre to a tower position
      heap_standoff_m: 0.8                    # heap block to a grab position
      heap_spacing_m: 0.8                     # between neighbouring heap blocks
      arm_mount_m: [0.30, 0.0, 0.36]          # arm_base_link in base_link (the URDF's)
      tower_robot_poses: [[x, y, yaw], ...]   # tower position n in the tower frame
      heap_robot_poses: [[x, y, yaw], ...]    # grab position i in the heap block's frame
      place_start_rad: [6 joints]             # where a place starts (the block held)
      pick_start_rad: [6 joints]
      planner: RRTConnect
      timeout_s: 1.0
    places:   # one row per tower position, direction, slot and state of the level's other slots
      - {position: 1, direction: 1, slot: 1, others: empty, reasons: [ok, ok, ..., no_ik_solution]}
    picks:
      - {grab_position: 1, reason: ok}

``others: empty`` is the place of ``putFirst`` (no other block on the level), ``filled`` that
of ``putParallel`` (every other slot of the level holds a block: for three blocks per level
the second block is judged with both neighbours present, which can only reject more).
``reasons[l - 1]`` is level l; the levels below are complete, their directions alternating.
Every row must be present once; every number is checked (finite, in range), and an error
names the file, line and key.
"""

import math
import time
from dataclasses import dataclass, replace

from shoring_common.terms import format_term
from shoring_common.yamldoc import YamlDocument, YamlFileError, read_text

from .search.common import SearchResult, Verdict

FORMAT = "shoring_reach_table 1"
OK = "ok"
# The arm planner's failures (shoring_arm's failureName), by how far planning got before it
# failed: of the reasons at a level, the last one tells most about why it cannot be placed.
FAILURES = (
    "invalid_input",
    "start_in_collision",
    "no_ik_solution",
    "goal_in_collision",
    "approach_blocked",
    "retreat_blocked",
    "planning_timed_out",
)
REASONS = (OK,) + FAILURES
OTHERS = ("empty", "filled")

MAX_LEVELS = 200
MAX_PER_LEVEL = 16
MAX_POSITIONS = 64
MAX_LENGTH_M = 10.0  # no robot position, block or mount of this robot is 10 m away
MAX_JOINT_RAD = 2 * math.pi
MAX_TIMEOUT_S = 600.0
MATCH_TOLERANCE = 1e-6  # geometry compared with an expected one (numbers written with %.6g)

TOP_KEYS = {"format", "made_by", "geometry", "places", "picks"}
GEOMETRY_KEYS = {
    "levels",
    "blocks_per_level",
    "tower_positions",
    "grab_positions",
    "block_size_m",
    "tower_standoff_m",
    "heap_standoff_m",
    "heap_spacing_m",
    "arm_mount_m",
    "tower_robot_poses",
    "heap_robot_poses",
    "place_start_rad",
    "pick_start_rad",
    "planner",
    "timeout_s",
}
PLACE_KEYS = {"position", "direction", "slot", "others", "reasons"}
PICK_KEYS = {"grab_position", "reason"}


class ReachTableError(YamlFileError):
    """A reachability table that is malformed or made for other geometry; names file and key."""


@dataclass(frozen=True)
class ReachTable:
    """A validated reachability table. ``places[(position, direction, slot, others)]`` is the
    tuple of reasons by level (index 0: level 1), ``picks[grab_position]`` a reason."""

    source: str
    geometry: dict
    places: dict
    picks: dict
    lines: dict  # key path -> line, for errors about the table found later

    @property
    def levels(self):
        return self.geometry["levels"]

    def error(self, path, message):
        line = self.lines.get(tuple(path))
        return ReachTableError(self.source, message, ".".join(str(p) for p in path), line)

    def place_reason(self, position, level, direction, slot, others):
        """The reason for a place, or None for a level or position the table does not have."""
        row = self.places.get((position, direction, slot, others))
        if row is None or not 1 <= level <= len(row):
            return None
        return row[level - 1]


class _Document(YamlDocument):
    def __init__(self, text, source):
        super().__init__(text, source, ReachTableError)

    def choice(self, path, choices):
        value = self.get(path)
        if value not in choices:
            raise self.error(path, f"must be one of {', '.join(choices)}, got {value!r}")
        return value

    def numbers(self, path, length, limit, positive=False):
        """A list of ``length`` finite numbers, each at most ``limit`` in magnitude."""
        value = self.get(path)
        if not isinstance(value, list) or len(value) != length:
            raise self.error(path, f"must be a list of {length} numbers, got {value!r}")
        low = 0.0 if positive else -limit
        return [
            self.number(tuple(path) + (i,), low, exclusive=positive, maximum=limit)
            for i in range(length)
        ]

    def poses(self, path, count):
        value = self.get(path)
        if not isinstance(value, list) or len(value) != count:
            raise self.error(path, f"must be a list of {count} poses [x, y, yaw], got {value!r}")
        return [
            [
                *self.numbers(tuple(path) + (i,), 3, MAX_LENGTH_M)[:2],
                self.number(tuple(path) + (i, 2), -MAX_JOINT_RAD, maximum=MAX_JOINT_RAD),
            ]
            for i in range(count)
        ]


def _geometry(doc):
    path = ("geometry",)
    doc.check_keys(path, GEOMETRY_KEYS)
    for key in sorted(GEOMETRY_KEYS):
        doc.get(path + (key,))  # every key is required: a missing one is named
    g = {
        "levels": doc.integer(path + ("levels",), 1, maximum=MAX_LEVELS),
        "blocks_per_level": doc.integer(path + ("blocks_per_level",), 1, maximum=MAX_PER_LEVEL),
        "tower_positions": doc.integer(path + ("tower_positions",), 1, maximum=MAX_POSITIONS),
        "grab_positions": doc.integer(path + ("grab_positions",), 1, maximum=MAX_POSITIONS),
        "block_size_m": doc.numbers(path + ("block_size_m",), 3, MAX_LENGTH_M, positive=True),
        "arm_mount_m": doc.numbers(path + ("arm_mount_m",), 3, MAX_LENGTH_M),
        "place_start_rad": doc.numbers(path + ("place_start_rad",), 6, MAX_JOINT_RAD),
        "pick_start_rad": doc.numbers(path + ("pick_start_rad",), 6, MAX_JOINT_RAD),
        "timeout_s": doc.number(path + ("timeout_s",), 0.0, exclusive=True, maximum=MAX_TIMEOUT_S),
    }
    for key in ("tower_standoff_m", "heap_standoff_m", "heap_spacing_m"):
        g[key] = doc.number(path + (key,), 0.0, exclusive=True, maximum=MAX_LENGTH_M)
    g["tower_robot_poses"] = doc.poses(path + ("tower_robot_poses",), g["tower_positions"])
    g["heap_robot_poses"] = doc.poses(path + ("heap_robot_poses",), g["grab_positions"])
    planner = doc.get(path + ("planner",))
    if not isinstance(planner, str) or not planner:
        raise doc.error(path + ("planner",), f"must be a planner name, got {planner!r}")
    g["planner"] = planner
    return g


def _rows(doc, key, keys):
    rows = doc.get((key,))
    if not isinstance(rows, list) or not rows:
        raise doc.error((key,), "must be a non-empty list of rows")
    for i in range(len(rows)):
        doc.check_keys((key, i), keys)
        for field in sorted(keys):
            doc.get((key, i, field))
    return range(len(rows))


def _places(doc, g):
    places, first_seen = {}, {}
    for i in _rows(doc, "places", PLACE_KEYS):
        row = ("places", i)
        key = (
            doc.integer(row + ("position",), 1, maximum=g["tower_positions"]),
            doc.integer(row + ("direction",), 1, maximum=2),
            doc.integer(row + ("slot",), 1, maximum=g["blocks_per_level"]),
            doc.choice(row + ("others",), OTHERS),
        )
        if key in places:
            raise doc.error(
                row, f"{_describe(key)} is listed twice (first in places.{first_seen[key]})"
            )
        reasons = doc.get(row + ("reasons",))
        if not isinstance(reasons, list) or len(reasons) != g["levels"]:
            raise doc.error(
                row + ("reasons",),
                f"must list one reason for each of the {g['levels']} levels, got {reasons!r}",
            )
        places[key] = tuple(
            doc.choice(row + ("reasons", level), REASONS) for level in range(len(reasons))
        )
        first_seen[key] = i
    for key in _all_place_keys(g):
        if key not in places:
            raise doc.error(("places",), f"has no row for {_describe(key)}")
    return places


def _picks(doc, g):
    picks = {}
    for i in _rows(doc, "picks", PICK_KEYS):
        row = ("picks", i)
        grab = doc.integer(row + ("grab_position",), 1, maximum=g["grab_positions"])
        if grab in picks:
            raise doc.error(row, f"grab position {grab} is listed twice")
        picks[grab] = doc.choice(row + ("reason",), REASONS)
    for grab in range(1, g["grab_positions"] + 1):
        if grab not in picks:
            raise doc.error(("picks",), f"has no row for grab position {grab}")
    return picks


def _all_place_keys(g):
    return [
        (position, direction, slot, others)
        for position in range(1, g["tower_positions"] + 1)
        for direction in (1, 2)
        for slot in range(1, g["blocks_per_level"] + 1)
        for others in OTHERS
    ]


def _describe(key):
    position, direction, slot, others = key
    return f"position {position} direction {direction} slot {slot} others {others}"


def load_reach_table_text(text, source="<string>", expected_geometry=None):
    """The table in ``text``; ReachTableError naming the line and key of the first problem.

    ``expected_geometry`` (a mapping of geometry keys to values) refuses a table computed for
    other geometry: numbers must agree within 1e-6, texts exactly.
    """
    doc = _Document(text, source)
    doc.check_keys((), TOP_KEYS)
    if doc.get(("format",)) != FORMAT:
        raise doc.error(("format",), f"must be {FORMAT!r}, got {doc.get(('format',))!r}")
    made_by = doc.get(("made_by",), required=False, default="")
    if not isinstance(made_by, str):
        raise doc.error(("made_by",), f"must be text, got {made_by!r}")
    geometry = _geometry(doc)
    table = ReachTable(source, geometry, _places(doc, geometry), _picks(doc, geometry), doc.lines)
    if expected_geometry:
        check_geometry(table, expected_geometry)
    return table


def load_reach_table(path, expected_geometry=None):
    return load_reach_table_text(read_text(path, ReachTableError), path, expected_geometry)


def check_geometry(table, expected):
    """ReachTableError naming the first geometry key whose value differs from ``expected``."""
    for key, want in expected.items():
        if key not in GEOMETRY_KEYS:
            raise ValueError(f"unknown geometry key {key!r}")
        have = table.geometry[key]
        if not _same(have, want):
            raise table.error(
                ("geometry", key),
                f"the table was computed for {have!r}, but the geometry here is {want!r}: "
                "make the table again (rosrun shoring_arm reach_table)",
            )


def _same(a, b):
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return abs(float(a) - float(b)) <= MATCH_TOLERANCE


def check_table_for_problem(table, problem):
    """ReachTableError naming the geometry key when ``table`` was made for another tower."""
    spec = problem.parameters.get("tower")
    if spec is None:
        raise ValueError(
            f"the reach verifier judges shoring problems; {problem.name} is not one (no tower)"
        )
    for key, have, what in (
        ("blocks_per_level", spec.blocks_per_level, "blocks per level"),
        ("tower_positions", spec.robot_positions, "tower positions"),
        ("grab_positions", spec.grab_positions, "grab positions"),
    ):
        if table.geometry[key] != have:
            raise table.error(
                ("geometry", key),
                f"the table is for {table.geometry[key]} {what}, problem {problem.name} has {have}",
            )
    if table.levels < spec.height:
        raise table.error(
            ("geometry", "levels"),
            f"the table covers levels 1-{table.levels}, problem {problem.name} builds "
            f"{spec.height} levels",
        )


@dataclass(frozen=True)
class Impossible:
    """Why a problem has no plan, found without searching."""

    message: str
    level: int | None  # the first level that cannot be placed; None: no block can be picked
    reason: str  # the arm planner's reason

    seconds: float = 0.0  # how long finding it took

    def as_dict(self):
        return {"level": self.level, "reason": self.reason, "message": self.message}

    def as_result(self, search, options, length_bound):
        """The answer as a search's result: status ``impossible``, nothing searched."""
        return SearchResult(
            status="impossible",
            plan=(),
            planning_steps=0,
            geometric_checks=0,
            seconds=self.seconds,
            length_bound=length_bound,
            search=search,
            options=options,
            message=self.message,
            extra={"impossible": self.as_dict()},
        )


def tower_positions_of(problem):
    """The tower positions the robot can stand at: possiblePos(tower,n,N) and its start."""
    found = set()
    for atom in problem.init:
        if atom[0] in ("possiblePos", "position") and atom[1] == "tower":
            if isinstance(atom[3], int):
                found.add(atom[3])
    return sorted(found)


def grab_positions_of(problem):
    """block -> the heap grab positions the robot can stand at to pick it."""
    found = {}
    for atom in problem.init:
        if atom[0] in ("possiblePos", "position") and atom[1] == "heap":
            if isinstance(atom[3], int):
                found.setdefault(atom[2], set()).add(atom[3])
    return found


def _furthest(reasons):
    """Of failure reasons, the one where the arm planner got furthest (the arm planner's
    reasons rank above others, such as another verifier's)."""
    return max(reasons, key=lambda r: FAILURES.index(r) if r in FAILURES else -1)


def find_impossibility(problem, place_reason, pick_reason):
    """An :class:`Impossible` when no plan can exist under these verdicts, else None.

    ``place_reason(position, level, direction, slot, others)`` and ``pick_reason(grab)`` give
    a verdict's reason (``ok`` or a failure). Exact for verifiers that judge puts and picks by
    these keys alone, as the search sees them: the robot may stand at any tower position of
    the problem; a level is built when one slot can be placed first (``empty``) and every
    other slot after it (``filled``); directions alternate from level to level (putFirst);
    the tower needs height * k blocks that can be picked from some grab position. A problem
    whose initial state has a block off the heap (a tower begun) is left to the search.
    """
    started = time.perf_counter()
    found = _impossibility(problem, place_reason, pick_reason)
    return found and replace(found, seconds=time.perf_counter() - started)


def _impossibility(problem, place_reason, pick_reason):
    spec = problem.parameters["tower"]
    k = spec.blocks_per_level
    if any(atom[0] == "block" and atom[2] != "heap" for atom in problem.init):
        return None  # a tower begun already: the search judges it
    grabs = grab_positions_of(problem)
    blocks = [atom[1] for atom in problem.init if atom[0] == "block"]
    pick_failures = []
    pickable = 0
    for block in blocks:
        reasons = [pick_reason(i) for i in sorted(grabs.get(block, ()))]
        if OK in reasons:
            pickable += 1
        else:
            pick_failures += reasons or ["no_grab_position"]
    needed = spec.height * k
    if pickable < needed:
        reason = _furthest(pick_failures)
        return Impossible(
            f"impossible: {pickable} of the {len(blocks)} blocks on the heap can be picked "
            f"from a grab position, the tower needs {needed} ({reason})",
            None,
            reason,
        )
    positions = tower_positions_of(problem)

    def level_failure(level, direction):
        """None if ``level`` can be built in ``direction``, else the reasons it cannot."""
        failures = []
        for first in range(1, k + 1):
            blocked = []
            for slot in range(1, k + 1):
                others = "empty" if slot == first else "filled"
                reasons = [place_reason(p, level, direction, slot, others) for p in positions]
                if OK not in reasons:
                    blocked += reasons or ["no_tower_position"]
            if not blocked:
                return None
            failures += blocked
        return failures

    first_failure = {}  # direction of level 1 -> (level, reasons) of the first level that fails
    for start in (1, 2):
        for level in range(1, spec.height + 1):
            direction = start if level % 2 else 3 - start
            failures = level_failure(level, direction)
            if failures is not None:
                first_failure[start] = (level, direction, failures)
                break
        else:
            return None
    level = max(level for level, _, _ in first_failure.values())
    failing = [f for f in first_failure.values() if f[0] == level]
    reason = _furthest([r for _, _, reasons in failing for r in reasons])
    where = "from any tower position"
    if len(failing) == 1 and level_failure(level, 3 - failing[0][1]) is None:
        where += f" in direction {failing[0][1]}, the only direction left after level {level - 1}"
    return Impossible(
        f"impossible: level {level} cannot be placed {where} ({reason})", level, reason
    )


def _put(action):
    """(level, direction, slot, others) of a put, or None."""
    if action[0] == "putFirst":  # putFirst(A,LEVEL,POS,DIR)
        return action[2], action[4], action[3], "empty"
    if action[0] == "putParallel":  # putParallel(A,B,LEVEL,POS,DIR)
        return action[3], action[5], action[4], "filled"
    return None


def _robot(state, area):
    return next((r for r in state.of("position") if r[1] == area), None)


class ReachVerifier:
    """The shoring domain's geometric checks answered from a :class:`ReachTable`.

    A put is judged by the robot's tower position, the level, direction and slot, and whether
    the level's other slots are filled; a grab by the robot's grab position; every other
    action is feasible. Verdicts never depend on a block's name (``symmetric``); the grounded
    query is ``query_key``. Keeps no state: thread- and fork-safe.
    """

    symmetric = True

    def __init__(self, table, problem):
        check_table_for_problem(table, problem)
        self.table = table

    def query_key(self, state, action):
        put = _put(action)
        if put is not None:
            robot = _robot(state, "tower")
            return ("place", robot[3] if robot else None) + put
        if action[0] == "grabFromHeap":
            robot = _robot(state, "heap")
            return ("pick", robot[3] if robot else None)
        return ("feasible",)

    def place_reason(self, position, level, direction, slot, others):
        reason = self.table.place_reason(position, level, direction, slot, others)
        return "not_in_table" if reason is None else reason

    def pick_reason(self, grab):
        return self.table.picks.get(grab, "not_in_table")

    def __call__(self, state, action):
        put = _put(action)
        if put is not None:
            robot = _robot(state, "tower")
            if robot is None or not isinstance(robot[3], int):
                return Verdict(False, "the robot is not at the tower")
            reason = self.place_reason(robot[3], *put)
            what = f"level {put[0]} direction {put[1]} slot {put[2]}"
        elif action[0] == "grabFromHeap":
            robot = _robot(state, "heap")
            if robot is None or not isinstance(robot[3], int):
                return Verdict(False, "the robot is not at the heap")
            reason = self.pick_reason(robot[3])
            what = f"block {action[1]}"
        else:
            return Verdict(True)
        if reason == OK:
            return Verdict(True)
        return Verdict(False, f"from {format_term(robot)} the arm cannot reach {what}: {reason}")

    def impossibility(self, problem):
        return find_impossibility(problem, self.place_reason, self.pick_reason)
