"""Best-first search over the ground task, the one loop behind A*, weighted A* and GBFS.

States are ints (:mod:`..int_task`: bit i set when fact i holds); a state is expanded once
(duplicate detection on the state as a set), unless a cheaper path to it is found later
by A* or weighted A* (then it is reopened). The priority of a node decides the algorithm:
``g + h`` (A*), ``g + W h`` (weighted A*), ``h`` (greedy best-first); ties go to the
smaller ``h``, then to the older node.

Symmetry: when the problem has interchangeable objects (the blocks of a shoring problem)
and the verifier's verdicts do not depend on their names (no verifier, or one that says
``symmetric = True`` and names its grounded query), the search runs over orbits: every
state is replaced by the canonical member of its orbit (:meth:`IntTask.canonical`).
Why that keeps plans optimal: a permutation ``p`` of interchangeable objects maps the
initial state, the goal and the set of ground operators onto themselves, so ``p`` maps
every path from a state ``s`` to a goal onto a path of the same length from ``p(s)`` to
a goal, and verdicts along it are the same. The distance to the goal is therefore the
same for all states of an orbit, and the orbit graph (an edge from orbit A to orbit B
when some operator leads from A's representative into B) has the same shortest distances
as the state graph. A* with an admissible heuristic on it (h of the representative,
admissible for every member) returns a shortest orbit path; it is turned into a plan by
replaying it from the real initial state, picking at each step an operator whose
successor lies in the next orbit (one exists because the current state lies in the
current orbit). The counts (expansions, checks) are of the orbit search.

Geometric checks: every action that the search would add to its open list
(a new state, or a shorter path to one, that the heuristic does not rule out)
goes to the verifier once, on the state before it; a rejected action is not
followed. A plan found is a sequence of checked actions.

Evaluation (A* only, ``evaluation``): ``eager`` computes h of every successor as it is
generated; ``deferred`` queues a successor with ``f = g + max(0, h(parent) - 1)`` and computes
its own h only when it is popped (then it is queued again if its f rose). Admissible: every
action costs 1 and an admissible h(parent) is at most h*(parent) <= 1 + h*(child), so
``h(parent) - 1`` is a lower bound of h*(child); a popped node's h is the larger of its own and
that bound (pathmax). Every queued key is therefore at most the cost of the cheapest plan
through the node, which is what A*'s proof of optimality needs (with reopening, as here, for a
heuristic that is not consistent). A goal is taken when popped, before its h is computed (its
bound is 0, so its key is its cost). Successors whose f lies above the optimal cost are then
never evaluated; the expansions are those of eager A* up to ties.

The thesis's optimizations: ``length`` bounds the plan to ``length_bound + 1``
actions as the thesis does; ``toggle`` and ``action`` are pruning rules for a
search without duplicate detection and are not used (the result's options say
so).
"""

import heapq
import itertools
import math
import time

from ..heuristics import ADMISSIBLE, make_heuristic
from ..int_task import IntTask
from .common import Clock, SearchOptions, SearchResult, Stop

CHECK_MODES = ("lazy", "eager")
EVALUATION_MODES = ("eager", "deferred")


def _feasible(verdict):
    return verdict.feasible if hasattr(verdict, "feasible") else bool(verdict)


