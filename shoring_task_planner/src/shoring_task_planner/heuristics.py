"""Heuristics of the delete relaxation over a ground task, as callables ``h(state) -> number``.

As in pyperplan's ``heuristics/relaxation.py``: the costs of facts are found by
a Dijkstra-like exploration from the state in which every operator costs 1,
delete lists and negative preconditions are ignored, and an operator becomes
reachable once each of its preconditions is. A precondition with ``_`` is a set of
alternatives; it is reached with its cheapest alternative.

- ``hmax``: an operator costs the most expensive of its preconditions, plus 1;
  admissible (A* with it finds optimal plans).
- ``hadd``: an operator costs the sum of its preconditions, plus 1.
- ``hff``: the number of operators of a relaxed plan extracted from the
  ``hadd`` best supporters (Hoffmann and Nebel's FF heuristic).

A state from which the goal cannot be reached even relaxed gets ``math.inf``.
"""

import heapq
import math

HEURISTICS = ("hadd", "hff", "hmax")
ADMISSIBLE = ("hmax",)


class _Relaxation:
    """The structures every relaxed heuristic shares: conditions, and who waits for them."""

    def __init__(self, task):
        self.task = task
        condition_id = {}
        self.condition_ops = []  # condition -> operators waiting for it
        self.fact_conditions = {}  # fact -> conditions it satisfies
        op_conditions = []
        relaxed_ops = _merge_alternatives(task.operators)
        for items in [conditions for conditions, _ in relaxed_ops] + [task.goal_any]:
            ids = []
            for options in items:
                if options not in condition_id:
                    condition_id[options] = len(self.condition_ops)
                    self.condition_ops.append([])
                    for fact in options:
                        self.fact_conditions.setdefault(fact, []).append(condition_id[options])
                ids.append(condition_id[options])
            op_conditions.append(tuple(dict.fromkeys(ids)))
        self.goal = len(relaxed_ops)  # the goal is the last pseudo-operator
        for op_index, ids in enumerate(op_conditions):
            for cid in ids:
                self.condition_ops[cid].append(op_index)
        self.op_conditions = op_conditions
        self.op_add = [tuple(add) for _, add in relaxed_ops]
        self.n_conditions = len(self.condition_ops)
        self.free_ops = [i for i, ids in enumerate(op_conditions) if not ids]

    def explore(self, state, combine_max):
        """Costs of facts from ``state``; returns (goal cost, fact costs, achievers, supports)."""
        counter = [len(ids) for ids in self.op_conditions]
        op_cost = [0] * len(counter)
        condition_cost = [None] * self.n_conditions
        support = [None] * self.n_conditions
        cost, achiever = {}, {}
        best = {}
        heap = []
        for fact in state:
            best[fact] = 0
            heap.append((0, 0, fact))
        counter_push = 0

        def fire(op_index):
            nonlocal counter_push
            value = op_cost[op_index] + 1
            for fact in self.op_add[op_index]:
                if value < best.get(fact, math.inf):
                    best[fact] = value
                    achiever[fact] = op_index
                    counter_push += 1
                    heapq.heappush(heap, (value, counter_push, fact))

        if not self.op_conditions[self.goal]:
            return 0, cost, achiever, support
        for op_index in self.free_ops:
            fire(op_index)
        fact_conditions = self.fact_conditions
        condition_ops = self.condition_ops
        goal = self.goal
        while heap:
            value, _, fact = heapq.heappop(heap)
            if fact in cost:
                continue
            cost[fact] = value
            for cid in fact_conditions.get(fact, ()):
                if condition_cost[cid] is not None:
                    continue
                condition_cost[cid] = value
                support[cid] = fact
                for op_index in condition_ops[cid]:
                    if combine_max:
                        if value > op_cost[op_index]:
                            op_cost[op_index] = value
                    else:
                        op_cost[op_index] += value
                    counter[op_index] -= 1
                    if counter[op_index] == 0:
                        if op_index == goal:
                            return op_cost[goal], cost, achiever, support
                        fire(op_index)
        return math.inf, cost, achiever, support


class HMax(_Relaxation):
    name = "hmax"

    def __call__(self, state):
        return self.explore(state, True)[0]


class HAdd(_Relaxation):
    name = "hadd"

    def __call__(self, state):
        return self.explore(state, False)[0]


class HFF(_Relaxation):
    name = "hff"

    def __call__(self, state):
        value, cost, achiever, support = self.explore(state, False)
        if value == math.inf:
            return value
        return len(self.relaxed_plan(state, achiever, support))

    def relaxed_plan(self, state, achiever, support):
        """The operator indices of the relaxed plan (best supporters from the goal back)."""
        chosen = set()
        stack = [support[cid] for cid in self.op_conditions[self.goal]]
        done = set()
        while stack:
            fact = stack.pop()
            if fact in done or fact in state:
                continue
            done.add(fact)
            op_index = achiever[fact]
            if op_index in chosen:
                continue
            chosen.add(op_index)
            stack.extend(support[cid] for cid in self.op_conditions[op_index])
        return chosen


def _merge_alternatives(operators):
    """The relaxed operators: (conditions, add) pairs, with operators that differ in one
    condition only merged into one whose condition is the union of theirs.

    ``putParallel(A,B,LEVEL,POS,DIR)`` is ground once for every block B already on the
    level; relaxed, those operators are one with the precondition "some block on the
    level". A condition reached at cost c makes every merged operator reachable at the
    cost of its cheapest member, so hmax, hadd and hff do not change; evaluations touch
    far fewer operators.
    """
    items = [(tuple(op.conditions()), op.add) for op in operators]
    sizes = {}
    keys = []
    for conditions, add in items:
        op_keys = []
        for j, condition in enumerate(conditions):
            rest = frozenset(conditions[:j] + conditions[j + 1 :])
            key = (add, rest)
            sizes[key] = sizes.get(key, 0) + 1
            op_keys.append((key, condition))
        keys.append(op_keys)
    merged, singles = {}, []
    for (conditions, add), op_keys in zip(items, keys):
        best = max(op_keys, key=lambda kc: sizes[kc[0]], default=None)
        if best is None or sizes[best[0]] < 2:
            singles.append((conditions, add))
            continue
        merged.setdefault(best[0], set()).update(best[1])
    out = list(singles)
    for (add, rest), alternatives in merged.items():
        out.append((tuple(rest) + (frozenset(alternatives),), add))
    return out


def make_heuristic(name, task):
    """The heuristic called ``name`` over ``task``; ValueError naming the choices."""
    classes = {"hadd": HAdd, "hff": HFF, "hmax": HMax}
    if name not in classes:
        raise ValueError(f"unknown heuristic {name!r} (choose from {', '.join(HEURISTICS)})")
    return classes[name](task)
