"""PDDL input: a STRIPS domain and problem (``:typing``, ``:negative-preconditions``) as a Problem.

A small reader of its own (s-expressions with line numbers); every error names the
file, the line and what is wrong, and a requirement beyond ``:strips``, ``:typing`` and
``:negative-preconditions`` is refused by name. Names are case-insensitive in PDDL and
are lower-cased.

The translation keeps PDDL's semantics on our operators:

- an action's head holds all its parameters, so a plan step names them all;
- types become static facts ``type:T(o)`` for the object's type and its ancestors
  (``:`` is never part of a PDDL name), one positive precondition per typed parameter;
  a parameter that no positive precondition binds gets ``type:object`` so that our
  negative-precondition semantics (an unbound variable matches anything) never applies;
- the domain's constants and the problem's objects are one set of objects.
"""

import re

from shoring_common.terms import Var

from .strips import Domain, DomainError, Operator, Problem

SUPPORTED_REQUIREMENTS = (":strips", ":typing", ":negative-preconditions")
TYPE_PREFIX = "type:"


class PddlError(ValueError):
    """Bad PDDL input; ``str()`` reads ``FILE:LINE: what is wrong``."""


class _Token(str):
    line = 0


_TOKEN = re.compile(r"(;[^\n]*)|(\()|(\))|([^\s();]+)|(\S)")


def _parse_sexp(text, source):
    """The nested lists of ``text``; each leaf is a ``_Token`` that knows its line."""
    stack, top = [], []
    current, line, last = top, 1, 0
    for match in _TOKEN.finditer(text):
        line += text.count("\n", last, match.start())
        last = match.start()
        comment, opening, closing, word, other = match.groups()
        if comment is not None:
            continue
        if other is not None:
            raise PddlError(f"{source}:{line}: unexpected character {other!r}")
        if opening:
            node = _List(line)
            current.append(node)
            stack.append(current)
            current = node
        elif closing:
            if not stack:
                raise PddlError(f"{source}:{line}: ')' without a matching '('")
            current = stack.pop()
        else:
            token = _Token(word.lower())
            token.line = line
            current.append(token)
    line += text.count("\n", last)
    if stack:
        raise PddlError(f"{source}:{line}: the file ends inside a '(' (a ')' is missing)")
    return top


class _List(list):
    def __init__(self, line):
        super().__init__()
        self.line = line


class _Reader:
    def __init__(self, text, source):
        self.source = source
        top = _parse_sexp(text, source)
        if len(top) != 1 or not isinstance(top[0], _List):
            raise PddlError(f"{source}:1: expected one (define ...) form")
        self.root = top[0]

    def error(self, node, what):
        return PddlError(f"{self.source}:{getattr(node, 'line', '?')}: {what}")

    def name(self, node, what):
        if not isinstance(node, _Token) or node.startswith(("?", ":")):
            raise self.error(node, f"expected {what}, got {_show(node)}")
        return str(node)

    def header(self, kind):
        root = self.root
        if len(root) < 2 or root[0] != "define" or not isinstance(root[1], _List):
            raise self.error(root, f"expected (define ({kind} NAME) ...)")
        head = root[1]
        if len(head) != 2 or head[0] != kind:
            raise self.error(head, f"expected ({kind} NAME), got {_show(head)}")
        return self.name(head[1], f"a {kind} name"), root[2:]

    def typed_list(self, items, variables):
        """``a b - t c`` -> [(name, type)]; untyped names are 'object'."""
        out, pending = [], []
        i = 0
        while i < len(items):
            item = items[i]
            if item == "-":
                if i + 1 >= len(items) or not pending:
                    raise self.error(item, "'-' must follow names and precede a type")
                type_node = items[i + 1]
                if isinstance(type_node, _List):
                    raise self.error(type_node, "(either ...) types need :typing beyond STRIPS")
                type_name = self.name(type_node, "a type")
                out += [(p, type_name) for p in pending]
                pending = []
                i += 2
                continue
            if not isinstance(item, _Token):
                raise self.error(item, f"expected a name, got {_show(item)}")
            if variables != item.startswith("?"):
                want = "a variable (?x)" if variables else "a name"
                raise self.error(item, f"expected {want}, got {item}")
            pending.append(str(item))
            i += 1
        out += [(p, "object") for p in pending]
        return out


