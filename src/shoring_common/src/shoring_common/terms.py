"""Prolog-style terms: ground atoms, schema patterns with variables, and their text form.

A ground atom is a plain tuple ``(name, arg1, arg2, ...)`` whose arguments are
``str`` constants or ``int`` numbers, e.g. ``("block", "a", "heap", 0, 0)``.
Patterns, used in operator schemas, may also hold :class:`Var` (a named or
anonymous variable) and :class:`Succ` (successor arithmetic, ``succ(X)``
matches the integer ``X + 1``; levels are integers, so ``succ(0)`` is 1).

The text syntax is the one of the thesis's Prolog listings: identifiers that
start with an upper-case letter are variables, ``_`` is the anonymous
variable, digits are integers, anything else is a constant::

    block(A,tower,LEVEL,_)   constructing(succ(PRE_LEV))   moveTo(heap,a,1)
"""

import re
from dataclasses import dataclass


class TermSyntaxError(ValueError):
    """A term's text does not parse; the message quotes the text and the position."""


@dataclass(frozen=True)
class Var:
    """A variable of a schema; ``name`` is None for the anonymous variable ``_``."""

    name: str | None

    def __repr__(self):
        return self.name or "_"


@dataclass(frozen=True)
class Succ:
    """``succ(arg)``: matches the integer one greater than ``arg``."""

    arg: object

    def __repr__(self):
        return f"succ({self.arg!r})"


ANONYMOUS = Var(None)

_TOKEN = re.compile(r"\s*(?:(?P<num>-?\d+)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<sym>[(),]))")


def _tokens(text):
    pos = 0
    out = []
    text = text.rstrip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match:
            raise TermSyntaxError(
                f"unexpected character {text[pos]!r} at column {pos + 1} in {text!r}"
            )
        kind = match.lastgroup
        out.append((kind, match.group(kind), match.start(kind)))
        pos = match.end()
    return out


class _Parser:
    def __init__(self, text, allow_variables):
        self.text = text
        self.tokens = _tokens(text)
        self.index = 0
        self.allow_variables = allow_variables

    def fail(self, what):
        if self.index < len(self.tokens):
            column = self.tokens[self.index][2] + 1
            return TermSyntaxError(f"{what} at column {column} in {self.text!r}")
        return TermSyntaxError(f"{what} at the end of {self.text!r}")

    def peek(self):
        return self.tokens[self.index] if self.index < len(self.tokens) else (None, None, None)

    def take(self, value=None):
        kind, token, _ = self.peek()
        if kind is None or (value is not None and token != value):
            raise self.fail(f"expected {value!r}" if value else "expected a term")
        self.index += 1
        return kind, token

    def compound(self):
        kind, name = self.take()
        if kind != "name" or name[0].isupper() or name == "_":
            raise self.fail(f"expected a predicate name, got {name!r}")
        args = []
        if self.peek()[1] == "(":
            self.take("(")
            args.append(self.argument())
            while self.peek()[1] == ",":
                self.take(",")
                args.append(self.argument())
            self.take(")")
        return (name, *args)

    def argument(self):
        kind, token, _ = self.peek()
        if kind == "num":
            self.take()
            return int(token)
        if kind != "name":
            raise self.fail("expected an argument")
        if (
            token == "succ"
            and self.index + 1 < len(self.tokens)
            and self.tokens[self.index + 1][1] == "("
        ):
            self.take()
            self.take("(")
            inner = self.argument()
            self.take(")")
            return inner + 1 if isinstance(inner, int) else Succ(inner)
        self.take()
        if token == "_" or token[0].isupper():
            if not self.allow_variables:
                self.index -= 1
                raise self.fail(f"variable {token!r} not allowed in a ground atom")
            return ANONYMOUS if token == "_" else Var(token)
        if self.peek()[1] == "(":
            self.index -= 1
            raise self.fail(f"nested term {token}(...) is not supported")
        return token

    def parse(self):
        term = self.compound()
        if self.index != len(self.tokens):
            raise self.fail("unexpected text after the term")
        return term


def parse_pattern(text):
    """Parse a schema pattern such as ``"block(A,tower,LEVEL,_)"`` into a tuple."""
    return _Parser(text, allow_variables=True).parse()


def parse_atom(text):
    """Parse a ground atom such as ``"block(a,heap,0,0)"``; variables are an error."""
    return _Parser(text, allow_variables=False).parse()


def format_term(term):
    """The Prolog text of an atom, pattern or action: ``moveTo(heap,a,1)``."""
    name, args = term[0], term[1:]
    if not args:
        return name
    return f"{name}({','.join(_format_arg(a) for a in args)})"


def _format_arg(arg):
    if isinstance(arg, Var):
        return repr(arg)
    if isinstance(arg, Succ):
        return f"succ({_format_arg(arg.arg)})"
    return str(arg)


def is_ground(term):
    return all(isinstance(a, (str, int)) for a in term[1:])


def variables_of(term):
    """Named variables in a pattern, in order of first appearance."""
    found = []
    for arg in term[1:]:
        while isinstance(arg, Succ):
            arg = arg.arg
        if isinstance(arg, Var) and arg.name is not None and arg not in found:
            found.append(arg)
    return found
