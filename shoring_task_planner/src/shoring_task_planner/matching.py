"""Precondition matching in Prolog order: a reference matcher and a compiled one.

Both enumerate the bindings of an operator exactly as the thesis's
``is_subset`` (``member`` per positive precondition, in listed order, each
against the state from its head) followed by ``is_not_subset`` (the operator
is rejected when any negative item matches some atom; free variables and
``_`` in a negative item match anything). They yield the same sequence; the
compiled matcher turns each schema into nested loops over the state's
per-predicate table, which is what makes the thesis's 10^8-step searches
feasible in Python. A test checks the two against each other.
"""

from shoring_common.terms import Succ, Var


def _unwrap(arg):
    depth = 0
    while isinstance(arg, Succ):
        depth += 1
        arg = arg.arg
    return arg, depth


def _unify(pattern, atom, binding):
    """Extend ``binding`` so that ``pattern`` equals ``atom``; None when impossible."""
    if len(pattern) != len(atom) or pattern[0] != atom[0]:
        return None
    result = binding
    for arg, value in zip(pattern[1:], atom[1:]):
        arg, depth = _unwrap(arg)
        if depth:
            if type(value) is not int or value < depth:
                return None
            value -= depth
        if isinstance(arg, Var):
            if arg.name is None:
                continue
            if arg.name in result:
                if result[arg.name] != value:
                    return None
            else:
                result = dict(result)
                result[arg.name] = value
        elif arg != value:
            return None
    return result


def substitute(pattern, binding):
    """The ground atom of ``pattern`` under ``binding``."""
    out = [pattern[0]]
    for arg in pattern[1:]:
        arg, depth = _unwrap(arg)
        value = binding[arg.name] if isinstance(arg, Var) else arg
        out.append(value + depth if depth else value)
    return tuple(out)


def reference_bindings(positive, negative, state_atoms, binding=None):
    """Bindings of ``positive`` over the ordered list ``state_atoms``, with ``negative`` checked.

    A direct transcription of the Prolog: slow, but obviously right.
    """
    binding = {} if binding is None else binding
    if not positive:
        for item in negative:
            if any(_unify(item, atom, binding) is not None for atom in state_atoms):
                return
        yield binding
        return
    first, rest = positive[0], positive[1:]
    for atom in state_atoms:
        extended = _unify(first, atom, binding)
        if extended is not None:
            yield from reference_bindings(rest, negative, state_atoms, extended)


class _Emitter:
    def __init__(self, slot_of):
        self.slot_of = slot_of
        self.lines = []
        self.depth = 1
        self.bound = set()

    def emit(self, text):
        self.lines.append("    " * self.depth + text)

    def value(self, arg):
        """Python expression of a bound argument (constant, variable or succ of one)."""
        arg, depth = _unwrap(arg)
        expr = f"v_{arg.name}" if isinstance(arg, Var) else repr(arg)
        return f"({expr} + {depth})" if depth else expr

    def positive(self, index, pattern):
        ref = f"p{index}"
        self.emit(f"for {ref} in S[{self.slot_of[pattern[0]]}]:")
        self.depth += 1
        early, binds, late = [], [], []  # late checks use variables bound by this pattern
        local = set()
        for j, arg in enumerate(pattern[1:], start=1):
            item = f"{ref}[{j}]"
            base, depth = _unwrap(arg)
            if depth:
                early.append(f"type({item}) is not int or {item} < {depth}")
            if isinstance(base, Var) and base.name is None:
                continue
            if isinstance(base, Var) and base.name not in self.bound:
                binds.append(
                    f"v_{base.name} = {item} - {depth}" if depth else f"v_{base.name} = {item}"
                )
                self.bound.add(base.name)
                local.add(base.name)
                continue
            checks = late if isinstance(base, Var) and base.name in local else early
            if isinstance(base, Var):
                if depth:
                    checks.append(f"type(v_{base.name}) is not int")
                checks.append(f"{item} != {self.value(arg)}")
            else:
                checks.append(f"{item} != {base!r}")
        for checks in (early, binds, late):
            if checks is binds:
                for line in binds:
                    self.emit(line)
            elif checks:
                self.emit(f"if {' or '.join(checks)}:")
                self.emit("    continue")

    def negative(self, index, pattern):
        ref = f"n{index}"
        matches, first_seen = [], {}
        for j, arg in enumerate(pattern[1:], start=1):
            item = f"{ref}[{j}]"
            base, depth = _unwrap(arg)
            if depth:
                matches.append(f"type({item}) is int and {item} >= {depth}")
            if isinstance(base, Var) and base.name is None:
                continue
            if isinstance(base, Var) and base.name not in self.bound:
                shifted = f"({item} - {depth})" if depth else item
                if base.name in first_seen:
                    matches.append(f"{shifted} == {first_seen[base.name]}")
                else:
                    first_seen[base.name] = shifted
                continue
            if isinstance(base, Var) and depth:
                matches.append(f"type(v_{base.name}) is int")
            matches.append(f"{item} == {self.value(arg)}")
        slot = self.slot_of[pattern[0]]
        if not matches:
            self.emit(f"if not S[{slot}]:")
            self.depth += 1
            return
        self.emit(f"for {ref} in S[{slot}]:")
        self.emit(f"    if {' and '.join(matches)}:")
        self.emit("        break")
        self.emit("else:")
        self.depth += 1

    def atom(self, pattern):
        args = "".join(f", {self.value(a)}" for a in pattern[1:])
        return f"({pattern[0]!r}{args},)" if len(pattern) == 1 else f"({pattern[0]!r}{args})"


