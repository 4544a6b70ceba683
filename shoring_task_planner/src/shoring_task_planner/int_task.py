"""The ground task with facts as bits and states as Python ints, for the heuristic searches.

A state is an int whose bit ``i`` says whether fact ``i`` holds. An operator is applicable
when ``state & pre == pre``, no bit of ``neg`` is set and every ``any`` mask meets the
state; applying it is ``(state & ~delete) | add``. Successors come from an index of the
operators by one of their precondition facts, so an expansion tests only the operators
whose index fact holds.

Grounding is a relaxed reachability analysis as in Fast Downward's and pyperplan's
translators, with one step that keeps the operator count down: only the variables of an
operator's effects (its delete and add lists) are enumerated. The others do not change
what the operator does, only whether it applies and what the action is called:

- a variable in a single positive precondition and no negative one (``B`` of
  ``putParallel(A,B,LEVEL,POS,DIR)``, ``DIR`` there too) becomes a set of alternatives, as
  ``_`` does; the action takes its value from the first fact of the state that meets the
  set (the "witness");
- the remaining ones (``PRE_LEV`` of ``putFirst``: in ``done``, ``constructing`` and a
  negative precondition) form groups whose ground instances are alternative
  (pre, neg) pairs of which one must hold; the action takes the first that holds.

So the successor states are exactly those of :mod:`grounding` (one ground operator per
binding of all variables; a test compares them on random walks), with 20 times fewer
operators for a 10-level tower (1,780 instead of 27,950).

Symmetry: constants that no operator, goal or verifier tells apart (the blocks of a
shoring problem: every block of the heap looks alike) are interchangeable. Their facts
are laid out in equal bit blocks, one per object, so that :meth:`IntTask.canonical` can
sort the blocks and return the one state of each orbit; see ``search/best_first.py`` for
why searching the orbits keeps plans optimal.
"""

import random
import time

from shoring_common.terms import Var

from .grounding import _is_ground, _partial
from .matching import _unify, _unwrap, compile_join
from .strips import State

ANY = Var(None)


def _names(pattern):
    found = []
    for arg in pattern[1:]:
        base, _ = _unwrap(arg)
        if isinstance(base, Var) and base.name is not None and base.name not in found:
            found.append(base.name)
    return found


def _project(pattern, keep):
    """``pattern`` with every named variable outside ``keep`` made anonymous."""
    out = [pattern[0]]
    for arg in pattern[1:]:
        base, _ = _unwrap(arg)
        out.append(ANY if isinstance(base, Var) and base.name not in keep else arg)
    return tuple(out)


def _bits(mask):
    """The set bits of ``mask``, lowest first."""
    out = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out


def _instantiator(pattern, bound):
    """A function ``binding -> atom`` for ``pattern``: the variables in ``bound`` replaced by
    their values (plus their ``succ`` depth), every other variable made ``_``; and whether
    the atom is ground."""
    head, parts = pattern[0], []
    for arg in pattern[1:]:
        base, depth = _unwrap(arg)
        if isinstance(base, Var) and base.name in bound:
            parts.append((base.name, depth))
        else:
            parts.append((None, ANY if isinstance(base, Var) else arg))

    def build(binding):
        return (head,) + tuple(
            value if name is None else binding[name] + value if value else binding[name]
            for name, value in parts
        )

    return build, all(name is not None or value != ANY for name, value in parts)


class Alternative:
    """One ground instance of a variable group: ``pre`` and ``any`` must hold, ``neg`` not."""

    __slots__ = ("pre", "neg", "any", "parts", "binding")

    def __init__(self, pre, neg, any_masks, parts, binding):
        self.pre, self.neg, self.any, self.parts, self.binding = pre, neg, any_masks, parts, binding

    def holds(self, state):
        return (
            state & self.pre == self.pre
            and not state & self.neg
            and all(state & m for m in self.any)
        )


class _Node:
    """A node of the successor generator: operators whose facts are the path to it."""

    __slots__ = ("mask", "children", "ops")

    def __init__(self):
        self.mask, self.children, self.ops = 0, {}, []


