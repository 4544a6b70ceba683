"""Parallel iterative deepening (thesis 6.1 and its reference [47]): ``id`` on several cores.

Running whole bounds side by side cannot halve ``id``'s time: one bound costs more than all
smaller ones together (table 6.4: bound 8 has 827,142 of 1,343,142 steps). So each bound's
tree is split into subtrees: the parent runs the depth-first search of the bound down to a
split depth ``d`` and, instead of descending below a node at depth ``d``, lists it (the plan
so far and the state) as one subtree, in the DFS order of ``id``. ``workers`` forked processes
take the subtrees in that order, bound after bound (the next bound's subtrees start while the
last ones of the bound before still run), and search each with the same depth-first search,
the same bound and the same optimizations (which see only the plan so far).

The answer is that of ``id``: the first subtree, in the order (bound, DFS order), whose run
did not exhaust it. A worker that finds a plan in a later subtree waits (its result is held)
until every earlier one is exhausted; the runs of later subtrees are stopped as soon as an
earlier one has a plan. A bound's subtrees go out in messages of consecutive subtrees,
about one per ``TASK_STEPS`` steps the bound is expected to take (from the growth of the
bounds before; a bound is split once the one two below it is complete), at most
``TASKS_PER_WORKER`` per worker; the split depth is the smallest with at least as many
subtrees as messages. Small bounds are one subtree each.

Counts (``SearchResult.extra["parallel"]["counts"] == "id"``): the parent records, for each
subtree, the steps, checks and expansions its own search had spent above the split depth
when it reached that subtree, so the result's counts are exactly those ``id`` reports:
the steps above the subtree with the answer plus those of the subtrees before it and its
own. ``work_steps`` adds the finished runs of subtrees after it (work that ``id`` never
did); stopped runs report nothing.

The processes are forked (POSIX), so the problem and the verifier are inherited, not
pickled; a verifier that talks to a server from its process is wrapped in a
``ParentAnsweredVerifier`` (``parent_checks``): each worker gets a pipe to it, opened before
the fork, and a thread of the parent answers the workers' queries one at a time. A
``CachingVerifier`` then caches per process. A verifier's own counters (the integer
attributes its class names in ``COUNTERS``, such as a ``CachingVerifier``'s ``calls`` and
``hits``, and those of the verifiers it wraps as ``.verifier``) would count only the
parent's checks: each worker sends what its runs added with their results, and the parent
adds it to its verifier (through ``add_counts({name: difference})`` when the verifier has
one: a verifier that other threads count in adds under its lock), so they count the checks
of the whole search. A stopped worker's
runs report nothing (``extra["parallel"]["stopped_runs"]`` counts the messages of subtrees
it had; 0: the counters are complete).
``SearchLimits.max_steps`` caps each subtree's run.
"""

import dataclasses
import multiprocessing
import multiprocessing.connection
import os
import signal
import time

from shoring_common.terms import format_term

from .common import CompiledProblem, Iteration, SearchLimits, SearchOptions, SearchResult
from .dfs import _Run

DEFAULT_WORKERS = max(1, min(os.cpu_count() or 1, 8))
TASK_STEPS = 16384  # about this many steps per subtree: a message costs far less
# Subtrees sent ahead to each worker, so that it never waits for the parent to be scheduled
# (on a loaded machine a wake-up can take longer than a subtree's search).
PREFETCH = 3
TASKS_PER_WORKER = 16  # enough for the last subtrees of a bound to even out the workers
# steps(b + 1) / steps(b) is taken as at least this: guessing a bound too large costs a few
# more messages, guessing it too small leaves a core idle.
GROWTH_FLOOR = 2.0


class _Frontier(_Run):
    """The depth-first search of a bound down to ``split``: lists the nodes at depth
    ``split`` with the counts spent before reaching each, instead of searching below."""

    def __init__(self, compiled, options, verifier, bound, limits, split):
        super().__init__(compiled, options, verifier, bound, limits, None)
        self.split = split
        self.nodes = []  # (plan so far, table, (steps, checks, rejected, expansions) before)

    def _solve(self, table, depth):
        if depth == self.split:
            counts = (self.steps, self.checks, self.rejected, self.expansions)
            self.nodes.append((tuple(self.plan), table, counts))
            return False
        return super()._solve(table, depth)