def _show(node):
    if isinstance(node, list):
        return "(" + " ".join(_show(n) for n in node) + ")"
    return str(node)


class PddlDomain:
    """A parsed domain: types, constants, predicates and actions (still as nodes)."""

    def __init__(self, text, source):
        reader = self.reader = _Reader(text, source)
        self.source = source
        self.name, sections = reader.header("domain")
        self.requirements = {":strips"}
        self.types = {"object": None}
        self.constants = {}
        self.predicates = {}
        self.predicate_lines = {}
        self.actions = []
        for section in sections:
            if not isinstance(section, _List) or not section or not isinstance(section[0], _Token):
                raise reader.error(section, f"expected a (:section ...), got {_show(section)}")
            key = section[0]
            if key == ":requirements":
                self._requirements(section[1:])
            elif key == ":types":
                self._need(":typing", section)
                for name, parent in reader.typed_list(section[1:], False):
                    self.types[name] = parent
            elif key == ":constants":
                for name, type_name in reader.typed_list(section[1:], False):
                    self.constants[name] = type_name
            elif key == ":predicates":
                for item in section[1:]:
                    if not isinstance(item, _List) or not item:
                        raise reader.error(item, f"expected (predicate ?x ...), got {_show(item)}")
                    pred = reader.name(item[0], "a predicate name")
                    if pred in self.predicates:
                        raise reader.error(item, f"predicate {pred} is declared twice")
                    self.predicates[pred] = [t for _, t in reader.typed_list(item[1:], True)]
                    self.predicate_lines[pred] = item
            elif key == ":action":
                self.actions.append(section)
            else:
                raise reader.error(
                    section,
                    f"section {key} is not supported (STRIPS: :requirements, :types, "
                    ":constants, :predicates, :action)",
                )
        for name, parent in self.types.items():
            if parent is not None and parent not in self.types:
                raise reader.error(
                    self.reader.root, f"type {name}: parent type {parent} is not declared"
                )
        self._check_type_cycles()
        for pred, types in self.predicates.items():
            for t in types:
                self.check_type(t, self.predicate_lines[pred], f"predicate {pred}")
        for name, t in self.constants.items():
            self.check_type(t, self.reader.root, f"constant {name}")

    def _requirements(self, items):
        for item in items:
            if item not in SUPPORTED_REQUIREMENTS:
                raise self.reader.error(
                    item,
                    f"requirement {item} is not supported (supported: "
                    f"{', '.join(SUPPORTED_REQUIREMENTS)})",
                )
            self.requirements.add(str(item))

    def _need(self, requirement, node):
        if requirement not in self.requirements:
            raise self.reader.error(
                node, f"{_show(node)[:60]} needs {requirement} in :requirements"
            )

    def _check_type_cycles(self):
        for name in self.types:
            seen, current = set(), name
            while current is not None:
                if current in seen:
                    raise self.reader.error(self.reader.root, f"type {name} is its own ancestor")
                seen.add(current)
                current = self.types.get(current)

    def check_type(self, type_name, node, what):
        if type_name not in self.types:
            raise self.reader.error(node, f"{what}: type {type_name} is not declared")

    def ancestors(self, type_name):
        chain = []
        while type_name is not None:
            chain.append(type_name)
            type_name = self.types[type_name]
        return chain


def _literals(reader, node, what, allow_negative, domain):
    """A conjunction of literals -> (positive atoms, negative atoms) as token tuples."""
    if isinstance(node, _List) and not node:
        return [], []
    parts = node[1:] if isinstance(node, _List) and node and node[0] == "and" else [node]
    positive, negative = [], []
    for part in parts:
        if not isinstance(part, _List) or not part:
            raise reader.error(part, f"{what}: expected a literal, got {_show(part)}")
        head = part[0]
        if head == "not":
            if len(part) != 2 or not isinstance(part[1], _List):
                raise reader.error(part, f"{what}: (not ...) takes one atom")
            if not allow_negative:
                raise reader.error(part, f"{what}: {_show(part)} needs :negative-preconditions")
            negative.append(_atom(reader, part[1], what, domain))
        elif head in ("and", "or", "imply", "exists", "forall", "when", "=", "increase"):
            raise reader.error(part, f"{what}: ({head} ...) is not STRIPS")
        else:
            positive.append(_atom(reader, part, what, domain))
    return positive, negative


