"""Small immutable STRIPS types with the thesis's semantics (thesis 3.4 and 5.2.3).

An :class:`Operator` has positive preconditions, negative preconditions, a
delete list and an add list (listing 5.6). Preconditions are patterns matched
against the state the way Prolog's ``member``-based subset test does, so the
order of the atoms of one predicate decides the order in which bindings are
tried. That order changes which plan a depth-first search finds and how many
steps it takes, so a :class:`State` keeps it per predicate; the order across
predicates never matters (a pattern names its predicate) and is not kept.

Applying an operator deletes its delete list (an item that is absent is
skipped) and puts the add list in front: ``append(Add, Remainder, NewState)``.
"""

from collections.abc import Mapping
from dataclasses import dataclass, field

from shoring_common.terms import Var, format_term, is_ground, parse_pattern, variables_of


class DomainError(ValueError):
    """A domain or problem is inconsistent; the message names what is wrong."""


@dataclass(frozen=True)
class Operator:
    """A STRIPS operator schema. ``head`` is the action term, e.g. ``moveTo(PLACE,POS,ID)``."""

    head: tuple
    positive: tuple[tuple, ...]
    negative: tuple[tuple, ...]
    delete: tuple[tuple, ...]
    add: tuple[tuple, ...]

    @classmethod
    def from_text(cls, head, positive, negative, delete, add):
        """Build a schema from the Prolog text of listing 5.6: ``opn(NAME, POS, NEG, DEL, ADD)``."""
        return cls(
            head=parse_pattern(head),
            positive=tuple(parse_pattern(p) for p in positive),
            negative=tuple(parse_pattern(p) for p in negative),
            delete=tuple(parse_pattern(p) for p in delete),
            add=tuple(parse_pattern(p) for p in add),
        )

    @property
    def name(self):
        return self.head[0]

    def __post_init__(self):
        bound = set()
        for pattern in self.positive:
            bound.update(variables_of(pattern))
        for part, patterns in (("head", (self.head,)), ("delete", self.delete), ("add", self.add)):
            for pattern in patterns:
                for var in variables_of(pattern):
                    if var not in bound:
                        raise DomainError(
                            f"operator {format_term(self.head)}: variable {var!r} in {part} "
                            f"item {format_term(pattern)} is not bound by a positive precondition"
                        )
                if part != "head" and any(
                    isinstance(a, Var) and a.name is None for a in pattern[1:]
                ):
                    raise DomainError(
                        f"operator {format_term(self.head)}: {part} item {format_term(pattern)} "
                        "may not contain '_'"
                    )


@dataclass(frozen=True)
class Domain:
    """Operators in their selection order, and the predicates (name -> arity) a state may hold."""

    name: str
    operators: tuple[Operator, ...]
    predicates: Mapping[str, int]
    # Operators whose actions move nothing and need no geometric check (the heuristic
    # searches do not ask about them; the thesis's searches ask about every action).
    unchecked: tuple[str, ...] = ()
    # PDDL typing (``pddl_export``): predicate -> the type of each argument, and
    # type -> its parent type ("object" at the top); None: every argument is an "object".
    arg_types: Mapping[str, tuple] | None = None
    type_parents: Mapping[str, str] | None = None

    def __post_init__(self):
        if self.arg_types is not None:
            parents = dict(self.type_parents or {})
            for name, arity in self.predicates.items():
                types = self.arg_types.get(name)
                if types is None or len(types) != arity:
                    raise DomainError(f"domain {self.name}: predicate {name} needs {arity} types")
                for type_name in types:
                    if type_name != "object" and type_name not in parents:
                        raise DomainError(
                            f"domain {self.name}: type {type_name!r} of {name} is not declared"
                        )
        for op in self.operators:
            for pattern in op.positive + op.negative + op.delete + op.add:
                self.check_atom(pattern, f"operator {op.name}")

    def check_atom(self, atom, where):
        arity = self.predicates.get(atom[0])
        if arity is None:
            known = ", ".join(f"{n}/{a}" for n, a in self.predicates.items())
            raise DomainError(
                f"{where}: unknown predicate {atom[0]!r} in {format_term(atom)} "
                f"(domain {self.name} knows {known})"
            )
        if arity != len(atom) - 1:
            raise DomainError(
                f"{where}: {format_term(atom)} has {len(atom) - 1} arguments, "
                f"{atom[0]} takes {arity}"
            )

    def predicate_index(self):
        """Map predicate name -> slot of a state's per-predicate table."""
        return {name: i for i, name in enumerate(self.predicates)}


@dataclass(frozen=True)
class Problem:
    """An initial state (ordered list of ground atoms), a goal, and the thesis's length bound.

    ``length_bound`` is the literal ``Max`` of ``length(Sofar, LEN), LEN =< Max``
    (listing 5.19): a plan may hold ``Max + 1`` actions.
    """

    name: str
    domain: Domain
    init: tuple[tuple, ...]
    goal: tuple[tuple, ...]
    goal_negative: tuple[tuple, ...] = ()
    length_bound: int = None
    parameters: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self):
        for atom in self.init:
            if not is_ground(atom):
                raise DomainError(f"initial state: {format_term(atom)} is not ground")
            self.domain.check_atom(atom, "initial state")
        for atom in self.goal + self.goal_negative:
            self.domain.check_atom(atom, "goal")
        if not self.goal:
            raise DomainError("the goal is empty")

    def initial_state(self):
        return State.from_atoms(self.domain, self.init)


class State:
    """An immutable state: per predicate, its ground atoms in Prolog list order."""

    __slots__ = ("domain", "table")

    def __init__(self, domain, table):
        self.domain = domain
        self.table = table

    @classmethod
    def from_atoms(cls, domain, atoms):
        index = domain.predicate_index()
        slots = [[] for _ in index]
        for atom in atoms:
            slots[index[atom[0]]].append(atom)
        return cls(domain, tuple(tuple(s) for s in slots))

    def atoms(self):
        """All atoms, grouped by predicate in the domain's declaration order."""
        return tuple(atom for slot in self.table for atom in slot)

    def as_set(self):
        return frozenset(self.atoms())

    def of(self, predicate):
        """The atoms of one predicate, in order."""
        return self.table[self.domain.predicate_index()[predicate]]

    def __contains__(self, atom):
        return atom in self.of(atom[0])

    def __eq__(self, other):
        return isinstance(other, State) and self.table == other.table

    def __hash__(self):
        return hash(self.table)

    def __repr__(self):
        return "State(" + ", ".join(format_term(a) for a in self.atoms()) + ")"


def apply_effects(table, deletes, adds):
    """``delete_list`` then ``append(Add, Remainder, New)`` on a per-predicate table.

    ``deletes`` and ``adds`` are ``(slot, atom)`` pairs; adds keep their order.
    """
    slots = list(table)
    for slot, atom in deletes:
        current = slots[slot]
        if atom in current:
            slots[slot] = tuple(a for a in current if a != atom)
    for slot, atom in reversed(adds):
        slots[slot] = (atom,) + slots[slot]
    return tuple(slots)
