"""``make_problem``: write a shoring problem file of any size (see :mod:`.generate`)."""

import argparse
import sys

from shoring_common.cli_output import stdout_closed, write_stdout

from .cli import bounded_int
from .generate import GRAB_POSITIONS, LEVELS, PER_LEVEL, TOWER_POSITIONS_MAX, make_problem_text


def build_parser():
    parser = argparse.ArgumentParser(
        prog="make_problem", description="Write a shoring problem file (YAML)."
    )
    parser.add_argument("--levels", type=bounded_int(*LEVELS), required=True, metavar="L")
    parser.add_argument("--per-level", type=bounded_int(*PER_LEVEL), default=2, metavar="K")
    parser.add_argument(
        "--tower-positions",
        type=bounded_int(4, TOWER_POSITIONS_MAX),
        default=4,
        metavar="P",
        help="robot positions around the tower, at least 2K (default: 4)",
    )
    parser.add_argument(
        "--grab-positions",
        type=bounded_int(*GRAB_POSITIONS),
        default=2,
        metavar="G",
        help="robot positions at each block of the heap (default: 2)",
    )
    parser.add_argument(
        "--infeasible",
        action="append",
        default=[],
        metavar="ATOM",
        help="a possiblePos(...) atom the robot cannot reach (repeatable)",
    )
    parser.add_argument("--name", help="problem name (default: from the sizes)")
    parser.add_argument("out", help="the problem file to write; - for standard output")
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        text = make_problem_text(
            args.levels,
            args.per_level,
            args.tower_positions,
            args.grab_positions,
            args.infeasible,
            args.name,
        )
    except ValueError as error:
        flag = "--infeasible" if "infeasible" in str(error) else "--tower-positions"
        parser.error(f"argument {flag}: {error}")
    if args.out == "-":
        return 0 if write_stdout(text) else stdout_closed("make_problem")
    try:
        with open(args.out, "w", encoding="utf-8") as stream:
            stream.write(text)
    except OSError as error:
        print(f"make_problem: cannot write {args.out}: {error.strerror}", file=sys.stderr)
        return 2
    return 0