def _atom(reader, node, what, domain):
    if not isinstance(node, _List) or not node:
        raise reader.error(node, f"{what}: expected an atom, got {_show(node)}")
    pred = reader.name(node[0], "a predicate name")
    if pred in ("and", "or", "not", "=", "forall", "exists", "when"):
        raise reader.error(node, f"{what}: ({pred} ...) is not a STRIPS atom")
    if pred not in domain.predicates:
        raise reader.error(node, f"{what}: predicate {pred} is not declared")
    args = node[1:]
    if len(args) != len(domain.predicates[pred]):
        raise reader.error(
            node,
            f"{what}: {pred} takes {len(domain.predicates[pred])} arguments, "
            f"got {len(args)} in {_show(node)}",
        )
    for arg in args:
        if not isinstance(arg, _Token):
            raise reader.error(node, f"{what}: nested term in {_show(node)}")
    return (pred,) + tuple(str(a) for a in args)


def parse_domain(text, source="<domain>"):
    return PddlDomain(text, source)


def parse_problem(text, domain, source="<problem>"):
    """The problem over ``domain`` (a :class:`PddlDomain`) as our :class:`Problem`."""
    reader = _Reader(text, source)
    name, sections = reader.header("problem")
    objects = dict(domain.constants)
    init, goal, goal_negative, seen_goal = [], [], [], False
    negatives_allowed = ":negative-preconditions" in domain.requirements
    for section in sections:
        if not isinstance(section, _List) or not section:
            raise reader.error(section, f"expected a (:section ...), got {_show(section)}")
        key = section[0]
        if key == ":domain":
            if len(section) != 2 or section[1] != domain.name:
                raise reader.error(
                    section,
                    f"the problem is for domain {_show(section[1:])}, "
                    f"the domain file defines {domain.name}",
                )
        elif key == ":requirements":
            for item in section[1:]:
                if item not in SUPPORTED_REQUIREMENTS:
                    raise reader.error(item, f"requirement {item} is not supported")
        elif key == ":objects":
            for obj, type_name in reader.typed_list(section[1:], False):
                if type_name != "object":
                    if ":typing" not in domain.requirements:
                        raise reader.error(section, f"object {obj}: types need :typing")
                    if type_name not in domain.types:
                        raise reader.error(
                            section, f"object {obj}: type {type_name} is not declared"
                        )
                if obj in objects and objects[obj] != type_name:
                    raise reader.error(section, f"object {obj} is declared twice")
                objects[obj] = type_name
        elif key == ":init":
            for item in section[1:]:
                atom = _atom(reader, item, "init", domain)
                _check_args(reader, item, atom, objects, domain, {}, "init")
                init.append(atom)
        elif key == ":goal":
            if len(section) != 2:
                raise reader.error(section, "(:goal F) takes one formula")
            positive, negative = _literals(reader, section[1], "goal", negatives_allowed, domain)
            for atom in positive + negative:
                _check_args(reader, section, atom, objects, domain, {}, "goal")
            goal, goal_negative, seen_goal = positive, negative, True
        else:
            raise reader.error(
                section,
                f"section {key} is not supported (STRIPS problems: "
                ":domain, :objects, :init, :goal)",
            )
    if not seen_goal or not (goal or goal_negative):
        raise reader.error(reader.root, "the problem has no goal (a non-empty (:goal ...))")
    return _to_problem(domain, name, objects, init, goal, goal_negative, source)


def _check_args(reader, node, atom, objects, domain, params, what):
    for arg, type_name in zip(atom[1:], domain.predicates[atom[0]]):
        if arg.startswith("?"):
            if arg not in params:
                raise reader.error(node, f"{what}: variable {arg} is not a parameter")
            have = params[arg]
        elif arg in objects:
            have = objects[arg]
        else:
            raise reader.error(node, f"{what}: {arg} is not a declared object or constant")
        if type_name not in domain.ancestors(have) and type_name != "object":
            raise reader.error(node, f"{what}: {arg} is a {have}, {atom[0]} wants a {type_name}")


