"""The shoring domain of listings 5.1-5.11, generalised to k blocks per level.

With ``blocks_per_level`` k = 2 this is the thesis's shoring tower (figure
4.4, left), k = 3 a Jenga tower. Operator order is the selection order of the
``opn/5`` clauses that reproduces tables 6.2 and 6.5: grabFromHeap, putFirst,
putParallel, finishLevel, moveTo. Levels are integers (``succ(0)`` is 1).
"""

from dataclasses import dataclass

from shoring_common.terms import format_term, parse_atom

from ..search.common import Verdict
from ..strips import Domain, Operator, Problem

PREDICATES = {
    "position": 3,  # position(Area, Block or n, Id): where the robot is
    "possiblePos": 3,  # possiblePos(Area, Block or n, Id): where it may go
    "block": 4,  # block(Name, heap|grab|tower, Level, Slot)
    "free": 2,  # free(Level, Slot)
    "direction": 2,  # direction(Level, Dir); Dir 0 = not chosen yet
    "possibleDir": 1,
    "constructing": 1,
    "done": 1,
}

# PDDL types of the arguments (pddl_export): integers are "num"; "n" (no block) is a thing.
ARG_TYPES = {
    "position": ("area", "thing", "num"),
    "possiblePos": ("area", "thing", "num"),
    "block": ("block", "location", "num", "num"),
    "free": ("num", "num"),
    "direction": ("num", "num"),
    "possibleDir": ("num",),
    "constructing": ("num",),
    "done": ("num",),
}
TYPE_PARENTS = {
    "location": "object",  # heap, tower, grab
    "area": "location",  # heap, tower: where the robot can stand
    "thing": "object",
    "block": "thing",
    "num": "object",
}


@dataclass(frozen=True)
class TowerSpec:
    """What a shoring problem is made of (thesis table 6.1 varies height and grab positions)."""

    blocks: tuple
    height: int
    blocks_per_level: int = 2
    robot_positions: int = 4
    grab_positions: int = 2
    robot_start: tuple = ("position", "tower", "n", 1)

    @property
    def blocks_needed(self):
        return self.height * self.blocks_per_level

    def ideal_length(self):
        """Eq. 5.9 generalised to k blocks per level: n = 4N + N/k, N the blocks placed."""
        n_blocks = self.blocks_needed
        return 4 * n_blocks + n_blocks // self.blocks_per_level


_op = Operator.from_text


def operators(blocks_per_level=2, grab_positions=2):
    slots = range(1, blocks_per_level + 1)
    grab_from_heap = _op(  # listing 5.8
        "grabFromHeap(A)",
        ["block(A,heap,0,0)", "position(heap,A,_)"],
        ["block(_,grab,0,0)"],
        ["block(A,heap,0,0)"] + [f"possiblePos(heap,A,{i})" for i in range(1, grab_positions + 1)],
        ["block(A,grab,0,0)"],
    )
    put_first = _op(  # listing 5.9
        "putFirst(A,LEVEL,POS,DIR)",
        [
            "block(A,grab,0,0)",
            "free(LEVEL,POS)",
            "direction(LEVEL,0)",
            "position(tower,_,_)",
            "possibleDir(DIR)",
            "done(PRE_LEV)",
            "constructing(succ(PRE_LEV))",
        ],
        ["block(_,tower,LEVEL,_)", "direction(PRE_LEV,DIR)"],
        ["free(LEVEL,POS)", "block(A,grab,0,0)", "direction(LEVEL,0)"],
        ["block(A,tower,LEVEL,POS)", "direction(LEVEL,DIR)"],
    )
    put_parallel = _op(  # listing 5.10
        "putParallel(A,B,LEVEL,POS,DIR)",
        [
            "block(A,grab,0,0)",
            "block(B,tower,LEVEL,_)",
            "free(LEVEL,POS)",
            "position(tower,_,_)",
            "direction(LEVEL,DIR)",
            "constructing(LEVEL)",
        ],
        ["direction(LEVEL,0)"],
        ["free(LEVEL,POS)", "block(A,grab,0,0)"],
        ["block(A,tower,LEVEL,POS)"],
    )
    finish_level = _op(  # listing 5.11, one block(_,tower,LEVEL,n) per slot
        "finishLevel(LEVEL)",
        ["constructing(LEVEL)", "position(tower,_,_)"]
        + [f"block(_,tower,LEVEL,{n})" for n in slots],
        ["free(LEVEL,_)", "block(_,grab,_,_)"],
        ["constructing(LEVEL)"],
        ["done(LEVEL)", "constructing(succ(LEVEL))"]
        + [f"free(succ(LEVEL),{n})" for n in slots]
        + ["direction(succ(LEVEL),0)"],
    )
    move_to = _op(  # listing 5.7
        "moveTo(PLACE,POS,ID)",
        ["position(PLACE_OLD,POS_OLD,ID_OLD)", "possiblePos(PLACE,POS,ID)"],
        ["position(PLACE,_,_)"],
        ["position(PLACE_OLD,POS_OLD,ID_OLD)"],
        ["position(PLACE,POS,ID)"],
    )
    return (grab_from_heap, put_first, put_parallel, finish_level, move_to)