class IntOperator:
    """A ground operator over bit masks. ``conditions`` are its positive preconditions as
    masks (one bit, or a set of alternatives), in the schema's order, for the relaxation."""

    __slots__ = (
        "index",
        "name",
        "pre",
        "neg",
        "any",
        "groups",
        "delete",
        "keep",
        "add",
        "head",
        "conditions",
        "task",
        "object",
    )

    def applicable(self, state):
        return (
            state & self.pre == self.pre
            and not state & self.neg
            and all(state & m for m in self.any)
            and all(any(alt.holds(state) for alt in group) for group in self.groups)
        )

    def apply(self, state):
        return (state & self.keep) | self.add

    def action(self, state):
        """The ground action of this operator in ``state`` (witnesses bound from the state)."""
        facts = self.task.facts
        out = [self.name]
        chosen = [next(a for a in g if a.holds(state)) for g in self.groups] if self.groups else ()
        for kind, a, b, depth in self.head:
            if kind == "c":
                out.append(a)
            elif kind == "w":
                low = state & self.any[a]
                value = facts[(low & -low).bit_length() - 1][b]
                out.append(value - depth if depth else value)
            else:
                out.append(chosen[a].binding[b])
        return tuple(out)

    def __repr__(self):
        return f"IntOperator({self.name}#{self.index})"


class _Schema:
    """How one operator schema is ground: which variables are enumerated, which are sets."""

    def __init__(self, op):
        self.op = op
        effect = set()
        for pattern in op.delete + op.add:
            effect.update(_names(pattern))
        self.effect = effect
        pos_count, neg_names = {}, set()
        for pattern in op.positive:
            for name in _names(pattern):
                pos_count[name] = pos_count.get(name, 0) + 1
        for pattern in op.negative:
            neg_names.update(_names(pattern))
        other = set(pos_count) - effect
        grouped = {n for n in other if pos_count[n] > 1 or n in neg_names}
        changed = True
        while changed:  # a set variable sharing a precondition with a group joins it
            changed = False
            for pattern in op.positive:
                names = set(_names(pattern))
                if names & grouped and (names & other) - grouped:
                    grouped |= names & other
                    changed = True
        # Connected components of the grouped variables.
        components = []
        for pattern in op.positive + op.negative:
            names = set(_names(pattern)) & grouped
            if not names:
                continue
            touching = [c for c in components if c & names]
            merged = names.union(*touching)
            components = [c for c in components if not c & names] + [merged]
        self.components = [frozenset(c) for c in components]
        self.grouped = grouped

        def component_of(pattern):
            names = set(_names(pattern))
            return next((i for i, c in enumerate(self.components) if c & names), None)

        self.roles = [component_of(p) for p in op.positive]
        self.neg_roles = [component_of(p) for p in op.negative]
        self.comp_positive = [
            [p for p, r in zip(op.positive, self.roles) if r == i]
            for i in range(len(self.components))
        ]
        self.comp_negative = [
            [p for p, r in zip(op.negative, self.neg_roles) if r == i]
            for i in range(len(self.components))
        ]
        # The enumerated join: positive preconditions over the effect variables only.
        projected = [_project(p, effect) for p in op.positive]
        named = [p for p in projected if _names(p)]
        self.anonymous = [p for p in projected if not _names(p)]
        # Join only over the preconditions that bind a variable first; one with ``_`` whose
        # variables are bound already is a test (a join over it would repeat each binding
        # once per matching fact).
        exact = [p for p in named if ANY not in p[1:]]
        covered = {n for p in exact for n in _names(p)}
        self.named, self.checks = list(exact), []
        for p in named:
            if p in exact:
                continue
            if set(_names(p)) <= covered:
                self.checks.append(p)
            else:
                self.named.append(p)
                covered.update(_names(p))
        unbound = effect - covered
        if unbound:
            raise ValueError(
                f"operator {op.name}: variable {sorted(unbound)[0]} of its effects is in no "
                "positive precondition"
            )
        self.join, self.join_names = compile_join(self.named) if self.named else (None, ())

        self.inst = {
            pattern: _instantiator(pattern, effect)
            for pattern in op.positive + op.negative + op.delete + op.add
        }

    def component_index(self, name):
        return next(i for i, c in enumerate(self.components) if name in c)