def _compile(name, positive, negative, slot_of, result_expr):
    emitter = _Emitter(slot_of)
    for i, pattern in enumerate(positive):
        emitter.positive(i, pattern)
    for i, pattern in enumerate(negative):
        emitter.negative(i, pattern)
    emitter.emit(f"yield {result_expr(emitter)}")
    source = f"def {name}(S):\n" + "\n".join(emitter.lines) + "\n"
    namespace = {}
    exec(compile(source, f"<matcher {name}>", "exec"), namespace)  # noqa: S102 - generated here
    function = namespace[name]
    function.source = source
    return function


def compile_operator(operator, slot_of):
    """A generator function ``match(table)`` yielding ``(action, deletes, adds)`` in Prolog order.

    ``deletes`` and ``adds`` are tuples of ``(slot, ground atom)``.
    """

    def result(emitter):
        head = emitter.atom(operator.head)
        dels = "".join(f"({slot_of[p[0]]}, {emitter.atom(p)}), " for p in operator.delete)
        adds = "".join(f"({slot_of[p[0]]}, {emitter.atom(p)}), " for p in operator.add)
        return f"{head}, ({dels}), ({adds})"

    safe = "".join(c if c.isalnum() else "_" for c in operator.name)
    return _compile(f"match_{safe}", operator.positive, operator.negative, slot_of, result)


def compile_condition(positive, negative, slot_of):
    """A function ``holds(table) -> bool``: does some binding satisfy the condition?"""
    generator = _compile("condition", positive, negative, slot_of, lambda emitter: "True")

    def holds(table):
        for _ in generator(table):
            return True
        return False

    holds.source = generator.source
    return holds


def compile_join(patterns):
    """A function ``join(tables)`` yielding the bindings of ``patterns``, one table per pattern.

    ``tables[i]`` is the sequence of atoms that pattern ``i`` may match (atoms of its
    predicate); no negative items. Each binding is a tuple of the values of ``names`` (the
    named variables, in order of first appearance). Grounding uses it for semi-naive
    evaluation: one pattern joined against the atoms new in a round, the others against all.
    Returns ``(join, names)``.
    """
    renamed = tuple((f"{p[0]}#{i}",) + tuple(p[1:]) for i, p in enumerate(patterns))
    slot_of = {pattern[0]: i for i, pattern in enumerate(renamed)}
    names = []
    for pattern in patterns:
        for arg in pattern[1:]:
            base, _ = _unwrap(arg)
            if isinstance(base, Var) and base.name is not None and base.name not in names:
                names.append(base.name)
    values = "".join(f"v_{n}, " for n in names)
    function = _compile("join", renamed, (), slot_of, lambda emitter: f"({values})")
    return function, tuple(names)
