"""``plan PROBLEM.yaml``: plan one problem from the command line and print the plan and its counts.

Exit status: 0 a plan was found, 1 no plan within the bound (or the search ran
away or hit a cap), 2 bad input.
"""

import argparse
import json
import math
import sys

from shoring_common.cli_output import stdout_closed, write_stdout
from shoring_common.terms import format_term

from .pddl_export import write_pddl
from .pddl_import import PddlError, load_pddl
from .problem_io import ProblemFileError, load_problem
from .search import (
    CHECK_MODES,
    EVALUATION_MODES,
    HEURISTICS,
    SEARCH_SETTINGS,
    SEARCHES,
    SearchLimits,
    SearchOptions,
    run_search,
)
from .strips import DomainError
from .verifiers import SPEC_HELP, CachingVerifier, make_verifier

EXIT_FOUND, EXIT_NO_PLAN, EXIT_BAD_INPUT = 0, 1, 2
MAX_LENGTH_BOUND = 100_000
MAX_SEARCH_DEPTH = 1_000_000


def bounded_int(low, high):
    """An argparse type: an integer in [low, high]."""

    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low}, {high}], got {value}")
        return value

    return parse


def positive_seconds(text):
    """An argparse type: a finite number of seconds greater than 0 (NaN would disable a limit)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number above 0, got {text!r}")
    return value


def weight_type(text):
    """An argparse type: the weight of weighted A*, a finite number >= 1."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 1:
        raise argparse.ArgumentTypeError(f"must be a finite number >= 1, got {text!r}")
    return value


