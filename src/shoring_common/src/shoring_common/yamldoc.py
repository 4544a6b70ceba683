"""YAML input files with errors that name the file, the line and the key.

:class:`YamlDocument` parses a file once for its data and once for the line of every
key and list item, so that a validator can say ``world.yaml:12: key 'tower.pose':
must be a list of 3 numbers``.

Input is refused before it can hurt: text that is not UTF-8, nesting deeper than
:data:`MAX_DEPTH`, aliases that refer to themselves or expand to more than :data:`MAX_NODES`
nodes, duplicate keys, tags beyond YAML's safe ones, and numbers that are not finite.

The text is parsed by libyaml (``CSafeLoader``'s parser, :class:`CEventLoader`) when PyYAML
was built with it, else by the pure-Python ``SafeLoader``; :data:`LOADER` is the one used, and
both give the same data, lines and refusals. libyaml's events keep their marks, so every key's
line is known. The nodes are composed in Python from them: ``CSafeLoader``'s own composer
recurses on the C stack and crashes the process on deeply nested input (200,000 ``[``), where
Python's stops with a RecursionError. The checks above run on the composed nodes before any
value is built, whichever parsed them.
"""

import math
import os

import yaml

MAX_DEPTH = 64  # nesting of mappings and lists; real input files need fewer than 10
MAX_NODES = 100_000  # nodes after alias expansion; guards against exponential aliases


if getattr(yaml, "__with_libyaml__", False):

    class CEventLoader(
        yaml.composer.Composer,
        yaml.cyaml.CParser,
        yaml.constructor.SafeConstructor,
        yaml.resolver.Resolver,
    ):
        """libyaml's parser (CSafeLoader's) under PyYAML's Python composer, resolver and safe
        constructor: CParser's events, Composer's nodes (the MRO puts Composer first)."""

        def __init__(self, stream):
            yaml.cyaml.CParser.__init__(self, stream)
            yaml.composer.Composer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)

    LOADER = CEventLoader
else:  # PyYAML without libyaml
    CEventLoader = None
    LOADER = yaml.SafeLoader


class YamlFileError(ValueError):
    """Bad input in a YAML file; ``str()`` reads ``FILE:LINE: key 'K': what is wrong``."""

    def __init__(self, source, message, key=None, line=None):
        self.source, self.key, self.line, self.reason = source, key, line, message
        where = f"{source}:{line}" if line else source
        key_part = f" key '{key}':" if key else ""
        super().__init__(f"{where}:{key_part} {message}")


