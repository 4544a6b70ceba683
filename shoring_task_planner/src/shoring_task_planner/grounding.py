"""A problem compiled to a ground STRIPS task whose states are frozensets of atoms.

The heuristic searches (A*, greedy best-first, weighted A*) work on this task,
in the style of pyperplan's ``Task``: immutable states as sets, ground
operators with ``applicable`` and ``apply``. The thesis's depth-first search
keeps its own ordered states (``strips.State``) and never uses this module.

Grounding is a relaxed reachability analysis (negative preconditions ignored)
evaluated semi-naively: in each round every operator is joined with one of its
positive preconditions restricted to the atoms new in the previous round, so
every binding is enumerated once. The semantics of the thesis's operators are
kept exactly:

- a positive precondition with ``_`` (``position(tower,_,_)``) holds when some
  atom matches it: the ground operator keeps it as a disjunction of the
  reachable atoms that match;
- a negative precondition fails when any atom matches it (free variables and
  ``_`` match anything): the ground operator keeps the set of reachable atoms
  that match, and is inapplicable when the state holds one of them;
- applying an operator deletes its delete list and adds its add list.

Operators whose positive and negative preconditions contradict each other
(``putParallel`` with direction 0) are dropped.

Successor arithmetic (``succ(LEVEL)``) makes the relaxed reachable set infinite
(every level can be opened). Ground numbers are therefore bounded: an operator
that would add a number larger than the largest number of the initial state and
the goal, plus one, is not grounded. For the shoring domain that is a level
above the goal tower, which no plan needs (``done`` atoms are never deleted).
"""

import time
from dataclasses import dataclass

from shoring_common.terms import Succ, Var, format_term

from .matching import _unify, _unwrap, compile_join
from .strips import State


def _partial(pattern, binding):
    """``pattern`` with the variables of ``binding`` replaced; free ones stay variables."""
    out = [pattern[0]]
    for arg in pattern[1:]:
        base, depth = _unwrap(arg)
        if isinstance(base, Var) and base.name is not None and base.name in binding:
            out.append(binding[base.name] + depth if depth else binding[base.name])
        else:
            out.append(arg)
    return tuple(out)


def _is_ground(pattern):
    return not any(isinstance(a, (Var, Succ)) for a in pattern[1:])


def _has_named_variable(pattern):
    for arg in pattern[1:]:
        base, _ = _unwrap(arg)
        if isinstance(base, Var) and base.name is not None:
            return True
    return False


@dataclass(frozen=True, eq=False)
class GroundOperator:
    """One ground operator. ``pre`` must all hold, each set of ``pre_any`` must meet the state,
    ``negative`` must not meet it; applying it removes ``delete`` and adds ``add``."""

    index: int
    action: tuple
    pre: frozenset
    pre_any: tuple
    negative: frozenset
    delete: frozenset
    add: frozenset

    def applicable(self, state):
        return (
            self.pre <= state
            and self.negative.isdisjoint(state)
            and all(not options.isdisjoint(state) for options in self.pre_any)
        )

    def apply(self, state):
        return (state - self.delete) | self.add

    def conditions(self):
        """Every precondition as a frozenset of alternatives (singletons for ground ones)."""
        return tuple(frozenset((f,)) for f in self.pre) + self.pre_any

    def __repr__(self):
        return f"GroundOperator({format_term(self.action)})"


class GroundTask:
    """The ground task of a problem: facts, initial state, goal and operators."""

    def __init__(self, problem, facts, operators, goal_any, goal_negative, seconds):
        self.problem = problem
        self.name = problem.name
        self.facts = tuple(facts)
        self.rank = {fact: i for i, fact in enumerate(self.facts)}
        self.initial = frozenset(problem.init)
        self.operators = tuple(operators)
        self.goal_any = tuple(goal_any)  # each goal item: a set of facts, one of which must hold
        self.goal_negative = frozenset(goal_negative)
        self.seconds = seconds
        self._index, self._unindexed = self._build_index()

    def _build_index(self):
        index, unindexed, load = {}, [], {}
        for op in self.operators:
            if not op.pre:
                unindexed.append(op)
                continue
            key = min(op.pre, key=lambda f: (load.get(f, 0), self.rank[f]))
            load[key] = load.get(key, 0) + 1
            index.setdefault(key, []).append(op)
        return index, tuple(unindexed)

    def goal_reached(self, state):
        return self.goal_negative.isdisjoint(state) and all(
            not options.isdisjoint(state) for options in self.goal_any
        )

    def applicable(self, state):
        """The operators applicable in ``state``, in their grounding order."""
        found = [op for op in self._unindexed if op.applicable(state)]
        index = self._index
        for fact in state:
            for op in index.get(fact, ()):
                if op.applicable(state):
                    found.append(op)
        found.sort(key=lambda op: op.index)
        return found

    def to_state(self, state):
        """The :class:`~shoring_task_planner.strips.State` a verifier is given for ``state``."""
        rank = self.rank
        return State.from_atoms(self.problem.domain, sorted(state, key=rank.__getitem__))