@dataclasses.dataclass
class _Bound:
    """One bound's subtrees and what came back for them."""

    bound: int
    split: int
    nodes: list  # _Frontier.nodes
    tail: object  # the frontier search's own result when it did not exhaust (a plan above d)
    above: tuple  # counts of the frontier search in all
    began: float
    results: dict = dataclasses.field(default_factory=dict)  # index -> SearchResult
    ended: float = 0.0


def _chain(verifier):
    # Imported here: verifiers imports the domains, which import this package.
    from ..verifiers import verifier_chain

    return verifier_chain(verifier)


def _verifier_counts(verifier):
    """The counters of ``verifier`` and of the verifiers it wraps: {(depth, name): value}."""
    return {
        (depth, name): getattr(link, name)
        for depth, link in enumerate(_chain(verifier))
        for name in getattr(type(link), "COUNTERS", ())
    }


def _add_counts(verifier, added):
    """Add a worker's ``_verifier_counts`` differences to the parent's verifier, through its
    ``add_counts`` where it has one (a verifier counted by several threads takes its lock
    there); nothing where a worker added nothing, such as behind a
    ``ParentAnsweredVerifier``, whose counts the parent's answering thread keeps."""
    for depth, link in enumerate(_chain(verifier)):
        deltas = {name: added.get((depth, name), 0) for name in getattr(type(link), "COUNTERS", ())}
        deltas = {name: delta for name, delta in deltas.items() if delta}
        if deltas and hasattr(link, "add_counts"):
            link.add_counts(deltas)
        else:
            for name, delta in deltas.items():
                setattr(link, name, getattr(link, name) + delta)


def _open_channels(verifier):
    """For each verifier in the chain whose worker copies are answered by the parent (it has
    ``open_channel``, e.g. ``ParentAnsweredVerifier``): (verifier, worker's end, key)."""
    return [
        (link, *link.open_channel()) for link in _chain(verifier) if hasattr(link, "open_channel")
    ]


def _worker_loop(compiled, options, verifier, limits, channels, connection):
    """Search the subtrees of each message in order, up to the first that is not exhausted,
    and send their results back in one message (a message costs a wake-up of the parent),
    with what the runs added to the verifier's counters."""
    # The parent's handlers are inherited: rospy's would shut the node down from here on
    # terminate() instead of ending the worker.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    for owner, child_end, _key in channels:
        owner.attach(child_end)
    while True:
        bound, nodes, max_seconds = connection.recv()
        began = time.perf_counter()
        before = _verifier_counts(verifier)
        results = []
        try:
            for prefix, table in nodes:
                remaining = None
                if max_seconds is not None:
                    remaining = max(0.0, max_seconds - (time.perf_counter() - began))
                run_limits = dataclasses.replace(limits, max_seconds=remaining)
                run = _Run(compiled, options, verifier, bound, run_limits, None)
                results.append(run.result("dfs", prefix, table))
                if results[-1].status != "exhausted":
                    break
        except Exception as error:  # noqa: BLE001 - reported to the parent, which raises it
            results = f"{type(error).__name__}: {error}"
        after = _verifier_counts(verifier)
        connection.send((results, {key: after[key] - before[key] for key in after}))


class _Worker:
    def __init__(self, context, number, target_args):
        self.number = number
        parent_end, child_end = context.Pipe()
        self.connection = parent_end
        self.channels = _open_channels(target_args[2])
        self.process = context.Process(
            target=_worker_loop, args=(*target_args, self.channels, child_end), daemon=True
        )
        self.process.start()
        child_end.close()
        for _owner, worker_end, _key in self.channels:
            worker_end.close()
        self.tasks = []  # (bound, first, end) of the subtrees sent to it, in its order

    def stop(self):
        """Terminate it; the number of messages it had not answered."""
        unanswered = len(self.tasks)
        self.tasks = []
        for owner, _worker_end, key in self.channels:  # before it goes: drop its pending query
            owner.close_channel(key)
        self.process.terminate()
        self.process.join()
        self.connection.close()
        return unanswered

    def describe(self):
        return f"worker {self.number} (pid {self.process.pid})"


