"""Problem files (YAML): loading and validation with errors that name the file, line and key.

Schema (docs in ../../README.md, examples in ../../problems/)::

    name: shoring_table6_1_variant4        # optional, default: the file name
    description: free text                 # optional
    domain: shoring | logistics            # required
    length_bound: auto | N                 # the literal Max of listing 5.19
                                           # (shoring: auto = 4N + N/k; logistics: required)
    tower:                                 # shoring only, required there
      blocks: [a, b, c, d]                 #   unique lower-case names
      height: 2                            #   levels of the goal tower, >= 1
      blocks_per_level: 2                  #   k: 2 shoring tower, 3 Jenga tower
      robot_positions: 4                   #   manipulation positions around the tower
      grab_positions: 2                    #   robot positions per block at the heap
      robot_start: position(tower,n,1)     #   where the robot starts
    init: [atom, ...]                      # logistics: required; shoring: replaces the
                                           # generated state of listings 5.1-5.4
    goal: [atom, ...]                      # logistics only: atoms that must hold
"""

import os

from shoring_common.terms import TermSyntaxError, format_term, parse_atom
from shoring_common.yamldoc import YamlDocument, YamlFileError, read_text

from .domains import logistics, shoring
from .strips import DomainError, Problem


class ProblemFileError(YamlFileError):
    """Bad problem input; ``str()`` reads ``FILE:LINE: key 'K': what is wrong``."""


class _Document(YamlDocument):
    def __init__(self, text, source):
        super().__init__(text, source, ProblemFileError)

    def atoms(self, path, domain):
        items = self.get(path)
        if not isinstance(items, list) or not items:
            raise self.error(path, "must be a non-empty list of atoms such as block(a,heap,0,0)")
        atoms = []
        for i, text in enumerate(items):
            item_path = tuple(path) + (i,)
            if not isinstance(text, str):
                raise self.error(item_path, f"must be an atom written as text, got {text!r}")
            try:
                atom = parse_atom(text)
                domain.check_atom(atom, "atom")
            except (TermSyntaxError, DomainError) as error:
                hint = ""
                if text.count("(") != text.count(")"):
                    hint = (
                        " (YAML splits a [flow, list] at commas: write one atom per line"
                        " as '- atom', or quote it)"
                    )
                raise self.error(item_path, f"{error}{hint}") from None
            atoms.append(atom)
        return tuple(atoms)


# Sizes that keep the compiled problem small; a tower to a 3 m ceiling needs 30 levels.
MAX_LEVELS = 200
MAX_PER_LEVEL = 16
MAX_POSITIONS = 64
MAX_LENGTH_BOUND = 100_000

TOP_KEYS = {"name", "description", "domain", "length_bound", "tower", "init", "goal"}
TOWER_KEYS = {
    "blocks",
    "height",
    "blocks_per_level",
    "robot_positions",
    "grab_positions",
    "robot_start",
}


def _name_list(doc, path):
    names = doc.get(path)
    if not isinstance(names, list) or not names:
        raise doc.error(path, "must be a non-empty list of block names")
    seen = set()
    for i, name in enumerate(names):
        if not isinstance(name, str) or not name[:1].islower() or not name.isidentifier():
            raise doc.error(
                tuple(path) + (i,), f"block name must be a lower-case identifier, got {name!r}"
            )
        if name in seen:
            raise doc.error(tuple(path) + (i,), f"block {name!r} is named twice")
        seen.add(name)
    return tuple(names)


def _length_bound(doc, required):
    value = doc.get(("length_bound",), required=required, default="auto")
    if value == "auto" and not required:
        return None
    return doc.integer(("length_bound",), 0, maximum=MAX_LENGTH_BOUND)


def _shoring(doc, name):
    doc.check_keys(("tower",), TOWER_KEYS)
    if doc.get(("goal",), required=False) is not None:
        raise doc.error(("goal",), "a shoring goal is given by tower.height, not by atoms")
    blocks = _name_list(doc, ("tower", "blocks"))
    height = doc.integer(("tower", "height"), 1, maximum=MAX_LEVELS)
    per_level = doc.integer(("tower", "blocks_per_level"), 1, False, 2, MAX_PER_LEVEL)
    positions = doc.integer(("tower", "robot_positions"), 1, False, 2 * per_level, MAX_POSITIONS)
    grab = doc.integer(("tower", "grab_positions"), 1, False, 2, MAX_POSITIONS)
    start_text = doc.get(("tower", "robot_start"), required=False, default="position(tower,n,1)")
    try:
        start = shoring.parse_robot_start(str(start_text))
    except (TermSyntaxError, ValueError) as error:
        raise doc.error(("tower", "robot_start"), str(error)) from None
    # Only a place the problem has is a start; any other leaves the robot nowhere it can be.
    places = {("tower", "n", i) for i in range(1, positions + 1)}
    places |= {("heap", b, i) for b in blocks for i in range(1, grab + 1)}
    if tuple(start[1:]) not in places:
        raise doc.error(
            ("tower", "robot_start"),
            f"{format_term(start)} is no robot position of this problem: "
            f"position(tower,n,1..{positions}) or position(heap,BLOCK,1..{grab})",
        )
    if len(blocks) < height * per_level:
        raise doc.error(
            ("tower", "blocks"),
            f"a tower of {height} levels with {per_level} blocks per level needs "
            f"{height * per_level} blocks, only {len(blocks)} are named",
        )
    spec = shoring.TowerSpec(blocks, height, per_level, positions, grab, start)
    init = None
    if doc.get(("init",), required=False) is not None:
        init = doc.atoms(("init",), shoring.domain(per_level, grab))
    return shoring.problem(spec, name=name, init=init, length_bound=_length_bound(doc, False))


def _logistics(doc, name):
    if doc.get(("tower",), required=False) is not None:
        raise doc.error(("tower",), "only shoring problems have a tower")
    domain = logistics.domain()
    init = doc.atoms(("init",), domain)
    goal = doc.atoms(("goal",), domain)
    return Problem(
        name=name, domain=domain, init=init, goal=goal, length_bound=_length_bound(doc, True)
    )


DOMAINS = {"shoring": _shoring, "logistics": _logistics}


def load_problem_text(text, source="<string>"):
    doc = _Document(text, source)
    doc.check_keys((), TOP_KEYS)
    domain = doc.get(("domain",))
    if not isinstance(domain, str) or domain not in DOMAINS:
        raise doc.error(("domain",), f"unknown domain {domain!r} (known: {', '.join(DOMAINS)})")
    default_name = os.path.splitext(os.path.basename(source))[0]
    name = doc.get(("name",), required=False, default=default_name)
    if not isinstance(name, str) or not name:
        raise doc.error(("name",), f"must be a non-empty text, got {name!r}")
    try:
        return DOMAINS[domain](doc, name)
    except DomainError as error:
        raise ProblemFileError(source, str(error)) from None


def load_problem(path):
    """Load and validate a problem file; raises :class:`ProblemFileError`."""
    return load_problem_text(read_text(path, ProblemFileError), path)


def describe(problem):
    """A short human summary of a problem."""
    lines = [f"problem {problem.name} (domain {problem.domain.name})"]
    lines.append(f"  initial state: {len(problem.init)} atoms")
    lines.append(f"  goal: {', '.join(format_term(g) for g in problem.goal)}")
    lines.append(f"  length bound: {problem.length_bound}")
    return "\n".join(lines)
