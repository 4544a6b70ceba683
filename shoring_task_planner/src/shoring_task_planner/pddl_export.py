"""A problem and its domain written as PDDL: STRIPS, ``:typing``, ``:negative-preconditions``.

What the thesis's operators use beyond STRIPS is compiled away exactly:

- integers become objects ``num-0``, ``num-1``, ... of type ``num`` (a hyphen is never
  part of a name of ours, so they cannot clash), and ``succ(X)`` a fresh parameter
  ``?x_1`` with the static precondition ``(succ ?x ?x_1)``. The ``succ`` facts stop at
  the grounding's number bound (the largest number of the initial state and the goal,
  plus one), so the PDDL task reaches the same facts as the ground task;
- ``_`` in a positive precondition (some atom matches) becomes a fresh parameter;
- a negative precondition with ``_`` or an unbound variable (no atom may match) becomes
  one negative literal per reachable fact it could match, found by grounding the problem
  (a fact that is not reachable never holds, so nothing else needs excluding). That
  makes the domain file specific to its problem: its constants name the problem's objects.

Action parameters start with the variables of our action's head, in order, so a PDDL
plan step ``(putFirst a num-1 num-1 num-2 ...)`` begins with the arguments of
``putFirst(a,1,1,2)``; the parameters after them are bound by the preconditions.
"""

import itertools
import os
import re

from shoring_common.terms import Succ, Var, format_term

from .grounding import ground
from .strips import DomainError

NUM_TYPE = "num"
SUCC = "succ"
_PDDL_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")


def number_name(value):
    """The PDDL object of an integer."""
    if value < 0:
        raise DomainError(f"negative number {value} cannot be written as a PDDL object")
    return f"num-{value}"


def pddl_name(text, what):
    """``text`` if it is a PDDL name; DomainError naming ``what`` otherwise."""
    if not isinstance(text, str) or not _PDDL_NAME.match(text):
        raise DomainError(f"{what} {text!r} is not a PDDL name (a letter, then [A-Za-z0-9_-])")
    return text


def pddl_object(value):
    """The PDDL name of a constant of ours (a symbol or an integer)."""
    if isinstance(value, bool) or not isinstance(value, (str, int)):
        raise DomainError(f"{value!r} is not a constant")
    return number_name(value) if isinstance(value, int) else pddl_name(value, "constant")


def pddl_action(action):
    """A ground action of ours as the head of a PDDL plan step: ``(putFirst a num-1 ...)``."""
    return "(" + " ".join([action[0]] + [pddl_object(a) for a in action[1:]]) + ")"


class _Types:
    """The domain's type tree, and the most specific type of a value at several places."""

    def __init__(self, domain):
        self.typed = domain.arg_types is not None
        self.args = domain.arg_types or {}
        self.parents = dict(domain.type_parents or {})

    def of_arg(self, predicate, index):
        return self.args[predicate][index] if self.typed else "object"

    def ancestors(self, type_name):
        chain = [type_name]
        while chain[-1] != "object":
            chain.append(self.parents.get(chain[-1], "object"))
        return chain

    def most_specific(self, types, what):
        """The one of ``types`` below all the others; DomainError when they do not form a chain."""
        types = set(types) or {"object"}
        for candidate in types:
            if types <= set(self.ancestors(candidate)):
                return candidate
        raise DomainError(f"{what} is used as {', '.join(sorted(types))}, which no type is")


def _number_cap(problem):
    numbers = [a for atom in problem.init + problem.goal for a in atom[1:] if type(a) is int]
    return max(numbers, default=0) + 1


def _constants_of(patterns):
    for pattern in patterns:
        for index, arg in enumerate(pattern[1:]):
            if isinstance(arg, (str, int)) and not isinstance(arg, bool):
                yield pattern[0], index, arg


def _base(arg):
    depth = 0
    while isinstance(arg, Succ):
        arg, depth = arg.arg, depth + 1
    return arg, depth