class YamlDocument:
    """Parsed YAML plus the line of every key and list item, for error messages.

    Errors are raised as ``error_class`` (a subclass of :class:`YamlFileError`). ``loader``
    composes the text: :data:`LOADER` by default, or ``yaml.SafeLoader`` or :class:`CEventLoader`
    (not ``yaml.CSafeLoader``, whose composer deep nesting crashes).
    """

    def __init__(self, text, source, error_class=YamlFileError, loader=None):
        self.source = source
        self.error_class = error_class
        try:
            node = yaml.compose(text, Loader=loader or LOADER)
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            line = mark.line + 1 if mark else None
            problem = getattr(error, "problem", None) or str(error)
            raise error_class(source, f"YAML does not parse: {problem}", line=line) from None
        except RecursionError:
            raise error_class(source, f"nesting deeper than {MAX_DEPTH} levels") from None
        except UnicodeEncodeError as error:  # libyaml reads UTF-8: a lone surrogate has none
            char = ord(error.object[error.start])
            raise error_class(
                source, f"YAML does not parse: unacceptable character #x{char:04x}"
            ) from None
        self.lines = {}
        self._visited = 0
        if node is not None:
            self._index(node, (), set())
        # Only now, with depth, aliases and keys checked, is the data built.
        try:
            self.data = yaml.SafeLoader.construct_document(_Constructor(), node) if node else None
        except (yaml.YAMLError, ValueError, OverflowError) as error:
            mark = getattr(error, "problem_mark", None)
            problem = getattr(error, "problem", None) or str(error)
            raise error_class(
                source, f"YAML value not allowed: {problem}", line=mark.line + 1 if mark else None
            ) from None
        if not isinstance(self.data, dict):
            raise error_class(source, "the file must hold a mapping of keys")

    def _index(self, node, path, ancestors):
        line = node.start_mark.line + 1
        self._visited += 1
        if self._visited > MAX_NODES:
            raise self.error_class(
                self.source, f"more than {MAX_NODES} values (aliases that expand too far?)"
            )
        if len(path) > MAX_DEPTH:
            raise self.error_class(
                self.source, f"nesting deeper than {MAX_DEPTH} levels", line=line
            )
        if id(node) in ancestors:
            raise self.error_class(self.source, "an alias refers to itself", line=line)
        self.lines[path] = line
        if not isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
            return
        ancestors = ancestors | {id(node)}
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise self.error_class(
                        self.source,
                        "a key must be a plain name, not a list or mapping",
                        ".".join(str(p) for p in path) or None,
                        key_node.start_mark.line + 1,
                    )
                key = key_node.value
                dotted = ".".join(str(p) for p in path + (key,))
                if key in seen:
                    raise self.error_class(
                        self.source, "appears twice", dotted, key_node.start_mark.line + 1
                    )
                seen.add(key)
                self._index(value_node, path + (key,), ancestors)
                self.lines[path + (key,)] = key_node.start_mark.line + 1
        else:
            for i, item in enumerate(node.value):
                self._index(item, path + (i,), ancestors)

    def error(self, path, message):
        key = ".".join(str(p) for p in path) if path else None
        line = self.lines.get(tuple(path))
        while line is None and path:
            path = path[:-1]
            line = self.lines.get(tuple(path))
        return self.error_class(self.source, message, key, line)

    def get(self, path, required=True, default=None):
        value = self.data
        for depth, part in enumerate(path):
            if isinstance(part, int) and isinstance(value, list):
                if part >= len(value):
                    if required:
                        raise self.error(path[:depth], f"has no item {part}")
                    return default
                value = value[part]
                continue
            if not isinstance(value, dict):
                raise self.error(path[:depth], "must be a mapping")
            if part not in value:
                if required:
                    raise self.error(path, "missing key")
                return default
            value = value[part]
        return value

    def check_keys(self, path, allowed):
        mapping = self.get(path) if path else self.data
        if not isinstance(mapping, dict):
            raise self.error(path, "must be a mapping")
        for key in mapping:
            if key not in allowed:
                raise self.error(
                    tuple(path) + (key,), f"unknown key (allowed: {', '.join(sorted(allowed))})"
                )

    def number(
        self, path, minimum=None, required=True, default=None, exclusive=False, maximum=None
    ):
        """A finite float (an int is accepted) in [minimum, maximum].

        ``minimum`` is inclusive unless ``exclusive``; NaN and infinities are refused always.
        """
        value = self.get(path, required, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(path, f"must be a number, got {value!r}")
        try:
            value = float(value)
        except OverflowError:  # an int beyond a float's range
            raise self.error(path, "must be a finite number, got a number too large") from None
        if not math.isfinite(value):
            raise self.error(path, f"must be a finite number, got {value!r}")
        if minimum is not None and (value <= minimum if exclusive else value < minimum):
            relation = "greater than" if exclusive else "at least"
            raise self.error(path, f"must be {relation} {minimum:g}, got {value:g}")
        if maximum is not None and value > maximum:
            raise self.error(path, f"must be at most {maximum:g}, got {value:g}")
        return value

    def integer(self, path, minimum, required=True, default=None, maximum=2**31 - 1):
        """An int in [minimum, maximum]; the default maximum is a signed 32-bit int's."""
        value = self.get(path, required, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(path, f"must be an integer, got {value!r}")
        if value < minimum:
            raise self.error(path, f"must be at least {minimum}, got {value}")
        if value > maximum:
            raise self.error(path, f"must be at most {maximum}, got {value}")
        return value


class _Constructor(yaml.SafeLoader):
    """SafeLoader's constructor on an already composed node (no text of its own)."""

    def __init__(self):
        yaml.SafeLoader.__init__(self, "")


def read_text(path, error_class=YamlFileError):
    """The text of ``path``; an unreadable file raises ``error_class`` naming it."""
    # open() takes an int as a file descriptor: `~scenario: 5` would read whatever fd 5 is
    if not isinstance(path, (str, os.PathLike)):
        raise error_class(repr(path), "a file path must be a text")
    try:
        with open(path, encoding="utf-8") as stream:
            return stream.read()
    except OSError as error:
        raise error_class(path, f"cannot read the file: {error.strerror}") from None
    except UnicodeDecodeError as error:
        raise error_class(
            path, f"is not UTF-8 text (byte {error.start} is 0x{error.object[error.start]:02x})"
        ) from None


def load_from_parameters(params, name, load_file, load_text, config_error=ValueError):
    """A node's input from ``~<name>_file`` (a path) or ``~<name>`` (the same schema inline).

    Returns None when neither parameter is set, so the node can name both in its error; both
    set, or a path that is no text, is ``config_error`` naming the parameters.
    """
    path, inline = params.get(f"{name}_file"), params.get(name)
    if path and inline:
        raise config_error(f"~{name}_file and ~{name} are both set: give one of them")
    if path:
        if not isinstance(path, str):
            raise config_error(f"~{name}_file must be a file path, got {path!r}")
        return load_file(path)
    if inline:
        return load_text(yaml.safe_dump(inline), f"~{name}")
    return None