def domain(blocks_per_level=2, grab_positions=2):
    return Domain(
        name=f"shoring(k={blocks_per_level},grab={grab_positions})",
        operators=operators(blocks_per_level, grab_positions),
        predicates=PREDICATES,
        unchecked=("finishLevel",),
        arg_types=ARG_TYPES,
        type_parents=TYPE_PARENTS,
    )


def initial_state(spec):
    """The state list in the order of listings 5.1-5.4."""
    atoms = [spec.robot_start]
    atoms += [("possiblePos", "tower", "n", i) for i in range(1, spec.robot_positions + 1)]
    for block in spec.blocks:
        atoms += [("possiblePos", "heap", block, i) for i in range(1, spec.grab_positions + 1)]
    atoms += [("block", block, "heap", 0, 0) for block in spec.blocks]
    atoms += [("free", 1, n) for n in range(1, spec.blocks_per_level + 1)]
    atoms += [("direction", 1, 0), ("possibleDir", 1), ("possibleDir", 2)]
    atoms += [("constructing", 1), ("done", 0)]
    return tuple(atoms)


def problem(spec, name="shoring", init=None, length_bound=None):
    """A shoring problem; ``init`` (ground atoms) replaces the generated initial state."""
    return Problem(
        name=name,
        domain=domain(spec.blocks_per_level, spec.grab_positions),
        init=tuple(init) if init is not None else initial_state(spec),
        goal=(("done", spec.height),),
        length_bound=spec.ideal_length() if length_bound is None else length_bound,
        parameters={"tower": spec},
    )


def slot_reachable_from(position_id, robot_positions=None, blocks_per_level=2):
    """The (direction, slot) that tower position ``position_id`` places, or None for none.

    The thesis's rule of 6.1 numbers 2k positions: 1 -> (1, 1), 2 -> (2, 1), 3 -> (1, 2),
    4 -> (2, 2); positions 1 and 3 face each other across the tower, as do 2 and 4; for k
    blocks per level the pattern continues (5 -> (1, 3), 6 -> (2, 3)). It is what
    ``robot_positions`` None gives.

    For the shoring tower (k = 2) with any other number P of positions the rule follows
    shoring_grounding: position n stands at the angle 2 pi (n - 1) / P facing the tower and
    places the slot straight ahead, 0.65 m away; the slots (1, 1), (2, 1), (1, 2), (2, 2) lie at
    the angles 0, pi/2, pi, 3 pi/2. A position between them (of 8: 2, 4, 6, 8, the diagonals)
    faces no slot. With P = 4 both numberings agree. (A Jenga tower keeps the thesis's pattern:
    its middle slot is faced by no position of the grounding.)
    """
    if robot_positions is None or blocks_per_level != 2 or robot_positions == 4:
        return (position_id - 1) % 2 + 1, (position_id - 1) // 2 + 1
    quarter, rest = divmod(4 * (position_id - 1), robot_positions)
    if rest or not 0 <= quarter < 4:
        return None
    return quarter % 2 + 1, quarter // 2 + 1


class ThesisPlacementRule:
    """The "nearly disabled" geometric check of 6.1: a block is put only from its matching position.

    Every other action is feasible. ``robot_positions`` and ``blocks_per_level`` number the
    positions as :func:`slot_reachable_from` does (None: the thesis's numbering);
    :meth:`for_problem` takes them from a shoring problem. Thread-safe: it keeps no state.
    """

    # Verdicts depend on the robot's position and the slot, never on a block's name, so the
    # heuristic searches may treat blocks as interchangeable (search/best_first.py).
    symmetric = True

    def __init__(self, robot_positions=None, blocks_per_level=2):
        self.robot_positions = robot_positions
        self.blocks_per_level = blocks_per_level

    @classmethod
    def for_problem(cls, problem):
        spec = problem.parameters["tower"]
        return cls(spec.robot_positions, spec.blocks_per_level)

    def slot_of(self, position_id):
        """The (direction, slot) that tower position ``position_id`` places, or None."""
        return slot_reachable_from(position_id, self.robot_positions, self.blocks_per_level)

    def query_key(self, state, action):
        """What the verdict depends on: for a put, the robot's tower position and the
        (direction, slot) put to; every other action is feasible."""
        slot = _put_slot(action)
        if slot is None:
            return ("feasible",)
        robot = next((r for r in state.of("position") if r[1] == "tower"), None)
        return ("put", robot[3] if robot else None) + slot

    def __call__(self, state, action):
        slot = _put_slot(action)
        if slot is None:
            return Verdict(True)
        for robot in state.of("position"):
            if robot[1] != "tower" or not isinstance(robot[3], int):
                continue
            reachable = self.slot_of(robot[3])
            if reachable == slot:
                return Verdict(True)
            if reachable is None:
                return Verdict(
                    False, f"from {format_term(robot)} no slot can be placed (it faces none)"
                )
            return Verdict(
                False,
                f"from {format_term(robot)} only direction {reachable[0]} slot {reachable[1]} "
                f"can be placed, not direction {slot[0]} slot {slot[1]}",
            )
        return Verdict(False, "the robot is not at the tower")


def _put_slot(action):
    if action[0] == "putFirst":
        return action[4], action[3]
    if action[0] == "putParallel":
        return action[5], action[4]
    return None


def parse_robot_start(text):
    atom = parse_atom(text)
    if atom[0] != "position" or len(atom) != 4:
        raise ValueError(f"robot_start must be position(Area,Object,Id), got {text!r}")
    return atom