def symmetric_verifier(verifier):
    """Whether the search may treat states that differ by a renaming of interchangeable
    objects as one: no verifier, or one that declares ``symmetric`` and keys its verdicts
    by a grounded query (so that a rejection learnt on one state holds for its orbit)."""
    if verifier is None:
        return True
    return bool(getattr(verifier, "symmetric", False)) and hasattr(verifier, "query_key")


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
    checks="lazy",
    task=None,
    evaluation="eager",
):
    """Run one best-first search; ``priority(g, h)`` is the first key of a node.

    ``checks``: ``eager`` asks the verifier about every action the search would follow;
    ``lazy`` plans without asking, then checks the actions of the plan in order and plans
    again around the first rejected one, until every action of a plan is accepted.
    ``evaluation``: ``eager`` or ``deferred`` (see the module text; the caller makes sure
    ``priority`` is A*'s).
    """
    if checks not in CHECK_MODES:
        raise ValueError(f"unknown check mode {checks!r} (choose from {', '.join(CHECK_MODES)})")
    if evaluation not in EVALUATION_MODES:
        raise ValueError(
            f"unknown evaluation {evaluation!r} (choose from {', '.join(EVALUATION_MODES)})"
        )
    began = time.perf_counter()
    bound = problem.length_bound if length_bound is None else length_bound
    if not options.length:
        bound = None
    used = SearchOptions(length=bound is not None, toggle=False, action=False)
    task = task or IntTask(problem, symmetric=symmetric_verifier(verifier))
    h_function = make_heuristic(heuristic, task)
    clock = Clock(limits, progress)
    counts = {
        "expansions": 0,
        "generated": 0,
        "evaluations": 0,
        "checks": 0,
        "rejected": 0,
        "plans": 0,
    }
    checked = {op.name for op in problem.domain.operators} - set(problem.domain.unchecked)
    verdicts = _Verdicts(verifier, task, counts)

    if verifier is None:

        def check_edge(state, op):
            if op.name in checked:
                counts["checks"] += 1
            return True
    elif checks == "eager":

        def check_edge(state, op):
            return op.name not in checked or verdicts.ask(state, op.action(state))
    else:

        def check_edge(state, op):
            return op.name not in checked or verdicts.known(state, op) is not False

    search = _Search(task, h_function, priority, reopen, bound, heuristic, limits, clock, counts)
    search.deferred = evaluation == "deferred"
    status, message, plan = "exhausted", "", ()
    try:
        while True:
            counts["plans"] += 1
            status, plan = search.run(check_edge)
            if status != "found" or checks == "eager" or verifier is None:
                break
            rejected_at = verdicts.first_rejection(plan, checked)
            if rejected_at is None:
                break
    except Stop as stop:
        status, message, plan = stop.status, stop.message, ()
    if status == "exhausted":
        if bound is not None:
            message = f"no plan with at most {bound + 1} actions (length bound {bound})"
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
            "checks": checks,
            "evaluation": evaluation,
            "plans": counts["plans"],
            "generated": counts["generated"],
            "evaluations": counts["evaluations"],
            "ground_operators": len(task.operators),
            "grounding_seconds": task.seconds,
            "symmetric_objects": sum(len(c) for c in task.classes),
        },
    )


class _Verdicts:
    """The verdicts asked so far, keyed by the verifier's grounded query where it gives one.

    A verifier with ``query_key(state, action)`` says which geometry an action needs
    (for the thesis rule: the robot's tower position and the slot put to); one verdict
    then answers every action with the same key (failure generalisation). Other
    verifiers are keyed by the state as a set and the action.
    """

    def __init__(self, verifier, task, counts):
        self.verifier = verifier
        self.task = task
        self.counts = counts
        self.by_key = {}
        self.rejected_names = set()
        self.key_of = getattr(verifier, "query_key", None)
        self._last = None

    def _key(self, state, action, verifier_state=None):
        if self.key_of is None:
            return (state, action)
        return self.key_of(verifier_state or self._verifier_state(state), action)

    def _verifier_state(self, state):
        # The search asks about the actions of one state one after the other.
        if self._last is None or self._last[0] is not state:
            self._last = (state, self.task.to_state(state))
        return self._last[1]

    def known(self, state, op):
        """False when the same query was rejected before, else None (no call is made)."""
        if op.name not in self.rejected_names:
            return None
        return self.by_key.get(self._key(state, op.action(state)))

    def ask(self, state, action):
        """Ask the verifier (counted as one check) unless the same query was answered."""
        verifier_state = self._verifier_state(state)
        key = self._key(state, action, verifier_state)
        if key in self.by_key:
            return self.by_key[key]
        self.counts["checks"] += 1
        feasible = _feasible(self.verifier(verifier_state, action))
        self.by_key[key] = feasible
        if not feasible:
            self.counts["rejected"] += 1
            self.rejected_names.add(action[0])
        return feasible

    def first_rejection(self, plan, checked):
        """Check ``plan``'s actions in order; the index of the first rejected one, or None."""
        state = self.task.initial
        for index, (action, op) in enumerate(plan.steps):
            if op.name in checked and not self.ask(state, action):
                return index
            state = op.apply(state)
        return None


class _Plan(tuple):
    """A plan (its actions) that also keeps its ground operators, for replaying it."""

    steps = ()


