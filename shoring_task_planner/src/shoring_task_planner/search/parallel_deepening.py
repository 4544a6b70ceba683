"""Parallel iterative deepening (thesis 6.1 and its reference [47]): the bounds of ``id`` at once.

``workers`` processes each run the depth-first search of one length bound, the smallest
bounds first; a worker that finishes without a plan takes the next bound. When bound
``b`` finds a plan, every worker on a bound above ``b`` is stopped (its plan could only be
longer), the ones below ``b`` run to their end, and the result is the plan of the smallest
bound that has one: the plan ``id`` finds. The processes are forked (POSIX), so the problem
and the verifier are inherited, not pickled; a verifier that talks to a server from its
process cannot be used (the planner node does not offer ``pid``).

Counts: the steps, checks and expansions of the bounds up to the result's, whose runs all
ended (the same sum ``id`` reports); the work of the stopped runs is not counted.
"""

import dataclasses
import multiprocessing
import multiprocessing.connection
import os
import time

from .common import CompiledProblem, Iteration, SearchLimits, SearchOptions, SearchResult
from .dfs import depth_first

DEFAULT_WORKERS = max(1, min(os.cpu_count() or 1, 8))


def _worker(problem, options, verifier, bound, limits, connection):
    try:
        compiled = CompiledProblem(problem)
        result = depth_first(problem, options, verifier, bound, limits, None, compiled=compiled)
    except Exception as error:  # noqa: BLE001 - reported to the parent, which raises it
        connection.send((bound, "error", (), 0, 0, 0, 0, 0.0, f"{type(error).__name__}: {error}"))
        return
    connection.send(
        (
            bound,
            result.status,
            result.plan,
            result.planning_steps,
            result.geometric_checks,
            result.rejected,
            result.expansions,
            result.seconds,
            result.message,
        )
    )


def parallel_iterative_deepening(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    start=1,
    workers=None,
):
    last = problem.length_bound if length_bound is None else length_bound
    if last is None:
        raise ValueError(f"problem {problem.name}: parallel deepening needs a final length bound")
    workers = DEFAULT_WORKERS if workers is None else workers
    if type(workers) is not int or not 1 <= workers <= 64:
        raise ValueError(f"workers must be an integer in [1, 64], got {workers!r}")
    options = dataclasses.replace(options, length=True)
    began = time.perf_counter()
    context = multiprocessing.get_context("fork")
    # One pipe per worker: a stopped worker can leave only its own pipe half written.
    running, readers, done = {}, {}, {}
    pending = list(range(start, last + 1))
    best = None  # smallest bound with a plan so far

    def launch():
        while pending and len(running) < workers:
            bound = pending.pop(0)
            if best is not None and bound > best:
                pending.clear()
                return
            remaining = None
            if limits.max_seconds is not None:
                remaining = max(0.0, limits.max_seconds - (time.perf_counter() - began))
            run_limits = dataclasses.replace(limits, max_seconds=remaining)
            reader, writer = context.Pipe(duplex=False)
            process = context.Process(
                target=_worker,
                args=(problem, options, verifier, bound, run_limits, writer),
                daemon=True,
            )
            process.start()
            writer.close()
            running[bound], readers[reader] = process, bound

    try:
        launch()
        while running:
            ready = multiprocessing.connection.wait(list(readers))[0]
            bound = readers.pop(ready)
            try:
                report = ready.recv()
            except EOFError:  # the worker died without a word
                report = (bound, "error", (), 0, 0, 0, 0, 0.0, "worker process died")
            ready.close()
            status = report[1]
            running.pop(bound).join()
            if status == "error":
                raise RuntimeError(f"parallel deepening, bound {bound}: {report[8]}")
            done[bound] = report
            if status == "found" and (best is None or bound < best):
                best = bound
                for other in [b for b in running if b > bound]:
                    running.pop(other).terminate()
                    reader = next(r for r, b in readers.items() if b == other)
                    readers.pop(reader).close()
            elif status not in ("found", "exhausted") and (best is None or bound < best):
                break  # capped or ran away: the bounds above it cannot be trusted either
            if best is not None and all(b in done for b in range(start, best + 1)):
                break
            launch()
    finally:
        for process in running.values():
            process.terminate()
        for process in running.values():
            process.join()
        for reader in readers:
            reader.close()
    return _result(problem, options, start, last, done, best, began)


def _result(problem, options, start, last, done, best, began):
    iterations, steps, checks, rejected, expansions = [], 0, 0, 0, 0
    final = None
    for bound in range(start, last + 1):
        if bound not in done:
            break
        report = done[bound]
        _, status, _, b_steps, b_checks, b_rejected, b_expansions, b_seconds, _ = report
        steps, checks, rejected = steps + b_steps, checks + b_checks, rejected + b_rejected
        expansions += b_expansions or 0
        iterations.append(Iteration(bound, b_steps, b_checks, status == "found", b_seconds))
        final = report
        if status != "exhausted":
            break
    status = final[1] if final else "capped"
    plan = final[2] if final and status == "found" else ()
    message = final[8] if final else "no bound finished"
    if status == "exhausted":
        message = f"no plan with at most {last + 1} actions (bounds {start}..{last} tried)"
    return SearchResult(
        status=status,
        plan=plan,
        planning_steps=steps,
        geometric_checks=checks,
        seconds=time.perf_counter() - began,
        length_bound=iterations[-1].length_bound if iterations else None,
        search="pid",
        options=options,
        iterations=tuple(iterations),
        message=message,
        rejected=rejected,
        expansions=expansions,
        extra={"best_bound": best},
    )
