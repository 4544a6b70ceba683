"""Best-first search over the ground task, the one loop behind A*, weighted A* and GBFS.

States are frozensets of atoms (:mod:`..grounding`); a state is expanded once
(duplicate detection on the state as a set), unless a cheaper path to it is
found later by A* or weighted A* (then it is reopened). The priority of a node
decides the algorithm: ``g + h`` (A*), ``g + W h`` (weighted A*), ``h``
(greedy best-first); ties go to the smaller ``h``, then to the older node.

Geometric checks: every action that the search would add to its open list
(a new state, or a shorter path to one, that the heuristic does not rule out)
goes to the verifier once, on the state before it; a rejected action is not
followed. A plan found is a sequence of checked actions.

The thesis's optimizations: ``length`` bounds the plan to ``length_bound + 1``
actions as the thesis does; ``toggle`` and ``action`` are pruning rules for a
search without duplicate detection and are not used (the result's options say
so).
"""

import heapq
import itertools
import math
import time

from ..grounding import ground
from ..heuristics import ADMISSIBLE, make_heuristic
from .common import Clock, SearchOptions, SearchResult, Stop


def _feasible(verdict):
    return verdict.feasible if hasattr(verdict, "feasible") else bool(verdict)


def best_first(
    problem,
    options,
    verifier,
    length_bound,
    limits,
    progress,
    heuristic,
    priority,
    search_name,
    reopen,
    task=None,
):
    """Run one best-first search; ``priority(g, h)`` is the first key of a node."""
    began = time.perf_counter()
    bound = problem.length_bound if length_bound is None else length_bound
    if not options.length:
        bound = None
    used = SearchOptions(length=bound is not None, toggle=False, action=False)
    task = task or ground(problem)
    h_function = make_heuristic(heuristic, task)
    # An admissible h proves that a state cannot reach the goal within the length bound.
    admissible = heuristic in ADMISSIBLE
    max_length = None if bound is None else bound + 1
    # Under a length bound a state first reached by a long path must be reopened when a
    # shorter one turns up, or the bound could cut off the only plan.
    reopen = reopen or max_length is not None
    clock = Clock(limits, progress)
    counts = {"expansions": 0, "generated": 0, "evaluations": 0, "checks": 0, "rejected": 0}

    def evaluate(state):
        counts["evaluations"] += 1
        if counts["evaluations"] % 8 == 0:
            clock.check(counts["expansions"], counts["checks"], 0)
        return h_function(state)

    order = itertools.count()
    start = task.initial
    g_of = {start: 0}
    parent = {start: None}
    closed = set()
    h0 = evaluate(start)
    open_list = [] if h0 == math.inf else [(priority(0, h0), h0, next(order), start)]
    status, message, goal_state = "exhausted", "", None
    try:
        while open_list:
            _, h, _, state = heapq.heappop(open_list)
            if state in closed:
                continue
            g = g_of[state]
            if task.goal_reached(state):
                goal_state = state
                status = "found"
                break
            closed.add(state)
            counts["expansions"] += 1
            clock.check(counts["expansions"], counts["checks"], g)
            if max_length is not None and g >= max_length:
                continue
            if g >= limits.max_depth:
                raise Stop(
                    "runaway", f"plan length reached {limits.max_depth} (the --max-depth limit)"
                )
            verifier_state = None
            for op in task.applicable(state):
                successor = op.apply(state)
                counts["generated"] += 1
                if successor in closed and not reopen:
                    continue
                if g_of.get(successor, math.inf) <= g + 1:
                    continue
                h_successor = evaluate(successor)
                if h_successor == math.inf:
                    continue
                if admissible and max_length is not None and g + 1 + h_successor > max_length:
                    continue
                counts["checks"] += 1
                if verifier is not None:
                    if verifier_state is None:
                        verifier_state = task.to_state(state)
                    if not _feasible(verifier(verifier_state, op.action)):
                        counts["rejected"] += 1
                        continue
                closed.discard(successor)
                g_of[successor] = g + 1
                parent[successor] = (state, op.action)
                heapq.heappush(
                    open_list,
                    (priority(g + 1, h_successor), h_successor, next(order), successor),
                )
    except Stop as stop:
        status, message = stop.status, stop.message
    plan = []
    if goal_state is not None:
        state = goal_state
        while parent[state] is not None:
            state, action = parent[state]
            plan.append(action)
        plan.reverse()
    elif status == "exhausted":
        if max_length is not None:
            message = f"no plan with at most {max_length} actions (length bound {bound})"
        else:
            message = "no plan: every reachable state was expanded"
    return SearchResult(
        status=status,
        plan=tuple(plan),
        planning_steps=counts["expansions"],
        geometric_checks=counts["checks"],
        seconds=time.perf_counter() - began,
        length_bound=bound,
        search=search_name,
        options=used,
        message=message,
        rejected=counts["rejected"],
        expansions=counts["expansions"],
        extra={
            "heuristic": heuristic,
            "generated": counts["generated"],
            "evaluations": counts["evaluations"],
            "ground_operators": len(task.operators),
            "grounding_seconds": task.seconds,
        },
    )