class _Search:
    def __init__(self, task, h_function, priority, reopen, bound, heuristic, limits, clock, counts):
        self.task = task
        self.h_function = h_function
        self.priority = priority
        self.max_length = None if bound is None else bound + 1
        # Under a length bound a state first reached by a long path must be reopened when a
        # shorter one turns up, or the bound could cut off the only plan.
        self.reopen = reopen or self.max_length is not None
        # An admissible h proves that a state cannot reach the goal within the length bound.
        self.admissible = heuristic in ADMISSIBLE
        self.limits = limits
        self.clock = clock
        self.counts = counts
        self.h_cache = {}
        # Lazy checks plan again after a rejection; A* with an admissible heuristic then
        # learns from the last search (Koenig and Likhachev's Adaptive A*): if that search
        # found cost C and reached s with g(s) (never below the distance d(s) from the
        # start), every path through s costs at least C, so h*(s) >= C - d(s) >= C - g(s).
        # Rejections only remove edges, so distances to the goal can only grow and the
        # bound stays admissible in every later search.
        self.learn = self.admissible and priority(0, 1) == 1 and priority(1, 0) == 1
        self.learned = {}
        self.deferred = False

    def evaluate(self, state):
        h = self.h_cache.get(state)
        if h is None:
            counts = self.counts
            counts["evaluations"] += 1
            if counts["evaluations"] % 8 == 0:
                self.clock.check(counts["expansions"], counts["checks"], 0)
            h = self.h_cache[state] = self.h_function(state)
        if self.learned:
            return max(h, self.learned.get(state, 0))
        return h

    def run(self, check_edge):
        """One search; returns (status, plan) with status "found" or "exhausted"."""
        task, counts, priority = self.task, self.counts, self.priority
        max_length, admissible, reopen = self.max_length, self.admissible, self.reopen
        order = itertools.count()
        canonical = task.canonical
        start = canonical(task.initial)
        g_of = {start: 0}
        parent = {start: None}
        closed = set()
        deferred, h_cache, learned = self.deferred, self.h_cache, self.learned
        h0 = self.evaluate(start)
        # An entry: (key, h, order, state, g, evaluated); h is an estimate while not evaluated.
        open_list = [] if h0 == math.inf else [(priority(0, h0), h0, next(order), start, 0, True)]
        while open_list:
            key, h, _, state, g_entry, evaluated = heapq.heappop(open_list)
            if state in closed:
                continue
            g = g_of[state]
            if deferred:
                if g_entry != g:
                    continue  # a cheaper path to the state was queued after this entry
                if not evaluated and not task.goal_reached(state):
                    h = max(self.evaluate(state), h)  # its own h, or the parent's bound
                    if h == math.inf:
                        continue
                    if admissible and max_length is not None and g + h > max_length:
                        continue
                    if priority(g, h) > key:
                        heapq.heappush(open_list, (priority(g, h), h, next(order), state, g, True))
                        continue
            if task.goal_reached(state):
                if self.learn:
                    learned = self.learned
                    for seen, g_seen in g_of.items():
                        if g - g_seen > learned.get(seen, 0):
                            learned[seen] = g - g_seen
                return "found", self._plan(task, parent, state)
            closed.add(state)
            counts["expansions"] += 1
            self.clock.check(counts["expansions"], counts["checks"], g)
            if max_length is not None and g >= max_length:
                continue
            if g >= self.limits.max_depth:
                raise Stop(
                    "runaway",
                    f"plan length reached {self.limits.max_depth} (the --max-depth limit)",
                )
            bound_h = h - 1 if h > 1 else 0  # deferred: h(parent) - 1 <= h*(successor)
            for op in task.expansion_ops(state):
                successor = canonical(op.apply(state))
                counts["generated"] += 1
                if successor in closed and not reopen:
                    continue
                if g_of.get(successor, math.inf) <= g + 1:
                    continue
                if not deferred:
                    h_successor, known = self.evaluate(successor), True
                elif successor in h_cache:  # evaluated before: its h costs nothing
                    h_successor, known = max(self.evaluate(successor), bound_h), True
                else:
                    h_successor, known = max(bound_h, learned.get(successor, 0)), False
                if h_successor == math.inf:
                    continue
                if admissible and max_length is not None and g + 1 + h_successor > max_length:
                    continue
                if not check_edge(state, op):
                    continue
                closed.discard(successor)
                g_of[successor] = g + 1
                parent[successor] = (state, op)
                key = priority(g + 1, h_successor)
                heapq.heappush(open_list, (key, h_successor, next(order), successor, g + 1, known))
        return "exhausted", _Plan()

    @staticmethod
    def _plan(task, parent, state):
        path = [state]
        while parent[state] is not None:
            state, _ = parent[state]
            path.append(state)
        path.reverse()
        # Replay the orbit path from the real initial state (identity without symmetry).
        steps = []
        real = task.initial
        for target in path[1:]:
            for op in task.applicable(real):
                successor = op.apply(real)
                if task.canonical(successor) == target:
                    break
            else:  # cannot happen: the real state lies in the orbit of the path's state
                raise AssertionError("the orbit path cannot be replayed")
            steps.append((op.action(real), op))
            real = successor
        plan = _Plan(action for action, _ in steps)
        plan.steps = tuple(steps)
        return plan
