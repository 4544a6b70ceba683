"""Running a task plan and watching it (thesis 5.1, steps 5-9): the executor's core, ROS-free.

- :func:`expected_states`: the state the plan expects after each of its actions, replayed with
  the planner's own matcher (so the atom order is the search's, and the rest of a plan stays
  applicable to the state it expects).
- :func:`observe_state`: measured poses (blocks, robot, gripper) -> the abstract state, with the
  grounding's inverse mapping (:meth:`Grounding.locate_block`, :meth:`Grounding.locate_robot`).
  A block the grounding cannot name (on the floor somewhere, on another block's heap slot, in
  a tower level that cannot exist) is *lost*: it is left out of the state.
- :func:`differences`: the physical atoms (robot position, blocks, tower directions) that
  differ between the expected and the observed state.
- :func:`replan_length_bound`: the literal length bound Max for a plan from a given state.
- :func:`rejected_actions`: which failed actions a replan must leave out.
- :class:`MissionRunner`: the plan runner as a state machine whose transitions are data
  (:data:`TRANSITIONS`); the node executes its commands and feeds the results back.
"""

import math
from dataclasses import dataclass, field, replace

import numpy as np
from shoring_common.terms import format_term

from shoring_task_planner.search import CompiledProblem
from shoring_task_planner.strips import State, apply_effects

from .grounding import HERE
from .transforms import transform

__all__ = ["HERE"]  # re-exported: observed states use it


class ExecutionError(ValueError):
    """A plan that does not apply to its state, or an observation that cannot be used."""


# -- the states a plan expects --------------------------------------------------------------


def apply_action(compiled, table, action):
    """The per-predicate table after ``action``; ExecutionError if it is not applicable."""
    for name, match in compiled.matchers:
        if name != action[0]:
            continue
        for candidate, deletes, adds in match(table):
            if candidate == action:
                return apply_effects(table, deletes, adds)
    raise ExecutionError(f"{format_term(action)} is not applicable in the state it expects")


def expected_states(problem, init_atoms, plan):
    """Atoms after each action of ``plan`` applied from ``init_atoms`` (one tuple per action)."""
    compiled = CompiledProblem(replace(problem, init=tuple(init_atoms)))
    table = compiled.initial
    states = []
    for action in plan:
        table = apply_action(compiled, table, tuple(action))
        states.append(State(compiled.domain, table).atoms())
    return states


def goal_holds(problem, atoms):
    present = set(atoms)
    return all(g in present for g in problem.goal) and not any(
        g in present for g in problem.goal_negative
    )


# -- observation -> abstract state ------------------------------------------------------------