def _describe_subtrees(bound, first, end, prefix):
    below = ", ".join(format_term(a) for a in prefix) or "the initial state"
    which = f"subtree {first}" if end == first + 1 else f"subtrees {first}-{end - 1}"
    return f"bound {bound}, {which} (the first below {below})"


def parallel_iterative_deepening(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    start=1,
    workers=None,
    subtrees=None,
):
    """``subtrees``: split every bound into this many subtrees where its tree has them,
    instead of the number guessed from the bounds before (tests use it)."""
    last = problem.length_bound if length_bound is None else length_bound
    if last is None:
        raise ValueError(f"problem {problem.name}: parallel deepening needs a final length bound")
    workers = DEFAULT_WORKERS if workers is None else workers
    if type(workers) is not int or not 1 <= workers <= 64:
        raise ValueError(f"workers must be an integer in [1, 64], got {workers!r}")
    if subtrees is not None and (type(subtrees) is not int or subtrees < 1):
        raise ValueError(f"subtrees must be a positive integer, got {subtrees!r}")
    options = dataclasses.replace(options, length=True)
    began = time.perf_counter()
    compiled = CompiledProblem(problem)
    search = _Search(compiled, options, verifier, limits, workers, began, subtrees)
    try:
        search.run(start, last)
    finally:
        search.shut_down()
    return search.result(start, last)