class _Resolver:
    """Masks of the reachable facts that match a pattern (cached)."""

    def __init__(self, facts_by_pred, bit):
        self.facts_by_pred = facts_by_pred
        self.bit = bit
        self.cache = {}
        self.tables = {}  # (predicate, positions of constants) -> constants -> mask

    def __call__(self, pattern):
        """``pattern``: constants and ``_`` only (no named variable, no ``succ``)."""
        mask = self.cache.get(pattern)
        if mask is None:
            index = self.bit.get(pattern)
            if index is not None:
                return 1 << index
            fixed = tuple(i for i, a in enumerate(pattern) if i and a != ANY)
            table = self.tables.get((pattern[0], fixed))
            if table is None:
                table = self.tables[(pattern[0], fixed)] = {}
                for atom in self.facts_by_pred.get(pattern[0], ()):
                    key = tuple(atom[i] for i in fixed)
                    table[key] = table.get(key, 0) | 1 << self.bit[atom]
            mask = self.cache[pattern] = table.get(tuple(pattern[i] for i in fixed), 0)
        return mask


def _reachable(problem, schemas, number_cap):
    """The facts of the relaxed reachability analysis (negative preconditions ignored),
    semi-naively: each round joins one precondition with the facts new in the last round."""
    predicates = problem.domain.predicates
    by_pred = {name: [] for name in predicates}
    known = set()
    delta = {name: [] for name in predicates}
    for atom in problem.init:
        if atom not in known:
            known.add(atom)
            by_pred[atom[0]].append(atom)
            delta[atom[0]].append(atom)
    old = {name: () for name in predicates}
    enabled = [not s.anonymous for s in schemas]
    seen = [set() for _ in schemas]  # a projected join repeats bindings: one per witness

    def matches_any(pattern, atoms):
        return any(_unify(pattern, atom, {}) is not None for atom in atoms)

    projections = {}  # (predicate, positions of constants) -> the constants of known atoms

    def holds(pattern):
        """Whether a known atom matches ``pattern`` (constants and ``_`` only)."""
        fixed = tuple(i for i, a in enumerate(pattern) if i and a != ANY)
        table = projections.get((pattern[0], fixed))
        if table is None:
            table = projections[(pattern[0], fixed)] = {
                tuple(atom[i] for i in fixed) for atom in known if atom[0] == pattern[0]
            }
        return tuple(pattern[i] for i in fixed) in table

    while any(delta.values()):
        full = {name: tuple(atoms) for name, atoms in by_pred.items()}

        new_atoms = []
        for s_index, schema in enumerate(schemas):
            newly = False
            if not enabled[s_index]:
                if not all(matches_any(p, full[p[0]]) for p in schema.anonymous):
                    continue
                enabled[s_index] = newly = True
            named = schema.named
            # A test that newly holds may admit bindings it turned down: join everything again.
            newly = newly or any(delta[p[0]] for p in schema.checks)
            if not named:
                runs = [()] if newly else []
            elif newly:
                runs = [tuple(full[p[0]] for p in named)]
            else:
                runs = [
                    tuple(
                        old[p[0]] if j < i else delta[p[0]] if j == i else full[p[0]]
                        for j, p in enumerate(named)
                    )
                    for i in range(len(named))
                    if delta[named[i][0]]
                ]
            done = seen[s_index]
            for tables in runs:
                for values in schema.join(tables) if named else [()]:
                    if values in done:
                        continue
                    binding = dict(zip(schema.join_names, values))
                    if not all(holds(_partial(p, binding)) for p in schema.checks):
                        continue
                    done.add(values)
                    for pattern in schema.op.add:
                        atom = _partial(pattern, binding)
                        if atom in known or any(
                            type(a) is int and a > number_cap for a in atom[1:]
                        ):
                            continue
                        known.add(atom)
                        new_atoms.append(atom)
                        for (pred, fixed), table in projections.items():
                            if pred == atom[0]:
                                table.add(tuple(atom[i] for i in fixed))
        old = full
        delta = {name: [] for name in predicates}
        for atom in new_atoms:
            by_pred[atom[0]].append(atom)
            delta[atom[0]].append(atom)
    return by_pred