@dataclass(frozen=True)
class Tolerances:
    """How far a measured pose may be from a grounded one and still count as it."""

    robot_m: float = 0.25
    robot_rad: float = 0.35
    block_m: float = 0.05
    block_rad: float = 0.2
    held_m: float = 0.08  # block centre to the grasp point below gripper_tcp

    def __post_init__(self):
        for name in ("robot_m", "robot_rad", "block_m", "block_rad", "held_m"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ExecutionError(f"tolerance {name} must be a finite number > 0, got {value!r}")


@dataclass(frozen=True)
class Observation:
    """What was measured: world matrices (4x4) in the world's fixed frame."""

    blocks: dict  # block name -> matrix of its centre; a block not seen is absent
    robot: np.ndarray | None = None  # base_link
    gripper: np.ndarray | None = None  # gripper_tcp


@dataclass(frozen=True)
class TowerSpec:
    """What the state is made of: the problem's blocks and tower, the world's positions."""

    blocks: tuple
    height: int
    blocks_per_level: int
    robot_positions: int
    grab_positions: int

    @classmethod
    def from_problem(cls, problem):
        spec = problem.parameters.get("tower")
        if spec is None:
            raise ExecutionError(f"problem {problem.name} is not a shoring problem (no tower)")
        return cls(
            tuple(spec.blocks),
            spec.height,
            spec.blocks_per_level,
            spec.robot_positions,
            spec.grab_positions,
        )


@dataclass(frozen=True)
class ObservedState:
    atoms: tuple
    robot_located: bool
    lost: tuple  # blocks the grounding cannot name, with where they are
    notes: tuple = ()

    def lost_names(self):
        return tuple(name for name, _ in self.lost)


def _finite_matrix(name, matrix):
    matrix = np.asarray(matrix, dtype=float)
    if matrix.shape != (4, 4) or not np.all(np.isfinite(matrix)):
        raise ExecutionError(f"observation of {name}: not a finite 4x4 transform")
    return matrix


def observe_state(grounding, spec, observation, tolerances=Tolerances()):
    """The abstract state of an observation, in the order of the planner's listings 5.1-5.4."""
    world = grounding.world
    notes, lost = [], []
    robot_atom = None
    if observation.robot is not None:
        robot = _finite_matrix("the robot", observation.robot)
        robot_atom = grounding.locate_robot(robot, tolerances.robot_m, tolerances.robot_rad)
        if robot_atom is None:
            notes.append(
                f"the robot at ({robot[0, 3]:.2f}, {robot[1, 3]:.2f}) stands at no named position"
            )
    else:
        notes.append("the robot's pose is unknown")
    grasp = None
    if observation.gripper is not None:
        gripper = _finite_matrix("the gripper", observation.gripper)
        # the grasp point: the block centre, grasp_height_offset_m below the tool along its z
        grasp = (gripper @ transform(0.0, 0.0, world.grasp_height_offset_m, 0.0))[:3, 3]

    held, on_heap, levels = [], [], {}
    for block in spec.blocks:
        matrix = observation.blocks.get(block)
        if matrix is None:
            lost.append((block, "not seen"))
            continue
        matrix = _finite_matrix(f"block {block}", matrix)
        where = f"at ({matrix[0, 3]:.2f}, {matrix[1, 3]:.2f}, {matrix[2, 3]:.2f})"
        # A block resting on a slot is there, however near the gripper is (e.g. a grasp that
        # stopped half way); only a block off every slot and at the grasp point is held.
        place = grounding.locate_block(matrix, tolerances.block_m, tolerances.block_rad)
        if place is None and grasp is not None:
            if np.linalg.norm(matrix[:3, 3] - grasp) <= tolerances.held_m:
                held.append(block)
                continue
        if place is None:
            lost.append((block, f"{where}, no slot of the tower or heap"))
        elif place[0] == "hpos":
            own = world.heap_slot_of(block) + 1 if block in world.blocks else None
            if place[2] == own:
                on_heap.append(block)
            else:
                lost.append((block, f"{where}, on heap slot {place[2]}, not its own"))
        else:
            _tpos, _tower, level, direction, slot = place
            levels.setdefault(level, []).append((slot, direction, block))
    if len(held) > 1:
        for block in held[1:]:
            lost.append((block, "a second block at the gripper"))
        held = held[:1]

    k = spec.blocks_per_level
    tower, directions, full = [], {}, 0
    for level in sorted(levels):
        entries = sorted(levels[level])
        direction = entries[0][1]
        kept, slots = [], set()
        for slot, d, block in entries:
            if level > full + 1:
                lost.append((block, f"on tower level {level} above an unfinished level"))
            elif d != direction:
                lost.append((block, f"on tower level {level} across its direction {direction}"))
            elif slot in slots:
                lost.append((block, f"a second block in tower slot ({level}, {slot})"))
            else:
                kept.append((slot, block))
                slots.add(slot)
        if not kept:
            continue
        directions[level] = direction
        tower.extend(("block", block, "tower", level, slot) for slot, block in kept)
        if len(slots) == k and level == full + 1:
            full = level
    current = full + 1

    atoms = [robot_atom if robot_atom is not None else HERE]
    atoms += [("possiblePos", "tower", "n", i) for i in range(1, spec.robot_positions + 1)]
    for block in on_heap:
        atoms += [("possiblePos", "heap", block, i) for i in range(1, spec.grab_positions + 1)]
    atoms += [("block", block, "grab", 0, 0) for block in held]
    atoms += sorted(tower, key=lambda a: (-a[3], a[4]))
    atoms += [("block", block, "heap", 0, 0) for block in on_heap]
    used = {a[4] for a in tower if a[3] == current}
    atoms += [("free", current, n) for n in range(1, k + 1) if n not in used]
    atoms += [("direction", level, directions[level]) for level in range(1, full + 1)]
    atoms.append(("direction", current, directions.get(current, 0)))
    atoms += [("possibleDir", 1), ("possibleDir", 2), ("constructing", current)]
    atoms += [("done", level) for level in range(full, -1, -1)]
    return ObservedState(tuple(atoms), robot_atom is not None, tuple(lost), tuple(notes))


# -- comparison -----------------------------------------------------------------------------


def physical_atoms(atoms):
    """What can be measured: the robot position, where each block is, the tower's directions."""
    result = set()
    for atom in atoms:
        if atom[0] in ("position", "block"):
            result.add(tuple(atom))
        elif atom[0] == "direction" and atom[2] != 0:
            result.add(tuple(atom))
    return result


def differences(expected_atoms, observed):
    """Human-readable differences of the physical atoms; empty when they agree."""
    expected, seen = physical_atoms(expected_atoms), physical_atoms(observed.atoms)
    lost = dict(observed.lost)
    out = []
    for atom in sorted(expected - seen, key=format_term):
        if atom[0] == "block" and atom[1] in lost:
            out.append(f"{format_term(atom)} expected, {atom[1]} is lost: {lost[atom[1]]}")
        else:
            out.append(f"{format_term(atom)} expected, not observed")
    for atom in sorted(seen - expected, key=format_term):
        out.append(f"{format_term(atom)} observed, not expected")
    return out


def replan_length_bound(atoms, spec):
    """Max for a plan from ``atoms``: 4 per block still to place (2 when it is held already),
    one finishLevel per level not done; the ideal 4N + N/k of eq. 5.9 from the initial state.
    """
    placed = sum(1 for a in atoms if a[0] == "block" and a[2] == "tower" and a[3] <= spec.height)
    held = sum(1 for a in atoms if a[0] == "block" and a[2] == "grab")
    done = max([a[1] for a in atoms if a[0] == "done"], default=0)
    to_place = max(spec.height * spec.blocks_per_level - placed, 0)
    held = min(held, to_place)
    return 4 * to_place - 2 * held + max(spec.height - done, 0)


# -- what a replan must leave out ------------------------------------------------------------

#: an arm action (grab or put) is left out of replans once it has failed this often: one
#: failure can be passing (a grasp that slipped, an injected error) and is tried again.
ARM_FAILURES_TO_REJECT = 2


def rejected_actions(failures, arm_failures_to_reject=ARM_FAILURES_TO_REJECT):
    """The ground actions a replan must not choose, from ``failures`` (action -> how often it
    failed in execution so far), in the order of first failure.

    A moveTo that failed once is rejected: its goal is a fixed pose (the grounded robot
    position), and move_base that could not reach it once (no path, oscillating beside an
    obstacle the check did not know) fails there again, from wherever the robot starts. A grab
    or put is rejected after ``arm_failures_to_reject`` failures; finishLevel never fails.
    """
    out = []
    for action, count in failures.items():
        if action[0] == "moveTo" or count >= arm_failures_to_reject:
            out.append(tuple(action))
    return tuple(out)


# -- the plan runner --------------------------------------------------------------------------

WAITING = "waiting"
EXECUTING = "executing"
OBSERVING = "observing"
REPLANNING = "replanning"
CHECKING = "checking"
SUCCEEDED = "succeeded"
FAILED = "failed"

#: (state, event) -> next state. Everything else is a programming error.
TRANSITIONS = {
    (WAITING, "plan"): EXECUTING,
    (WAITING, "empty_plan"): CHECKING,
    (WAITING, "no_plan"): FAILED,
    (EXECUTING, "executed"): OBSERVING,
    (OBSERVING, "as_expected"): EXECUTING,
    (OBSERVING, "plan_done"): CHECKING,
    (OBSERVING, "deviation"): REPLANNING,
    (OBSERVING, "replan_limit"): FAILED,
    (REPLANNING, "plan"): EXECUTING,
    (REPLANNING, "empty_plan"): CHECKING,
    (REPLANNING, "no_plan"): FAILED,
    (CHECKING, "tower_ok"): SUCCEEDED,
    (CHECKING, "tower_bad"): FAILED,
}


@dataclass(frozen=True)
class Execute:
    action: tuple
    state: tuple  # atoms the action is executed in
    index: int


@dataclass(frozen=True)
class Observe:
    expected: tuple


@dataclass(frozen=True)
class Replan:
    state: tuple
    length_bound: int
    rejected: tuple = ()  # ground actions the plan must not contain (they failed when executed)


@dataclass(frozen=True)
class CheckTower:
    state: tuple  # the final state: its tower blocks are what to check


@dataclass(frozen=True)
class Finish:
    succeeded: bool
    reason: str


@dataclass
class ActionRecord:
    plan_number: int  # 0: the first plan, n: the n-th replan
    index: int
    action: tuple
    ok: bool
    outcome: str
    seconds: float
    matches: bool = False
    differences: list = field(default_factory=list)


class MissionRunner:
    """Runs plans action by action, observing after each, replanning on a deviation.

    Use: ``command = runner.start(plan_actions)``, then answer each command with
    ``on_executed``, ``on_observed``, ``on_replanned`` or ``on_tower_checked`` until a
    :class:`Finish` comes back.
    """

    def __init__(self, problem, max_replans=3):
        if not (isinstance(max_replans, int) and max_replans >= 0):
            raise ExecutionError(f"max_replans must be an integer >= 0, got {max_replans!r}")
        self.problem = problem
        self.spec = TowerSpec.from_problem(problem)
        self.max_replans = max_replans
        self.state = WAITING
        self.replans = 0
        self.records = []
        self.plans = []  # every plan run, as tuples of actions
        self.lost = []  # blocks counted lost, in the order they were
        self.reason = ""
        self._plan = ()
        self._expected = ()
        self._index = 0
        self._current = tuple(problem.init)
        self._last_ok = True
        self.failures = {}  # ground action -> how often it failed in execution
        self._rejected = ()  # what the pending replan leaves out
        self._fallbacks = []  # smaller rejection sets to try when the replan finds no plan

    # -- transitions -----------------------------------------------------------------------

    def _go(self, event):
        key = (self.state, event)
        if key not in TRANSITIONS:
            raise ExecutionError(f"mission runner: no transition for {event!r} in {self.state!r}")
        self.state = TRANSITIONS[key]
        return self._command()

    def _command(self):
        if self.state == EXECUTING:
            return Execute(self._plan[self._index], self._current, self._index)
        if self.state == OBSERVING:
            return Observe(self._expected[self._index])
        if self.state == REPLANNING:
            bound = replan_length_bound(self._current, self.spec)
            return Replan(self._current, bound, self._rejected)
        if self.state == CHECKING:
            return CheckTower(self._current)
        if self.state in (SUCCEEDED, FAILED):
            return Finish(self.state == SUCCEEDED, self.reason)
        raise ExecutionError(f"mission runner: no command in state {self.state!r}")

    def _take_plan(self, found, actions, message=""):
        if not found:
            self.reason = f"no plan from the {'observed' if self.plans else 'initial'} state: "
            self.reason += message or "the planner found none"
            return self._go("no_plan")
        actions = tuple(tuple(a) for a in actions)
        self.plans.append(actions)
        if not actions:
            return self._go("empty_plan")
        self._plan = actions
        self._expected = expected_states(self.problem, self._current, actions)
        self._index = 0
        return self._go("plan")

    # -- the node's answers ------------------------------------------------------------------

    def start(self, found, actions, message=""):
        """The first plan (from the problem's initial state)."""
        return self._take_plan(found, actions, message)

    def _require(self, state, event):
        if self.state != state:
            raise ExecutionError(f"mission runner: no transition for {event!r} in {self.state!r}")

    def on_executed(self, ok, outcome, seconds):
        self._require(EXECUTING, "executed")
        self._last_ok = bool(ok)
        if not ok:
            action = self._plan[self._index]
            self.failures[action] = self.failures.get(action, 0) + 1
        self.records.append(
            ActionRecord(
                len(self.plans) - 1,
                self._index,
                self._plan[self._index],
                bool(ok),
                outcome,
                float(seconds),
            )
        )
        return self._go("executed")

    def on_observed(self, observed):
        """``observed``: an :class:`ObservedState` of the world after the action."""
        self._require(OBSERVING, "observed")
        expected = self._expected[self._index]
        found = differences(expected, observed)
        record = self.records[-1]
        record.matches = self._last_ok and not found
        record.differences = found
        for name in observed.lost_names():
            if name not in self.lost:
                self.lost.append(name)
        if record.matches:
            self._current = expected
            self._index += 1
            if self._index == len(self._plan):
                return self._go("plan_done")
            return self._go("as_expected")
        self._current = observed.atoms
        why = record.outcome if not self._last_ok else "; ".join(found)
        if self.replans >= self.max_replans:
            self.reason = (
                f"gave up after {self.replans} replans: {format_term(record.action)} "
                f"{'failed' if not self._last_ok else 'left an unexpected state'}: {why}"
            )
            return self._go("replan_limit")
        usable = [a[1] for a in observed.atoms if a[0] == "block" and a[2] in ("heap", "grab")]
        usable += [a[1] for a in observed.atoms if a[0] == "block" and a[2] == "tower"]
        needed = self.spec.height * self.spec.blocks_per_level
        if len(usable) < needed:
            self.reason = (
                f"{format_term(record.action)}: only {len(usable)} usable blocks are left "
                f"({', '.join(sorted(usable)) or 'none'}; lost: {', '.join(self.lost)}), "
                f"the tower needs {needed}: no plan can exist"
            )
            return self._go("replan_limit")
        self.replans += 1
        self._rejected = rejected_actions(self.failures)
        # Without a plan that leaves all of them out, leave out only the latest failure, then
        # none: a move that failed once beside a passing obstacle may be the only way left.
        latest = (record.action,) if record.action in self._rejected else ()
        self._fallbacks = [r for r in (latest, ()) if r != self._rejected]
        return self._go("deviation")

    def on_replanned(self, found, actions, message=""):
        self._require(REPLANNING, "replanned")
        if not found and self._fallbacks:
            self._rejected = self._fallbacks.pop(0)
            return self._command()  # the same replan, leaving out fewer actions
        self._fallbacks = []
        return self._take_plan(found, actions, message)

    def on_tower_checked(self, ok, message):
        if ok and not goal_holds(self.problem, self._current):
            ok, message = False, "the final state does not reach the goal"
        self.reason = message if not ok else (message or "tower built")
        return self._go("tower_ok" if ok else "tower_bad")


def tower_blocks(grounding, atoms):
    """(block, world matrix) of every block on the tower in a state, by level and slot."""
    directions = {a[1]: a[2] for a in atoms if a[0] == "direction" and a[2] != 0}
    out = []
    for atom in sorted(
        (a for a in atoms if a[0] == "block" and a[2] == "tower"), key=lambda a: a[3:]
    ):
        _b, block, _t, level, slot = atom
        frame = grounding.tower_slot_frame(level, directions[level], slot)
        out.append((block, grounding.world_matrix(frame)))
    return out
