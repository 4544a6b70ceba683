"""Iterative deepening (listing 5.15, table 6.4): depth-first runs with a growing bound.

Each iteration is the depth-first search of listing 5.19 with the literal
length bound ``L`` (plans of up to ``L + 1`` actions); the bound grows by one
from ``start`` until a plan is found or ``length_bound`` has been tried.
"""

import dataclasses
import time

from .common import CompiledProblem, Iteration, SearchLimits, SearchOptions, SearchResult
from .dfs import depth_first


def iterative_deepening(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    start=1,
):
    compiled = CompiledProblem(problem)
    last = problem.length_bound if length_bound is None else length_bound
    if last is None:
        raise ValueError(f"problem {problem.name}: iterative deepening needs a final length bound")
    options = dataclasses.replace(options, length=True)
    began = time.perf_counter()
    runs = []
    for bound in range(start, last + 1):
        remaining = None
        if limits.max_seconds is not None:
            remaining = max(0.0, limits.max_seconds - (time.perf_counter() - began))
        run_limits = dataclasses.replace(limits, max_seconds=remaining)
        result = depth_first(
            problem, options, verifier, bound, run_limits, progress, compiled=compiled
        )
        runs.append((bound, result))
        if result.status != "exhausted":
            break
    return combine_bounds("id", options, start, last, runs, began)


def combine_bounds(search, options, start, last, runs, began, extra=None):
    """One result of the depth-first runs ``[(bound, SearchResult)]`` of bounds ``start``, ...
    in order, up to the first that did not exhaust its bound: their counts summed, the plan
    of the last."""
    iterations, steps, checks, rejected, expansions = [], 0, 0, 0, 0
    result = None
    for bound, result in runs:
        steps += result.planning_steps
        checks += result.geometric_checks
        rejected += result.rejected
        expansions += result.expansions or 0
        iterations.append(
            Iteration(
                bound, result.planning_steps, result.geometric_checks, result.found, result.seconds
            )
        )
    status = result.status if result else "exhausted"
    message = result.message if result else f"no bound between {start} and {last}"
    if status == "exhausted":
        message = f"no plan with at most {last + 1} actions (bounds {start}..{last} tried)"
    return SearchResult(
        status=status,
        plan=result.plan if result else (),
        planning_steps=steps,
        geometric_checks=checks,
        seconds=time.perf_counter() - began,
        length_bound=iterations[-1].length_bound if iterations else None,
        search=search,
        options=options,
        iterations=tuple(iterations),
        message=message,
        rejected=rejected,
        expansions=expansions,
        extra=extra or {},
    )