def _constants(patterns):
    found = set()
    for pattern in patterns:
        for arg in pattern[1:]:
            base, _ = _unwrap(arg)
            if not isinstance(base, Var):
                found.add(base)
    return found


def _swap(atoms, a, b):
    return {tuple(b if x == a else a if x == b else x for x in atom) for atom in atoms}


def symmetry_classes(problem, facts):
    """Classes of interchangeable constants: swapping two of a class maps the initial state,
    the goal and the operators (which name neither) onto themselves. Integers are never
    interchangeable (``succ`` orders them). A class is kept only when no fact names two
    objects of the classes kept, so that an object's facts alone describe it."""
    named = set()
    for op in problem.domain.operators:
        named |= _constants((op.head,) + op.positive + op.negative + op.delete + op.add)
    named |= _constants(problem.goal + problem.goal_negative)
    init = set(problem.init)
    goal, goal_negative = set(problem.goal), set(problem.goal_negative)
    candidates = []
    for atom in problem.init:
        for value in atom[1:]:
            if type(value) is str and value not in named and value not in candidates:
                candidates.append(value)
    classes = []
    for value in candidates:
        for members in classes:
            rep = members[0]
            if (
                _swap(init, rep, value) == init
                and _swap(goal, rep, value) == goal
                and _swap(goal_negative, rep, value) == goal_negative
            ):
                members.append(value)
                break
        else:
            classes.append([value])
    kept, owner = [], {}
    for members in (c for c in classes if len(c) > 1):
        member_set = set(members)
        shapes = {}
        for fact in facts:
            for i, x in enumerate(fact):
                if i and x in member_set:
                    shapes.setdefault(x, set()).add((i, fact[:i] + fact[i + 1 :]))
        if len({frozenset(v) for v in shapes.values()}) > 1 or len(shapes) < len(members):
            continue  # the reachable facts are not symmetric (cannot happen when init is)
        clash = any(sum(1 for x in fact[1:] if x in member_set or x in owner) > 1 for fact in facts)
        if not clash:
            kept.append(tuple(members))
            owner.update(dict.fromkeys(members, len(kept) - 1))
    return kept