class _ActionWriter:
    """One operator schema as a PDDL action."""

    def __init__(self, op, types, facts):
        self.op, self.types, self.facts = op, types, facts
        self.params = []  # PDDL variable names, in parameter order
        self.param_types = {}  # PDDL variable -> the types of the places it is used at
        self.var_of = {}  # our variable name -> PDDL variable
        self.pre = []  # literals as text
        self.succ_of = {}  # (PDDL variable, depth) -> PDDL variable of its successor
        self.anonymous = 0
        self.negative_used = False
        self.constants = set()  # symbols the action names
        head = op.head[1:]
        if any(not isinstance(a, Var) or a.name is None for a in head) or len(set(head)) != len(
            head
        ):
            raise DomainError(
                f"operator {format_term(op.head)}: the head's arguments must be distinct "
                "variables to be written as PDDL parameters"
            )
        bound = []
        for pattern in (op.head,) + op.positive:
            for arg in pattern[1:]:
                base, _ = _base(arg)
                if isinstance(base, Var) and base.name is not None and base.name not in bound:
                    bound.append(base.name)
        for name in bound:
            self._variable(name)

    def _variable(self, name):
        if name not in self.var_of:
            pddl = "?" + name.lower()
            if pddl in self.params:
                raise DomainError(
                    f"operator {self.op.name}: variables differing only in case ({name})"
                )
            self.var_of[name] = pddl
            self.params.append(pddl)
            self.param_types[pddl] = set()
        return self.var_of[name]

    def _fresh(self, type_name):
        self.anonymous += 1
        pddl = f"?any_{self.anonymous}"
        self.params.append(pddl)
        self.param_types[pddl] = {type_name}
        return pddl

    def _successor(self, pddl, depth):
        while depth:
            key = (pddl, 1)
            if key not in self.succ_of:
                successor = f"{pddl}_1"
                self.params.append(successor)
                self.param_types[successor] = {NUM_TYPE}
                self.param_types[pddl].add(NUM_TYPE)
                self.succ_of[key] = successor
                self.pre.append(f"({SUCC} {pddl} {successor})")
            pddl, depth = self.succ_of[key], depth - 1
        return pddl

    def term(self, predicate, index, arg, positive):
        base, depth = _base(arg)
        if isinstance(base, Var):
            if base.name is None:
                if not positive:
                    raise AssertionError("negative '_' is expanded before")
                return self._fresh(self.types.of_arg(predicate, index))
            pddl = self.var_of[base.name]
            if not depth:
                self.param_types[pddl].add(self.types.of_arg(predicate, index))
            return self._successor(pddl, depth)
        if depth:
            base += depth
        if isinstance(base, str):
            self.constants.add(base)
        return pddl_object(base)

    def literal(self, pattern, positive=True):
        args = [self.term(pattern[0], i, a, positive) for i, a in enumerate(pattern[1:])]
        return "(" + " ".join([pattern[0]] + args) + ")"

    def _free(self, pattern):
        for arg in pattern[1:]:
            base, _ = _base(arg)
            if isinstance(base, Var) and (base.name is None or base.name not in self.var_of):
                return True
        return False

    def negative(self, pattern):
        """Literals that together say no atom matches ``pattern``."""
        self.negative_used = True
        if not self._free(pattern):
            return ["(not " + self.literal(pattern, positive=False) + ")"]
        out = []
        for fact in self.facts.get(pattern[0], ()):
            grounded, free = [pattern[0]], {}
            for arg, value in zip(pattern[1:], fact[1:]):
                base, depth = _base(arg)
                if isinstance(base, Var) and base.name in self.var_of:
                    grounded.append(arg)  # bound: stays a parameter
                elif isinstance(base, Var):
                    named = base.name is not None
                    if depth or (named and free.setdefault(base.name, value) != value):
                        break
                    grounded.append(value)
                elif (base + depth if depth else base) != value:
                    break
                else:
                    grounded.append(value)
            else:
                text = "(not " + self.literal(tuple(grounded), positive=False) + ")"
                if text not in out:
                    out.append(text)
        return out

    def text(self, complemented=()):
        """The action; predicates in ``complemented`` have their negation as ``not-P`` atoms."""
        op = self.op
        positives = [self.literal(p) for p in op.positive]
        negatives = [lit for p in op.negative for lit in self.negative(p)]
        effects = ["(not " + self.literal(p) + ")" for p in op.delete]
        effects += [self.literal(p) for p in op.add]
        if complemented:
            negatives = [_complement(lit) for lit in negatives]
            effects += [_complement(e) for e in effects if _negated(e) in complemented]
            effects += [
                f"(not {_complement('(not ' + e + ')')})"
                for e in effects
                if not e.startswith("(not") and e[1:].split(" ")[0].rstrip(")") in complemented
            ]
        pre = positives + self.pre + negatives
        params = []
        for pddl in self.params:
            what = f"parameter {pddl} of {op.name}"
            params.append(f"{pddl} - {self.types.most_specific(self.param_types[pddl], what)}")
        lines = [f"  (:action {op.name}"]
        lines.append(f"    :parameters ({' '.join(params)})")
        lines.append("    :precondition (and")
        lines += [f"      {lit}" for lit in pre]
        lines.append("    )")
        lines.append("    :effect (and")
        lines += [f"      {lit}" for lit in effects]
        lines.append("    )")
        lines.append("  )")
        return "\n".join(lines)