def ground(problem):
    """Ground ``problem``; ValueError when its goal cannot be expressed over ground facts."""
    began = time.perf_counter()
    domain = problem.domain
    by_pred = {name: [] for name in domain.predicates}
    known = set()
    delta = {name: [] for name in domain.predicates}
    for atom in problem.init:
        if atom not in known:
            known.add(atom)
            by_pred[atom[0]].append(atom)
            delta[atom[0]].append(atom)
    old = {name: () for name in domain.predicates}
    numbers = [a for atom in problem.init + problem.goal for a in atom[1:] if type(a) is int]
    number_cap = max(numbers, default=0) + 1

    schemas = []
    for op in domain.operators:
        named = tuple(p for p in op.positive if _has_named_variable(p))
        anonymous = tuple(p for p in op.positive if not _has_named_variable(p))
        join, names = compile_join(named) if named else (None, ())
        schemas.append((op, named, anonymous, join, names))
    enabled = [not s[2] for s in schemas]
    seen = set()
    raw = []  # (schema index, binding values, action, binding)

    def matches_any(pattern, atoms):
        return any(_unify(pattern, atom, {}) is not None for atom in atoms)

    while any(delta.values()):
        full = {name: tuple(atoms) for name, atoms in by_pred.items()}
        new_atoms = []
        for s_index, (op, named, anonymous, join, names) in enumerate(schemas):
            newly = False
            if not enabled[s_index]:
                if all(matches_any(p, full[p[0]]) for p in anonymous):
                    enabled[s_index] = newly = True
                else:
                    continue
            if not named:
                runs = [()] if newly else []
            elif newly:
                runs = [tuple(full[p[0]] for p in named)]
            else:
                runs = []
                for i in range(len(named)):
                    if not delta[named[i][0]]:
                        continue
                    runs.append(
                        tuple(
                            old[p[0]] if j < i else delta[p[0]] if j == i else full[p[0]]
                            for j, p in enumerate(named)
                        )
                    )
            for tables in runs:
                values_iter = join(tables) if named else [()]
                for values in values_iter:
                    key = (s_index, values)
                    if key in seen:
                        continue
                    seen.add(key)
                    binding = dict(zip(names, values))
                    adds = [_partial(pattern, binding) for pattern in op.add]
                    if any(type(a) is int and a > number_cap for atom in adds for a in atom[1:]):
                        continue
                    raw.append((s_index, binding))
                    for atom in adds:
                        if atom not in known:
                            known.add(atom)
                            new_atoms.append(atom)
        old = full
        delta = {name: [] for name in domain.predicates}
        for atom in new_atoms:
            by_pred[atom[0]].append(atom)
            delta[atom[0]].append(atom)

    facts = [a for atoms in by_pred.values() for a in atoms]
    resolved = {}

    def resolve(pattern):
        if pattern not in resolved:
            resolved[pattern] = frozenset(
                a for a in by_pred[pattern[0]] if _unify(pattern, a, {}) is not None
            )
        return resolved[pattern]

    operators = []
    for s_index, binding in raw:
        op = schemas[s_index][0]
        pre, pre_any = set(), []
        for pattern in op.positive:
            atom = _partial(pattern, binding)
            if _is_ground(atom):
                pre.add(atom)
            else:
                pre_any.append(resolve(atom))
        negative = set()
        for pattern in op.negative:
            atom = _partial(pattern, binding)
            negative |= {atom} & known if _is_ground(atom) else resolve(atom)
        if not negative.isdisjoint(pre) or any(options <= negative for options in pre_any):
            continue
        operators.append(
            GroundOperator(
                index=len(operators),
                action=_partial(op.head, binding),
                pre=frozenset(pre),
                pre_any=tuple(frozenset(o) for o in pre_any),
                negative=frozenset(negative),
                delete=frozenset(_partial(p, binding) for p in op.delete),
                add=frozenset(_partial(p, binding) for p in op.add),
            )
        )

    goal_vars = {}
    for pattern in problem.goal:
        for arg in pattern[1:]:
            base, _ = _unwrap(arg)
            if isinstance(base, Var) and base.name is not None:
                goal_vars.setdefault(base.name, []).append(pattern)
    shared = [name for name, patterns in goal_vars.items() if len(patterns) > 1]
    if shared:
        raise ValueError(
            f"problem {problem.name}: goal variable {shared[0]} is shared by several goal atoms; "
            "the heuristic searches need goal atoms that are independent"
        )
    goal_any = [resolve(p) if not _is_ground(p) else frozenset((p,)) for p in problem.goal]
    goal_negative = set()
    for pattern in problem.goal_negative:
        goal_negative |= resolve(pattern) if not _is_ground(pattern) else {pattern} & known
    return GroundTask(
        problem, facts, operators, goal_any, goal_negative, time.perf_counter() - began
    )