class IntTask:
    """A problem as a ground task over int states; see the module text. ``symmetric``:
    look for interchangeable objects (off when the verifier tells them apart)."""

    def __init__(self, problem, symmetric=True):
        began = time.perf_counter()
        self.problem = problem
        self.name = problem.name
        numbers = [a for atom in problem.init + problem.goal for a in atom[1:] if type(a) is int]
        # Numbers above the largest one of the problem plus one are not ground: succ(LEVEL)
        # would make the reachable set infinite, and no plan needs a level above the goal's.
        number_cap = max(numbers, default=0) + 1
        schemas = [_Schema(op) for op in problem.domain.operators]
        by_pred = _reachable(problem, schemas, number_cap)
        reference_order = [a for atoms in by_pred.values() for a in atoms]
        self.classes = symmetry_classes(problem, reference_order) if symmetric else []
        self._layout(reference_order)
        self.order_rank = {fact: i for i, fact in enumerate(reference_order)}
        resolve = _Resolver(by_pred, self.bit)
        self.initial = self.mask(problem.init)
        goal_vars = {}
        for pattern in problem.goal:
            for name in _names(pattern):
                goal_vars.setdefault(name, []).append(pattern)
        shared = [name for name, patterns in goal_vars.items() if len(patterns) > 1]
        if shared:
            raise ValueError(
                f"problem {problem.name}: goal variable {shared[0]} is shared by several goal "
                "atoms; the heuristic searches need goal atoms that are independent"
            )
        self.goal_masks = tuple(resolve(_project(p, ())) for p in problem.goal)
        self.goal_negative = 0
        for pattern in problem.goal_negative:
            self.goal_negative |= resolve(_project(pattern, ()))
        self.operators = []
        self.single_object = True  # no operator names two interchangeable objects
        group_cache = {}
        for schema in schemas:
            self._ground_schema(schema, by_pred, resolve, number_cap, group_cache)
        self.operators = tuple(self.operators)
        self._build_generator()
        self._learn_generator()
        self.seconds = time.perf_counter() - began

    # -- facts ------------------------------------------------------------------------

    def _layout(self, reference_order):
        """Bit positions: facts of no class first, then per class one equal block per object
        (the same template at the same offset), so a canonical state is a sort of blocks."""
        member = self._member = {}
        for c_index, members in enumerate(self.classes):
            for o_index, value in enumerate(members):
                member[value] = (c_index, o_index)
        plain, templates = [], [dict() for _ in self.classes]
        placed = {}
        for fact in reference_order:
            hit = next(((i, x) for i, x in enumerate(fact) if i and x in member), None)
            if hit is None:
                plain.append(fact)
                continue
            arg, value = hit
            c_index, o_index = member[value]
            template = fact[:arg] + (None,) + fact[arg + 1 :]
            t_index = templates[c_index].setdefault((template, arg), len(templates[c_index]))
            placed[fact] = (c_index, o_index, t_index)
        facts = list(plain)
        self.symmetry = []  # (base bit, block width, objects, block mask, mask clearing all)
        offsets = []
        for c_index, members in enumerate(self.classes):
            width = len(templates[c_index])
            base = len(facts)
            offsets.append(base)
            slots = [None] * (width * len(members))
            for (template, arg), t_index in templates[c_index].items():
                for o_index, value in enumerate(members):
                    fact = template[:arg] + (value,) + template[arg + 1 :]
                    slots[o_index * width + t_index] = fact
            facts.extend(slots)
            block = (1 << width) - 1
            self.symmetry.append((base, width, len(members), block))
        self.facts = tuple(facts)
        self.bit = {fact: i for i, fact in enumerate(facts) if fact is not None}
        clear = (1 << len(facts)) - 1
        for base, width, count, _ in self.symmetry:
            clear &= ~(((1 << (width * count)) - 1) << base)
        self._clear = clear

    def mask(self, atoms):
        out = 0
        for atom in atoms:
            out |= 1 << self.bit[atom]
        return out

    def atoms(self, state):
        """The facts of ``state`` in the order of the reference grounding."""
        return sorted((self.facts[i] for i in _bits(state)), key=self.order_rank.__getitem__)

    def to_state(self, state):
        """The :class:`~shoring_task_planner.strips.State` a verifier is given for ``state``."""
        return State.from_atoms(self.problem.domain, self.atoms(state))

    def canonical(self, state):
        """The representative of ``state``'s orbit: each class's object blocks sorted."""
        if not self.symmetry:
            return state
        out = state & self._clear
        for base, width, count, block in self.symmetry:
            chunk = state >> base
            sigs = sorted([(chunk >> (i * width)) & block for i in range(count)])
            value = 0
            for sig in sigs:
                value = (value << width) | sig
            out |= value << base
        return out

    def goal_reached(self, state):
        return not state & self.goal_negative and all(state & m for m in self.goal_masks)

    # -- operators ----------------------------------------------------------------------

    def _ground_schema(self, schema, by_pred, resolve, number_cap, group_cache):
        op = schema.op
        if any(not resolve(p) for p in schema.anonymous):
            return
        tables = tuple(tuple(by_pred[p[0]]) for p in schema.named)
        groups_by = [[] for _ in schema.components]
        for c_index, patterns in enumerate(schema.comp_positive):
            if patterns:
                join, names = compile_join(patterns)
                groups_by[c_index] = [
                    dict(zip(names, values))
                    for values in join(tuple(tuple(by_pred[p[0]]) for p in patterns))
                ]
        comp_params = [
            sorted(
                {n for p in schema.comp_positive[i] + schema.comp_negative[i] for n in _names(p)}
                & schema.effect
            )
            for i in range(len(schema.components))
        ]
        for values in schema.join(tables) if schema.named else [()]:
            binding = dict(zip(schema.join_names, values))
            if not all(resolve(_partial(p, binding)) for p in schema.checks):
                continue
            add = [schema.inst[p][0](binding) for p in op.add]
            if any(type(a) is int and a > number_cap for atom in add for a in atom[1:]):
                continue
            self._ground_one(schema, binding, add, resolve, groups_by, comp_params, group_cache)

    def _ground_one(self, schema, binding, add, resolve, groups_by, comp_params, group_cache):
        op = schema.op
        effect = schema.effect
        inst = schema.inst
        neg = 0
        for pattern, role in zip(op.negative, schema.neg_roles):
            if role is None:
                neg |= resolve(inst[pattern][0](binding))
        pre, any_masks, conditions, witness_of = 0, [], [], {}
        for pattern, role in zip(op.positive, schema.roles):
            if role is not None:
                conditions.append(None)  # the union over the group's alternatives, below
                continue
            build, is_ground = inst[pattern]
            mask = resolve(build(binding))
            if is_ground:
                if not mask:
                    return
                pre |= mask
            else:
                mask &= ~neg
                if not mask:
                    return
                for arg_index, arg in enumerate(pattern[1:], start=1):
                    base, depth = _unwrap(arg)
                    if isinstance(base, Var) and base.name not in effect and base.name:
                        witness_of[base.name] = (len(any_masks), arg_index, depth)
                any_masks.append(mask)
            conditions.append(mask)
        if pre & neg:
            return
        groups = []
        for c_index in range(len(schema.components)):
            key = (id(schema), c_index, tuple(binding[n] for n in comp_params[c_index]))
            group = group_cache.get(key)
            if group is None:
                group = group_cache[key] = self._group(
                    schema, c_index, binding, resolve, groups_by[c_index]
                )
            group = tuple(a for a in group if not a.pre & neg)
            if not group:
                return
            groups.append(group)
        for position, item in enumerate(conditions):
            if item is not None:
                continue
            c_index = schema.roles[position]
            j = schema.comp_positive[c_index].index(op.positive[position])
            union = 0
            for alt in groups[c_index]:
                union |= alt.parts[j]
            conditions[position] = union
        head = []
        for arg in op.head[1:]:
            base, depth = _unwrap(arg)
            if not isinstance(base, Var):
                head.append(("c", base, 0, 0))
            elif base.name in effect:
                value = binding[base.name]
                head.append(("c", value + depth if depth else value, 0, 0))
            elif base.name in witness_of:
                k, arg_index, w_depth = witness_of[base.name]
                head.append(("w", k, arg_index, w_depth - depth))
            else:
                head.append(("g", schema.component_index(base.name), base.name, 0))
        operator = IntOperator()
        operator.index = len(self.operators)
        operator.name = op.name
        operator.pre, operator.neg = pre, neg
        operator.any, operator.groups = tuple(any_masks), tuple(groups)
        operator.delete = self.mask_existing(inst[p][0](binding) for p in op.delete)
        operator.keep = ~operator.delete
        operator.add = self.mask(add)
        operator.head = tuple(head)
        operator.conditions = tuple(conditions)
        operator.task = self
        objects = [self._member[v] for v in binding.values() if v in self._member]
        operator.object = objects[0] if len(objects) == 1 else None
        if len(objects) > 1:
            self.single_object = False
        self.operators.append(operator)

    def mask_existing(self, atoms):
        """The mask of the atoms that are facts (a delete of an unreachable atom is void)."""
        out = 0
        for atom in atoms:
            index = self.bit.get(atom)
            if index is not None:
                out |= 1 << index
        return out

    def _group(self, schema, c_index, binding, resolve, instances):
        out = []
        positive = schema.comp_positive[c_index]
        for instance in instances:
            if any(n in binding and binding[n] != v for n, v in instance.items()):
                continue
            full = {**binding, **instance}
            neg = 0
            for pattern in schema.comp_negative[c_index]:
                neg |= resolve(_project(_partial(pattern, full), ()))
            parts, pre, any_masks = [], 0, []
            for pattern in positive:
                atom = _project(_partial(pattern, full), ())
                mask = resolve(atom)
                if not _is_ground(atom):
                    mask &= ~neg
                    any_masks.append(mask)
                else:
                    pre |= mask
                parts.append(mask)
            if any(not m for m in parts) or pre & neg:
                continue
            own = {n: v for n, v in instance.items() if n in schema.components[c_index]}
            out.append(Alternative(pre, neg, tuple(any_masks), tuple(parts), own))
        return tuple(out)

    def _build_generator(self, rate=None):
        """The successor generator: a trie over the operators' ground precondition facts,
        the rarest first (``rate``: fact -> how often such facts held on sample walks); an
        expansion descends only into true facts, so it tests only operators whose facts
        all hold."""
        if rate is None:
            rate = {f: 1.0 for f in _bits(self.initial)}
        root = _Node()
        for op in self.operators:
            node = root
            for fact in sorted(_bits(op.pre), key=lambda f: (rate.get(f, 0.0), f)):
                child = node.children.get(fact)
                if child is None:
                    child = node.children[fact] = _Node()
                    node.mask |= 1 << fact
                node = child
            node.ops.append(op)
        self._root = root

    def _learn_generator(self, walks=8, length=60):
        """Rebuild the generator from how often facts of each kind (a predicate with its
        numbers and interchangeable objects left open) hold on a few random walks; seeded,
        so the order of successors is the same on every run."""
        rng = random.Random(0)
        kind_of = [
            None
            if fact is None
            else (fact[0],)
            + tuple(None if type(a) is int or a in self._member else a for a in fact[1:])
            for fact in self.facts
        ]
        seen, size = {}, {}
        for kind in kind_of:
            size[kind] = size.get(kind, 0) + 1
        samples = 0
        for _ in range(walks):
            state = self.initial
            for _ in range(length):
                samples += 1
                for f in _bits(state):
                    seen[kind_of[f]] = seen.get(kind_of[f], 0) + 1
                ops = self.applicable(state)
                if not ops:
                    break
                state = rng.choice(ops).apply(state)
        rate = {
            f: seen.get(kind, 0) / (samples * size[kind])
            for f, kind in enumerate(kind_of)
            if kind is not None
        }
        self._build_generator(rate)

    def applicable(self, state, skip=()):
        """The operators applicable in ``state``, in grounding order (``skip``: objects
        whose operators need not be tested)."""
        found = []
        stack = [self._root]
        while stack:
            node = stack.pop()
            for op in node.ops:
                if op.object in skip:
                    continue
                if (
                    not state & op.neg
                    and all(state & m for m in op.any)
                    and (not op.groups or all(any(a.holds(state) for a in g) for g in op.groups))
                ):
                    found.append(op)
            mask = state & node.mask
            children = node.children
            while mask:
                low = mask & -mask
                stack.append(children[low.bit_length() - 1])
                mask ^= low
        found.sort(key=lambda op: op.index)
        return found

    def twins(self, state):
        """The interchangeable objects whose facts in ``state`` are those of an earlier
        object of their class, as (class, object) pairs."""
        shadowed = set()
        for c_index, (base, width, count, block) in enumerate(self.symmetry):
            chunk = state >> base
            first = set()
            for i in range(count):
                sig = (chunk >> (i * width)) & block
                if sig in first:
                    shadowed.add((c_index, i))
                else:
                    first.add(sig)
        return shadowed

    def object_mask(self, c_index, o_index):
        """The facts of object ``o_index`` of class ``c_index``."""
        base, width, _, block = self.symmetry[c_index]
        return block << (base + o_index * width)

    def expansion_ops(self, state):
        """The operators applicable in ``state`` less those symmetric to one kept: an
        operator whose only interchangeable object ``o`` (of its effect variables) has
        the same facts in ``state`` as an earlier object ``o'`` of its class is the image
        of the operator with ``o'`` under the swap of ``o`` and ``o'``, which leaves
        ``state`` unchanged; their successors lie in one orbit."""
        if not self.symmetry:
            return self.applicable(state)
        shadowed = self.twins(state)
        return [op for op in self.applicable(state, shadowed) if op.object not in shadowed]