def _negated(literal):
    """The predicate of ``(not (P ...))``; None for a positive literal."""
    match = re.match(r"^\(not \(([^ ()]+)", literal)
    return match.group(1) if match else None


def _complement(literal):
    """``(not (P a b))`` -> ``(not-P a b)``."""
    inner = literal[len("(not (") : -2]
    return f"(not-{inner})"


def export_problem(problem, negative_preconditions=True):
    """The PDDL text of ``problem``'s domain and of the problem: ``(domain_text, problem_text)``.

    ``negative_preconditions=False`` writes plain ``:strips :typing`` for planners that read
    no negative preconditions (pyperplan): a predicate P used negatively gets a complement
    ``not-P`` (``-`` is never part of our names), true in the initial state for every
    type-correct atom that is not, added where P is deleted and deleted where P is added.
    That is exact as long as no action deletes and adds the same atom (none of ours does:
    each such pair is kept apart by a negative precondition).

    DomainError when something cannot be written (a goal with variables, a name that is not
    a PDDL name, a variable used as two unrelated types).
    """
    domain = problem.domain
    if SUCC in domain.predicates:
        raise DomainError(
            f"domain {domain.name} has a predicate {SUCC!r}, the name PDDL export uses"
        )
    for name in domain.predicates:
        pddl_name(name, "predicate")
    for op in domain.operators:
        pddl_name(op.name, "operator")
    for atom in problem.goal + problem.goal_negative:
        if any(isinstance(a, (Var, Succ)) for a in atom[1:]):
            raise DomainError(
                f"goal {format_term(atom)} has a variable; a PDDL STRIPS goal is ground"
            )
    types = _Types(domain)
    task = ground(problem)
    facts = {}
    for fact in task.facts:
        facts.setdefault(fact[0], []).append(fact)

    writers = [_ActionWriter(op, types, facts) for op in domain.operators]
    complemented = ()
    if not negative_preconditions:
        complemented = {p[0] for op in domain.operators for p in op.negative}
        complemented |= {a[0] for a in problem.goal_negative}
    actions = [w.text(complemented) for w in writers]
    negative = not complemented and (
        any(w.negative_used for w in writers) or bool(problem.goal_negative)
    )

    cap = _number_cap(problem)
    numbers = set(range(cap + 1)) if any(w.succ_of for w in writers) else set()
    object_types, in_domain = {}, set()
    patterns = [
        p for op in domain.operators for p in op.positive + op.negative + op.delete + op.add
    ]
    problem_atoms = task.facts + problem.init + problem.goal
    for source, atoms in (("domain", patterns), ("problem", problem_atoms)):
        for predicate, index, value in _constants_of(atoms):
            if isinstance(value, int):
                numbers.add(value)
                place = types.of_arg(predicate, index)
                if place not in types.ancestors(NUM_TYPE) and types.typed:
                    raise DomainError(f"number {value} in {predicate} where a {place} belongs")
                continue
            object_types.setdefault(value, set()).add(types.of_arg(predicate, index))
            if source == "domain":
                in_domain.add(value)
    typed_objects = {
        name: types.most_specific(found, f"object {name}") for name, found in object_types.items()
    }
    for name in typed_objects:
        pddl_name(name, "object")
    for writer in writers:  # the constants of the expanded negative preconditions too
        in_domain |= writer.constants
    number_names = {n: number_name(n) for n in sorted(numbers)}

    def typed_list(names):
        by_type = {}
        for name in names:
            by_type.setdefault(typed_objects.get(name, NUM_TYPE), []).append(name)
        return [f"    {' '.join(group)} - {t}" for t, group in by_type.items()]

    requirements = [":strips", ":typing"] + ([":negative-preconditions"] if negative else [])
    domain_name = re.sub(r"[^A-Za-z0-9_-]+", "-", domain.name).strip("-")
    problem_name = re.sub(r"[^A-Za-z0-9_-]+", "-", problem.name).strip("-")
    if not problem_name[:1].isalpha():
        problem_name = "p-" + problem_name
    type_lines = [f"    {t} - {parent}" for t, parent in types.parents.items()]
    if NUM_TYPE not in types.parents:
        type_lines.append(f"    {NUM_TYPE} - object")
    predicate_lines = [
        "    ("
        + " ".join([name] + [f"?x{i} - {types.of_arg(name, i)}" for i in range(arity)])
        + ")"
        for name, arity in domain.predicates.items()
    ]
    uses_succ = any(w.succ_of for w in writers)
    if uses_succ:
        predicate_lines.append(f"    ({SUCC} ?x0 - {NUM_TYPE} ?x1 - {NUM_TYPE})")
    for name in sorted(complemented):
        args = [f"?x{i} - {types.of_arg(name, i)}" for i in range(domain.predicates[name])]
        predicate_lines.append("    (" + " ".join([f"not-{name}"] + args) + ")")
    domain_text = "\n".join(
        [
            f"; domain of problem {problem.name}, written by shoring_task_planner's pddl_export",
            f"(define (domain {domain_name})",
            f"  (:requirements {' '.join(requirements)})",
            "  (:types",
            *type_lines,
            "  )",
            "  (:constants",
            *typed_list(sorted(in_domain)),
            *([f"    {' '.join(number_names.values())} - {NUM_TYPE}"] if number_names else []),
            "  )",
            "  (:predicates",
            *predicate_lines,
            "  )",
            *actions,
            ")",
            "",
        ]
    )
    objects = sorted(set(typed_objects) - in_domain)
    init = [_ground_literal(a) for a in problem.init]
    if uses_succ:
        init += [f"({SUCC} {number_name(i)} {number_name(i + 1)})" for i in range(cap)]
    goal = [_ground_literal(a) for a in problem.goal]
    if complemented:
        init += _complement_facts(complemented, domain, types, typed_objects, numbers, problem)
        goal += [_complement(f"(not {_ground_literal(a)})") for a in problem.goal_negative]
    else:
        goal += [f"(not {_ground_literal(a)})" for a in problem.goal_negative]
    problem_text = "\n".join(
        [
            f"; problem {problem.name}, written by shoring_task_planner's pddl_export",
            f"(define (problem {problem_name})",
            f"  (:domain {domain_name})",
            "  (:objects",
            *typed_list(objects),
            "  )",
            "  (:init",
            *[f"    {a}" for a in init],
            "  )",
            "  (:goal (and",
            *[f"    {a}" for a in goal],
            "  ))",
            ")",
            "",
        ]
    )
    return domain_text, problem_text


def _complement_facts(complemented, domain, types, typed_objects, numbers, problem):
    """``not-P`` for every type-correct atom of P that the initial state does not hold."""
    present = set(problem.init)
    out = []
    for name in sorted(complemented):
        pools = []
        for i in range(domain.predicates[name]):
            want = types.of_arg(name, i)
            pool = [o for o, t in sorted(typed_objects.items()) if want in types.ancestors(t)]
            if want in types.ancestors(NUM_TYPE):
                pool += sorted(numbers)
            pools.append(pool)
        for values in itertools.product(*pools):
            if (name,) + values not in present:
                out.append(_ground_literal((f"not-{name}",) + values))
    return out


def _ground_literal(atom):
    return "(" + " ".join([atom[0]] + [pddl_object(a) for a in atom[1:]]) + ")"


def write_pddl(problem, directory, negative_preconditions=True):
    """Write ``domain.pddl`` and ``problem.pddl`` into ``directory`` (made if missing)."""
    domain_text, problem_text = export_problem(problem, negative_preconditions)
    os.makedirs(directory, exist_ok=True)
    paths = os.path.join(directory, "domain.pddl"), os.path.join(directory, "problem.pddl")
    for path, text in zip(paths, (domain_text, problem_text)):
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(text)
    return paths
