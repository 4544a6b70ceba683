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


def slot_reachable_from(position_id):
    """The thesis's rule of 6.1: tower position i places (direction, slot).

    1 -> (1, 1), 2 -> (2, 1), 3 -> (1, 2), 4 -> (2, 2): positions 1 and 3 face
    each other across the tower, as do 2 and 4; for k blocks per level the
    pattern continues (5 -> (1, 3), 6 -> (2, 3)).
    """
    return (position_id - 1) % 2 + 1, (position_id - 1) // 2 + 1


class ThesisPlacementRule:
    """The "nearly disabled" geometric check of 6.1: a block is put only from its matching position.

    Every other action is feasible. Thread-safe: it keeps no state.
    """

    # Verdicts depend on the robot's position and the slot, never on a block's name, so the
    # heuristic searches may treat blocks as interchangeable (search/best_first.py).
    symmetric = True

    def query_key(self, state, action):
        """What the verdict depends on: for a put, the robot's tower position and the
        (direction, slot) put to; every other action is feasible."""
        slot = _put_slot(action)
        if slot is None:
            return ("feasible",)
        robot = next((r for r in state.of("position") if r[1] == "tower"), None)
        return ("put", robot[3] if robot else None) + slot

    def __call__(self, state, action):
        name = action[0]
        if name == "putFirst":
            direction, slot = action[4], action[3]
        elif name == "putParallel":
            direction, slot = action[5], action[4]
        else:
            return Verdict(True)
        for robot in state.of("position"):
            if robot[1] != "tower" or not isinstance(robot[3], int):
                continue
            if slot_reachable_from(robot[3]) == (direction, slot):
                return Verdict(True)
            reachable = slot_reachable_from(robot[3])
            return Verdict(
                False,
                f"from {format_term(robot)} only direction {reachable[0]} slot {reachable[1]} "
                f"can be placed, not direction {direction} slot {slot}",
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