def _operator(domain, node, objects):
    reader = domain.reader
    if len(node) < 2:
        raise reader.error(node, "(:action NAME ...) needs a name")
    name = reader.name(node[1], "an action name")
    fields = {}
    items = node[2:]
    for i in range(0, len(items), 2):
        key = items[i]
        if key not in (":parameters", ":precondition", ":effect") or i + 1 >= len(items):
            raise reader.error(key, f"action {name}: unexpected {_show(key)}")
        fields[str(key)] = items[i + 1]
    params_node = fields.get(":parameters", _List(node.line))
    if not isinstance(params_node, _List):
        raise reader.error(node, f"action {name}: :parameters must be a list")
    params = dict(reader.typed_list(params_node, True))
    for type_name in params.values():
        domain.check_type(type_name, node, f"action {name}")
    if any(t != "object" for t in params.values()):
        domain._need(":typing", params_node)
    negatives_allowed = ":negative-preconditions" in domain.requirements
    what = f"action {name}"
    positive, negative = _literals(
        reader,
        fields.get(":precondition", _List(node.line)),
        what + " precondition",
        negatives_allowed,
        domain,
    )
    adds, deletes = _literals(
        reader, fields.get(":effect", _List(node.line)), what + " effect", True, domain
    )
    for atom in positive + negative + adds + deletes:
        _check_args(reader, node, atom, objects, domain, params, what)

    # Our matchers are compiled to Python, so a variable's name must be an identifier.
    names = {p: f"V{i}_{re.sub(r'[^a-z0-9_]', '_', p[1:])}" for i, p in enumerate(params)}

    def term(arg):
        return Var(names[arg]) if arg.startswith("?") else arg

    def pattern(atom):
        return (atom[0],) + tuple(term(a) for a in atom[1:])

    bound = {a for atom in positive for a in atom[1:] if a.startswith("?")}
    typing = []
    for param, type_name in params.items():
        if type_name != "object" or param not in bound:
            typing.append((TYPE_PREFIX + type_name, Var(names[param])))
    return Operator(
        head=(name,) + tuple(Var(names[p]) for p in params),
        positive=tuple(pattern(a) for a in positive) + tuple(typing),
        negative=tuple(pattern(a) for a in negative),
        delete=tuple(pattern(a) for a in deletes),
        add=tuple(pattern(a) for a in adds),
    )


def _to_problem(domain, name, objects, init, goal, goal_negative, source):
    operators = tuple(_operator(domain, node, objects) for node in domain.actions)
    names = [op.name for op in operators]
    duplicate = next((n for n in names if names.count(n) > 1), None)
    if duplicate:
        raise PddlError(f"{domain.source}: action {duplicate} is defined twice")
    predicates = {pred: len(types) for pred, types in domain.predicates.items()}
    predicates.update({TYPE_PREFIX + t: 1 for t in domain.types})
    type_facts = []
    for obj, type_name in objects.items():
        type_facts += [(TYPE_PREFIX + t, obj) for t in domain.ancestors(type_name)]
    used = {p[0] for op in operators for p in op.positive}
    type_facts = [f for f in type_facts if f[0] in used]
    try:
        ours = Domain(name=domain.name, operators=operators, predicates=predicates)
        return Problem(
            name=name,
            domain=ours,
            init=tuple(dict.fromkeys(init + type_facts)),
            goal=tuple(goal),
            goal_negative=tuple(goal_negative),
            length_bound=None,
        )
    except DomainError as error:
        raise PddlError(f"{source}: {error}") from None


def load_pddl(domain_path, problem_path):
    """Read and translate a domain and problem file; PddlError (or OSError) when they are bad."""
    domain = parse_domain(_read(domain_path), domain_path)
    return parse_problem(_read(problem_path), domain, problem_path)


def _read(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return stream.read()
    except OSError as error:
        raise PddlError(f"{path}: cannot read: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise PddlError(f"{path}: not UTF-8 text: {error}") from None