class _Search:
    def __init__(self, compiled, options, verifier, limits, workers, began, subtrees):
        self.subtrees_wanted = subtrees
        self.compiled = compiled
        self.options = options
        self.verifier = verifier
        self.limits = limits
        self.began = began
        self.context = multiprocessing.get_context("fork")
        self.worker_args = (compiled, options, verifier, limits)
        self.workers = [None] * workers
        self.spawned = 0
        self.bounds = {}  # bound -> _Bound
        self.queue = []  # (bound, first, end): subtrees not yet given to a worker, in order
        self.next_bound = None
        self.last = None
        self.answer = None  # smallest key whose run did not exhaust its subtree
        self.work_steps = 0
        self.subtrees = 0
        self.stopped_runs = 0  # messages whose runs' verifier counts are lost

    # -- the order of subtrees -------------------------------------------------------------
    def _remaining_s(self):
        if self.limits.max_seconds is None:
            return None
        return max(0.0, self.limits.max_seconds - (time.perf_counter() - self.began))

    def _expected_steps(self, bound):
        """Steps of ``bound`` extrapolated from the last bounds whose steps are known."""
        known = [b for b in sorted(self.bounds) if self._complete(b)]
        if not known:
            return None
        steps = self._bound_counts(known[-1])[0]
        growth = GROWTH_FLOOR
        if len(known) >= 2 and self._bound_counts(known[-2])[0] > 0:
            growth = max(GROWTH_FLOOR, steps / self._bound_counts(known[-2])[0])
        return steps * growth ** (bound - known[-1])

    def _split(self, bound):
        """List the subtrees of ``bound`` and queue them in about one message per TASK_STEPS
        expected steps."""
        expected = self._expected_steps(bound)
        limit = TASKS_PER_WORKER * len(self.workers)
        wanted = limit if expected is None else int(expected // TASK_STEPS)
        wanted = max(1, min(wanted, limit))
        if self.subtrees_wanted is not None:
            wanted = self.subtrees_wanted
        run_limits = dataclasses.replace(self.limits, max_seconds=self._remaining_s())
        split, began = 0, time.perf_counter()
        while True:
            frontier = _Frontier(
                self.compiled, self.options, self.verifier, bound, run_limits, split
            )
            tail = frontier.result("pid")
            # Deeper than bound + 1 there are no nodes; a plan or a stop above ends it too.
            if len(frontier.nodes) >= wanted or tail.status != "exhausted" or split > bound:
                break
            split += 1
        above = (frontier.steps, frontier.checks, frontier.rejected, frontier.expansions)
        self.work_steps += frontier.steps
        entry = _Bound(bound, split, frontier.nodes, None, above, began)
        if tail.status != "exhausted":
            entry.tail = tail
        self.bounds[bound] = entry
        count = len(entry.nodes) + (entry.tail is not None)
        if entry.tail is not None:  # its answer needs no worker
            entry.results[len(entry.nodes)] = tail
            self._answered((bound, len(entry.nodes)), tail)
        size = max(1, -(-len(entry.nodes) // wanted))  # consecutive subtrees per message
        self.queue.extend(
            (bound, first, min(first + size, len(entry.nodes)))
            for first in range(0, len(entry.nodes), size)
        )
        self.subtrees += count
        self._check_ended(bound)

    def _fill_queue(self, force=False):
        while not self.queue and self.next_bound <= self.last:
            if self.answer is not None and self.next_bound > self.answer[0]:
                return
            bound = self.next_bound
            # The split of a bound is guessed from the bounds two below it: list its subtrees
            # only once that one is complete (workers still have the bound in between).
            if not force and bound >= self.first + 2 and not self._complete(bound - 2):
                return
            self.next_bound += 1
            self._split(bound)

    # -- results ----------------------------------------------------------------------------
    def _answered(self, key, result):
        if result.status == "exhausted" or (self.answer is not None and key > self.answer):
            self._check_ended(key[0])
            return
        self.answer = key
        self.queue = [task for task in self.queue if task[:2] < key]
        for slot, worker in enumerate(self.workers):
            # A worker searches its subtrees in order: all of them come after the answer.
            if worker is not None and worker.tasks and worker.tasks[0][:2] > key:
                self.stopped_runs += worker.stop()
                self.workers[slot] = None
        self._check_ended(key[0])

    def _check_ended(self, bound):
        entry = self.bounds[bound]
        if not entry.ended and self._complete(bound):
            entry.ended = time.perf_counter()

    def _needed(self, bound):
        """Indices of ``bound`` whose results decide the answer."""
        entry = self.bounds[bound]
        count = len(entry.nodes) + (entry.tail is not None)
        if self.answer is not None and self.answer[0] == bound:
            count = self.answer[1] + 1
        return range(count)

    def _complete(self, bound):
        entry = self.bounds[bound]
        return all(i in entry.results for i in self._needed(bound))

    def _bound_counts(self, bound):
        """(steps, checks, rejected, expansions) of ``bound`` as ``id`` counts them."""
        entry = self.bounds[bound]
        needed = self._needed(bound)
        if self.answer is not None and self.answer[0] == bound:
            index = self.answer[1]
            above = entry.above if index == len(entry.nodes) else entry.nodes[index][2]
        else:
            above = entry.above
        totals = list(above)
        for i in needed:
            if i < len(entry.nodes):
                r = entry.results[i]
                for j, value in enumerate(
                    (r.planning_steps, r.geometric_checks, r.rejected, r.expansions or 0)
                ):
                    totals[j] += value
        return tuple(totals)

    def _done(self):
        if self.answer is not None:
            return all(self._complete(b) for b in self.bounds if b <= self.answer[0])
        return (
            not self.queue
            and self.next_bound > self.last
            and all(self._complete(b) for b in self.bounds)
        )

    # -- the workers ------------------------------------------------------------------------
    def _dispatch(self, force=False):
        while True:
            slot = min(
                range(len(self.workers)),
                key=lambda i: -1 if self.workers[i] is None else len(self.workers[i].tasks),
            )
            worker = self.workers[slot]
            if worker is not None and len(worker.tasks) >= PREFETCH:
                return
            self._fill_queue(force)
            if not self.queue:
                return
            if worker is None:
                self.spawned += 1
                worker = _Worker(self.context, self.spawned, self.worker_args)
                self.workers[slot] = worker
            bound, first, end = task = self.queue.pop(0)
            nodes = [node[:2] for node in self.bounds[bound].nodes[first:end]]
            worker.tasks.append(task)
            try:
                worker.connection.send((bound, nodes, self._remaining_s()))
            except OSError:  # it died before this message: name what it was searching
                raise self._died(worker) from None

    def _died(self, worker):
        """The error for a worker that is gone, naming the subtrees it was searching."""
        worker.process.join()
        bound, first, end = worker.tasks[0]
        where = _describe_subtrees(bound, first, end, self.bounds[bound].nodes[first][0])
        return RuntimeError(
            f"parallel deepening: {worker.describe()} died (exit code "
            f"{worker.process.exitcode}) searching {where}"
        )

    def run(self, start, last):
        self.first, self.next_bound, self.last = start, start, last
        self._dispatch()
        while not self._done():
            busy = [w for w in self.workers if w is not None and w.tasks]
            if not busy:
                self._dispatch(force=True)
                continue
            ready = multiprocessing.connection.wait([w.connection for w in busy])
            for worker in busy:
                if not worker.tasks or worker.connection not in ready:
                    continue  # stopped meanwhile: its answer is not needed
                bound, first, end = worker.tasks[0]
                try:
                    results, counts = worker.connection.recv()
                except (EOFError, OSError):
                    raise self._died(worker) from None
                worker.tasks.pop(0)
                _add_counts(self.verifier, counts)
                where = _describe_subtrees(bound, first, end, self.bounds[bound].nodes[first][0])
                if isinstance(results, str):
                    raise RuntimeError(
                        f"parallel deepening: {worker.describe()} failed searching {where}: "
                        f"{results}"
                    )
                for index, result in enumerate(results, start=first):
                    self.bounds[bound].results[index] = result
                    self.work_steps += result.planning_steps
                    self._answered((bound, index), result)
            self._dispatch()

    def shut_down(self):
        for worker in self.workers:
            if worker is not None:
                self.stopped_runs += worker.stop()
        self.workers = [None] * len(self.workers)

    # -- the result -------------------------------------------------------------------------
    def result(self, start, last):
        iterations, totals = [], [0, 0, 0, 0]
        final = None
        for bound in sorted(self.bounds):
            if self.answer is not None and bound > self.answer[0]:
                break
            counts = self._bound_counts(bound)
            totals = [a + b for a, b in zip(totals, counts, strict=True)]
            entry = self.bounds[bound]
            if self.answer is not None and self.answer[0] == bound:
                final = entry.results[self.answer[1]]
            iterations.append(
                Iteration(
                    bound,
                    counts[0],
                    counts[1],
                    final is not None and final.found,
                    (entry.ended or time.perf_counter()) - entry.began,
                )
            )
        if final is None:
            status, plan = "exhausted", ()
            message = f"no plan with at most {last + 1} actions (bounds {start}..{last} tried)"
        else:
            status, plan, message = final.status, final.plan, final.message
            if status == "capped" and "time cap" in message:
                # A subtree's run had only what was left of the cap: name the whole cap.
                message = f"time cap of {self.limits.max_seconds:g} s reached"
        splits = {str(b): self.bounds[b].split for b in sorted(self.bounds)}
        return SearchResult(
            status=status,
            plan=plan,
            planning_steps=totals[0],
            geometric_checks=totals[1],
            seconds=time.perf_counter() - self.began,
            length_bound=iterations[-1].length_bound if iterations else None,
            search="pid",
            options=self.options,
            iterations=tuple(iterations),
            message=message,
            rejected=totals[2],
            expansions=totals[3],
            extra={
                "best_bound": self.answer[0] if final is not None and final.found else None,
                "parallel": {
                    "workers": len(self.workers),
                    "counts": "id",
                    "subtrees": self.subtrees,
                    "split_depths": splits,
                    "work_steps": self.work_steps,
                    "processes_started": self.spawned,
                    "stopped_runs": self.stopped_runs,
                },
            },
        )
