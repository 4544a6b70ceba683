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

from .common import CompiledProblem, SearchLimits, SearchOptions
from .dfs import depth_first
from .iterative_deepening import combine_bounds

DEFAULT_WORKERS = max(1, min(os.cpu_count() or 1, 8))


def _worker(problem, options, verifier, bound, limits, connection):
    try:
        compiled = CompiledProblem(problem)
        result = depth_first(problem, options, verifier, bound, limits, None, compiled=compiled)
    except Exception as error:  # noqa: BLE001 - reported to the parent, which raises it
        connection.send((bound, f"{type(error).__name__}: {error}"))
        return
    connection.send((bound, result))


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
    stopped = None  # a bound that was capped or ran away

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
                result = ready.recv()[1]
            except EOFError:  # the worker died without a word
                result = "the worker process died"
            ready.close()
            running.pop(bound).join()
            if isinstance(result, str):
                raise RuntimeError(f"parallel deepening, bound {bound}: {result}")
            done[bound] = result
            status = result.status
            if status == "found" and (best is None or bound < best):
                best = bound
                for other in [b for b in running if b > bound]:
                    process = running.pop(other)
                    process.terminate()
                    process.join()
                    reader = next(r for r, b in readers.items() if b == other)
                    del readers[reader]
                    reader.close()
            elif status not in ("found", "exhausted") and (best is None or bound < best):
                stopped = bound  # capped or ran away: no later answer can be trusted
                break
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
    runs = []
    for bound in range(start, last + 1):
        if bound not in done:
            break
        runs.append((bound, done[bound]))
        if done[bound].status != "exhausted":
            break
    if stopped is not None and (not runs or runs[-1][1].status == "exhausted"):
        runs.append((stopped, done[stopped]))  # a smaller bound was still running
    return combine_bounds("pid", options, start, last, runs, began, {"best_bound": best})
