"""Shared by the benchmarks: writing a table into docs/BENCHMARKS.md between markers."""

import os


def write_between_markers(path, text, name):
    """Replace the part of ``path`` between ``<!-- name:begin -->`` and ``<!-- name:end -->``.

    Appends the block when the markers are not there yet.
    """
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    old = open(path, encoding="utf-8").read() if os.path.exists(path) else ""
    block = f"{begin}\n{text}\n{end}"
    if begin in old and end in old:
        new = old[: old.index(begin)] + block + old[old.index(end) + len(end) :]
    else:
        new = old + ("\n" if old else "") + block + "\n"
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(new)
