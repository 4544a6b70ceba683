"""A small simulator over the AST of the independent `pddl` package (AI-Planning/pddl).

It knows nothing of this package's task types: states are sets of lower-case tuples
read from the parsed PDDL, an action is bound by matching its positive preconditions
against the state, and a plan is valid when some binding of each step's parameters
leads to the goal. Used to check exported files and plans against what they say.
"""

import itertools

from pddl.logic.base import And, Not
from pddl.logic.predicates import Predicate
from pddl.parser.domain import DomainParser
from pddl.parser.problem import ProblemParser


def _read_lower(path):
    # PDDL is case-insensitive; the pddl package's grammar wants lower-case keywords (IPC 2000
    # files write :INIT).
    with open(path, encoding="utf-8") as stream:
        return stream.read().lower()


def _atom(predicate):
    return (predicate.name.lower(),) + tuple(t.name.lower() for t in predicate.terms)


def _literals(formula):
    """``(positive, negative)`` atoms (with variables as '?name') of a conjunction of literals."""
    if formula is None:
        return [], []
    parts = formula.operands if isinstance(formula, And) else (formula,)
    positive, negative = [], []
    for part in parts:
        if isinstance(part, Not) and isinstance(part.argument, Predicate):
            negative.append(_term_atom(part.argument))
        elif isinstance(part, Predicate):
            positive.append(_term_atom(part))
        else:
            raise ValueError(f"not a STRIPS literal: {part}")
    return positive, negative


def _term_atom(predicate):
    terms = []
    for term in predicate.terms:
        name = term.name.lower()
        terms.append("?" + name if type(term).__name__ == "Variable" else name)
    return (predicate.name.lower(),) + tuple(terms)


class PddlWorld:
    """A parsed domain and problem, with successor generation and plan validation."""

    def __init__(self, domain_path, problem_path):
        self.domain = DomainParser()(_read_lower(domain_path))
        self.problem = ProblemParser()(_read_lower(problem_path))
        self.parents = {
            name.lower(): (parent.lower() if parent else "object")
            for name, parent in self.domain.types.items()
        }
        self.object_types = {}
        for obj in list(self.domain.constants) + list(self.problem.objects):
            tags = [t.lower() for t in obj.type_tags] or ["object"]
            self.object_types[obj.name.lower()] = tags[0]
        self.init = frozenset(_atom(a) for a in self.problem.init)
        self.goal = _literals(self.problem.goal)
        self.actions = {}
        for action in self.domain.actions:
            params = [
                ("?" + v.name.lower(), ([t.lower() for t in v.type_tags] or ["object"])[0])
                for v in action.parameters
            ]
            pre = _literals(action.precondition)
            eff = _literals(action.effect)
            self.actions[action.name.lower()] = (params, pre, eff)

    def is_a(self, obj, type_name):
        current = self.object_types.get(obj)
        while current is not None:
            if current == type_name:
                return True
            current = self.parents.get(current) if current != "object" else None
        return type_name == "object" and obj in self.object_types

    def _join(self, patterns, state, binding):
        if not patterns:
            yield binding
            return
        first, rest = patterns[0], patterns[1:]
        for atom in state:
            if atom[0] != first[0] or len(atom) != len(first):
                continue
            extended = dict(binding)
            for want, have in zip(first[1:], atom[1:]):
                if want.startswith("?"):
                    if extended.setdefault(want, have) != have:
                        break
                elif want != have:
                    break
            else:
                yield from self._join(rest, state, extended)

    def bindings(self, state, name, args=()):
        """Every full binding of action ``name`` whose first parameters are ``args``
        and whose precondition holds in ``state``."""
        params, (positive, negative), _ = self.actions[name]
        if len(args) > len(params):
            return
        start = {p: a for (p, _), a in zip(params, args)}
        for binding in self._join(positive, state, start):
            free = [(p, t) for p, t in params if p not in binding]
            pools = [[o for o in self.object_types if self.is_a(o, t)] for _, t in free]
            for values in itertools.product(*pools):
                full = dict(binding, **{p: v for (p, _), v in zip(free, values)})
                if not all(self.is_a(full[p], t) for p, t in params):
                    continue
                if any(self._ground(n, full) in state for n in negative):
                    continue
                yield full

    @staticmethod
    def _ground(pattern, binding):
        return (pattern[0],) + tuple(binding.get(a, a) for a in pattern[1:])

    def apply(self, state, name, binding):
        _, _, (adds, deletes) = self.actions[name]
        removed = state - {self._ground(d, binding) for d in deletes}
        return removed | {self._ground(a, binding) for a in adds}

    def successors(self, state, head_arity):
        """``{(action head, successor)}``: heads are the first ``head_arity[name]`` arguments."""
        out = set()
        for name in self.actions:
            params = self.actions[name][0]
            for binding in self.bindings(state, name):
                head = (name,) + tuple(binding[p] for p, _ in params[: head_arity[name]])
                out.add((head, self.apply(state, name, binding)))
        return out

    def goal_reached(self, state):
        positive, negative = self.goal
        return all(g in state for g in positive) and not any(g in state for g in negative)

    def validate(self, plan):
        """True when some choice of the parameters after each step's arguments executes
        ``plan`` (a list of ``(name, args...)`` tuples) from the initial state to the goal."""
        frontier = {self.init}
        for step in plan:
            name, args = step[0].lower(), tuple(str(a).lower() for a in step[1:])
            if name not in self.actions:
                return False
            frontier = {
                self.apply(state, name, binding)
                for state in frontier
                for binding in self.bindings(state, name, args)
            }
            if not frontier:
                return False
        return any(self.goal_reached(state) for state in frontier)