def build_parser():
    parser = argparse.ArgumentParser(
        prog="plan",
        description="Plan a STRIPS problem: the thesis's Prolog search (dfs, id, and id in "
        "parallel processes: pid) or a heuristic search over the ground task (astar, gbfs, "
        "wastar).",
    )
    parser.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="PROBLEM.yaml, or DOMAIN.pddl PROBLEM.pddl (STRIPS, typing, negative preconditions)",
    )
    parser.add_argument(
        "--search",
        choices=list(SEARCHES),
        help="dfs and id: the thesis's searches; astar, gbfs, wastar: heuristic searches "
        "over the ground task (default: dfs for YAML, gbfs for PDDL, which has no length bound)",
    )
    parser.add_argument(
        "--heuristic",
        choices=HEURISTICS,
        help="heuristic of astar, gbfs, wastar (default: hmax for astar, hff otherwise)",
    )
    parser.add_argument(
        "--checks",
        choices=CHECK_MODES,
        help="astar, gbfs, wastar: lazy (default) checks the actions of a candidate plan and "
        "plans again around a rejected one; eager checks every action the search follows",
    )
    parser.add_argument(
        "--evaluation",
        choices=EVALUATION_MODES,
        help="astar: eager (default) computes h of every successor, deferred only of those "
        "popped (both optimal)",
    )
    parser.add_argument(
        "--weight", type=weight_type, metavar="W", help="weight of wastar, >= 1 (default: 2)"
    )
    parser.add_argument(
        "--workers",
        type=bounded_int(1, 64),
        metavar="N",
        help="pid: processes, each deepening one bound (default: the number of cores, <= 8)",
    )
    parser.add_argument(
        "--opt",
        default="length,toggle,action",
        help="comma-separated optimizations: length, toggle, action; 'none' for none "
        "(default: all)",
    )
    parser.add_argument(
        "--verifier",
        default="none",
        metavar="SPEC",
        help=f"{SPEC_HELP} (default: none); a reach table that proves the tower impossible "
        "ends the run before any search (status impossible, exit 1)",
    )
    parser.add_argument(
        "--max-length",
        type=bounded_int(0, MAX_LENGTH_BOUND),
        metavar="N",
        help="the literal length bound Max (plans of up to N+1 actions); default: the problem's",
    )
    parser.add_argument(
        "--max-seconds", type=positive_seconds, help="stop the search after this long"
    )
    parser.add_argument(
        "--max-depth",
        type=bounded_int(1, MAX_SEARCH_DEPTH),
        default=SearchLimits.max_depth,
        help="depth at which an unbounded search counts as running away (default: %(default)s)",
    )
    parser.add_argument(
        "--cache-checks",
        action="store_true",
        help="answer a repeated (state, action) check from memory (counts stay the thesis's)",
    )
    parser.add_argument(
        "--pddl-out",
        metavar="DIR",
        help="write the problem as DIR/domain.pddl and DIR/problem.pddl (STRIPS, typing, "
        "negative preconditions) instead of planning",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    return parser


def result_to_dict(problem, result, verifier_name, verifier_calls=None):
    """The JSON summary; ``verifier_calls`` is how many checks reached the verifier."""
    plan = [format_term(a) for a in result.plan]
    return {
        "problem": problem.name,
        "status": result.status,
        "found": result.found,
        "plan": plan,
        "length": len(plan),
        "planning_steps": result.planning_steps,
        "geometric_checks": result.geometric_checks,
        "rejected": result.rejected,
        "verifier_calls": result.geometric_checks if verifier_calls is None else verifier_calls,
        "seconds": round(result.seconds, 6),
        "length_bound": result.length_bound,
        "search": result.search,
        "optimizations": list(result.options.names()),
        "verifier": verifier_name,
        "message": result.message,
        "expansions": result.expansions,
        "heuristic": result.extra.get("heuristic"),
        "checks": result.extra.get("checks"),
        "evaluation": result.extra.get("evaluation"),
        "evaluations": result.extra.get("evaluations"),
        "plans": result.extra.get("plans"),
        "parallel": result.extra.get("parallel"),
        "iterations": [
            {
                "length_bound": it.length_bound,
                "planning_steps": it.planning_steps,
                "found": it.found,
                "seconds": round(it.seconds, 6),
            }
            for it in result.iterations
        ],
    }


def format_report(summary):
    lines = [
        f"problem {summary['problem']}: search {summary['search']}, optimizations "
        f"{','.join(summary['optimizations']) or 'none'}, verifier {summary['verifier']}, "
        f"length bound {summary['length_bound']}",
    ]
    if summary["found"]:
        lines.append(f"plan ({summary['length']} actions):")
        lines += [f"  {i:3d}  {action}" for i, action in enumerate(summary["plan"], start=1)]
    else:
        lines.append(f"no plan ({summary['status']}): {summary['message']}")
    for it in summary["iterations"]:
        lines.append(
            f"  bound {it['length_bound']:3d}: {it['planning_steps']:>12,} steps"
            f"  {'plan found' if it['found'] else 'no plan'}"
        )
    lines.append(f"planning steps:   {summary['planning_steps']:,}")
    lines.append(
        f"geometric checks: {summary['geometric_checks']:,} ({summary['rejected']:,} rejected, "
        f"{summary['verifier_calls']:,} reached the verifier)"
    )
    if summary["expansions"] is not None:
        lines.append(f"expansions:       {summary['expansions']:,}")
    lines.append(f"time:             {summary['seconds']:.3f} s")
    return "\n".join(lines)


def _write_pddl(problem, directory, as_json):
    try:
        paths = write_pddl(problem, directory)
    except DomainError as error:
        print(f"plan: cannot write {problem.name} as PDDL: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as error:
        print(f"plan: --pddl-out {directory}: {error.strerror or error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if as_json:
        print(json.dumps({"problem": problem.name, "pddl": list(paths)}))
    else:
        print("\n".join(paths))
    return EXIT_FOUND


def _load(parser, files):
    """The problem of the positional arguments (one YAML file or a PDDL pair)."""
    if len(files) > 2:
        parser.error("give one PROBLEM.yaml or DOMAIN.pddl PROBLEM.pddl")
    if len(files) == 2:
        return load_pddl(*files)
    if files[0].lower().endswith(".pddl"):
        parser.error(f"{files[0]}: a PDDL problem needs its domain: plan DOMAIN.pddl PROBLEM.pddl")
    return load_problem(files[0])


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.search is None:
        args.search = "gbfs" if len(args.files) == 2 else "dfs"
    for flag, value in (
        ("heuristic", args.heuristic),
        ("weight", args.weight),
        ("checks", args.checks),
        ("workers", args.workers),
        ("evaluation", args.evaluation),
    ):
        if value is not None and flag not in SEARCH_SETTINGS[args.search]:
            takes = [name for name, keys in SEARCH_SETTINGS.items() if flag in keys]
            parser.error(
                f"argument --{flag}: applies to --search {'|'.join(takes)}, not {args.search}"
            )
    try:
        options = SearchOptions.parse(args.opt)
        problem = _load(parser, args.files)
        verifier = make_verifier(args.verifier, problem)
    except (ProblemFileError, PddlError) as error:
        print(f"plan: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as error:
        print(f"plan: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.pddl_out is not None:
        return _write_pddl(problem, args.pddl_out, args.json)
    impossible = getattr(verifier, "impossibility", None)  # answered before any search
    impossible = impossible(problem) if impossible else None
    if impossible is not None:
        bound = problem.length_bound if args.max_length is None else args.max_length
        return _report(problem, impossible.as_result(args.search, options, bound), args, 0)
    limits = SearchLimits(max_depth=args.max_depth, max_seconds=args.max_seconds)
    if args.cache_checks and verifier is not None:
        verifier = CachingVerifier(verifier)
    try:
        result = run_search(
            args.search,
            problem,
            options,
            verifier,
            length_bound=args.max_length,
            limits=limits,
            heuristic=args.heuristic,
            weight=args.weight,
            checks=args.checks,
            workers=args.workers,
            evaluation=args.evaluation,
        )
    except ValueError as error:  # e.g. a goal the ground task cannot express
        print(f"plan: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    calls = verifier.calls if isinstance(verifier, CachingVerifier) else None
    if verifier is None:
        calls = 0
    return _report(problem, result, args, calls)


def _report(problem, result, args, calls):
    summary = result_to_dict(problem, result, args.verifier, calls)
    if "impossible" in result.extra:
        summary["impossible"] = result.extra["impossible"]
    if not write_stdout((json.dumps(summary) if args.json else format_report(summary)) + "\n"):
        return stdout_closed("plan")
    if not result.found and not args.json:
        print(f"plan: no plan: {result.message}", file=sys.stderr)
    return EXIT_FOUND if result.found else EXIT_NO_PLAN
