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

HEURISTICS = ("hadd", "hff", "hmax", "lmcut", "blind")
ADMISSIBLE = ("hmax", "lmcut", "blind")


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
    if name not in HEURISTICS:
        raise ValueError(f"unknown heuristic {name!r} (choose from {', '.join(HEURISTICS)})")
    if name == "blind":
        return Blind(task)
    if hasattr(task, "goal_masks"):  # an int_task.IntTask
        return {"hadd": IntHAdd, "hff": IntHFF, "hmax": IntHMax, "lmcut": LMCut}[name](task)
    if name == "lmcut":
        raise ValueError("lmcut needs the int task (int_task.IntTask)")
    return {"hadd": HAdd, "hff": HFF, "hmax": HMax}[name](task)


# -- the same heuristics over the int task (int_task.IntTask), and LM-cut -----------------


def _relaxed_operators(task):
    """(conditions, add) of the relaxed operators of an :class:`~.int_task.IntTask`: each
    condition a mask of alternative facts. Operators of one schema with the same add
    effects that differ in one condition only are merged into one whose condition is the
    union of theirs (as :func:`_merge_alternatives` does; hmax, hadd and hff do not change)."""
    items = [(op.name, op.conditions, op.add) for op in task.operators]
    sizes, keys = {}, []
    for name, conditions, add in items:
        op_keys = []
        for j in range(len(conditions)):
            key = (name, add, j, conditions[:j] + conditions[j + 1 :])
            sizes[key] = sizes.get(key, 0) + 1
            op_keys.append(key)
        keys.append(op_keys)
    merged, out = {}, []
    for (_, conditions, add), op_keys in zip(items, keys):
        best = max(op_keys, key=sizes.__getitem__, default=None)
        if best is None or sizes[best] < 2:
            out.append((tuple(dict.fromkeys(conditions)), add))
            continue
        merged[best] = merged.get(best, 0) | conditions[best[2]]
    for (_, add, j, rest), union in merged.items():
        out.append((tuple(dict.fromkeys(rest[:j] + (union,) + rest[j:])), add))
    return out


def _bit_list(mask):
    out = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out


class _IntRelaxation:
    """The relaxed task of an int task: conditions (masks of alternative facts) and the
    relaxed operators waiting for them; the goal is the last operator."""

    def __init__(self, task):
        self.task = task
        relaxed = _relaxed_operators(task)
        condition_id = {}
        self.condition_facts = []
        op_conditions = []
        for conditions in [c for c, _ in relaxed] + [task.goal_masks]:
            ids = []
            for mask in conditions:
                if mask not in condition_id:
                    condition_id[mask] = len(self.condition_facts)
                    self.condition_facts.append(_bit_list(mask))
                ids.append(condition_id[mask])
            op_conditions.append(tuple(dict.fromkeys(ids)))
        self.op_conditions = op_conditions
        self.op_add = [tuple(_bit_list(add)) for _, add in relaxed] + [()]
        self.goal = len(relaxed)
        self.n_facts = len(task.facts)
        self.fact_conditions = [[] for _ in range(self.n_facts)]
        for cid, facts in enumerate(self.condition_facts):
            for f in facts:
                self.fact_conditions[f].append(cid)
        self.condition_ops = [[] for _ in self.condition_facts]
        for op_index, ids in enumerate(op_conditions):
            for cid in ids:
                self.condition_ops[cid].append(op_index)
        self.free_ops = [i for i, ids in enumerate(op_conditions) if not ids and i != self.goal]
        self.goal_unreachable = any(not m for m in task.goal_masks)

    def explore(self, state, combine_max):
        """Generalised Dijkstra from ``state``: (goal cost, achiever per fact, condition
        supports); an operator fires when its counter of unmet conditions reaches 0."""
        if self.goal_unreachable:
            return math.inf, None, None
        op_conditions = self.op_conditions
        counter = [len(ids) for ids in op_conditions]
        op_cost = [0] * len(counter)
        condition_done = [False] * len(self.condition_facts)
        support = [None] * len(self.condition_facts)
        best = {}
        achiever = {}
        heap = [(0, f) for f in _bit_list(state)]
        for _, f in heap:
            best[f] = 0
        op_add, goal = self.op_add, self.goal
        if not op_conditions[goal]:
            return 0, achiever, support
        fact_conditions, condition_ops = self.fact_conditions, self.condition_ops
        push, pop = heapq.heappush, heapq.heappop
        for op_index in self.free_ops:
            for f in op_add[op_index]:
                if 1 < best.get(f, math.inf):
                    best[f] = 1
                    achiever[f] = op_index
                    push(heap, (1, f))
        done = set()
        while heap:
            value, fact = pop(heap)
            if fact in done:
                continue
            done.add(fact)
            for cid in fact_conditions[fact]:
                if condition_done[cid]:
                    continue
                condition_done[cid] = True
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
                            return op_cost[goal], achiever, support
                        cost = op_cost[op_index] + 1
                        for f in op_add[op_index]:
                            if cost < best.get(f, math.inf):
                                best[f] = cost
                                achiever[f] = op_index
                                push(heap, (cost, f))
        return math.inf, achiever, support


class IntHMax(_IntRelaxation):
    """hmax with unit costs as a breadth-first sweep over layers: conditions are met in
    order of cost, so an operator whose last condition is met in layer k costs k, and its
    effects form layer k + 1 (no priority queue needed)."""

    name = "hmax"

    def __init__(self, task):
        super().__init__(task)
        self.counter = [len(ids) for ids in self.op_conditions]
        self.free_adds = [f for i in self.free_ops for f in self.op_add[i]]

    def __call__(self, state):
        if self.goal_unreachable:
            return math.inf
        goal = self.goal
        if not self.counter[goal]:
            return 0
        counter = self.counter[:]
        condition_done = bytearray(len(self.condition_facts))
        reached = bytearray(self.n_facts)
        layer = _bit_list(state)
        for f in layer:
            reached[f] = 1
        following = []
        for f in self.free_adds:
            if not reached[f]:
                reached[f] = 1
                following.append(f)
        fact_conditions, condition_ops, op_add = (
            self.fact_conditions,
            self.condition_ops,
            self.op_add,
        )
        cost = 0
        while layer:
            for fact in layer:
                for cid in fact_conditions[fact]:
                    if condition_done[cid]:
                        continue
                    condition_done[cid] = 1
                    for op_index in condition_ops[cid]:
                        counter[op_index] -= 1
                        if not counter[op_index]:
                            if op_index == goal:
                                return cost
                            for e in op_add[op_index]:
                                if not reached[e]:
                                    reached[e] = 1
                                    following.append(e)
            layer, following = following, []
            cost += 1
        return math.inf


class IntHAdd(_IntRelaxation):
    name = "hadd"

    def __call__(self, state):
        return self.explore(state, False)[0]


class IntHFF(_IntRelaxation):
    name = "hff"

    def __call__(self, state):
        value, achiever, support = self.explore(state, False)
        if value == math.inf:
            return value
        chosen = set()
        stack = [support[cid] for cid in self.op_conditions[self.goal]]
        seen = set()
        while stack:
            fact = stack.pop()
            if fact in seen or state >> fact & 1:
                continue
            seen.add(fact)
            op_index = achiever[fact]
            if op_index not in chosen:
                chosen.add(op_index)
                stack.extend(support[cid] for cid in self.op_conditions[op_index])
        return len(chosen)


class LMCut(_IntRelaxation):
    """Helmert and Domshlak's LM-cut: repeatedly compute hmax, take the cut of the
    justification graph between the state and the goal zone (the facts from which the goal
    is reached by operators of cost 0), add its cheapest cost and make its operators that
    much cheaper. Admissible and at least hmax.

    A condition with several alternative facts is a node of its own, reached from each of
    them by an operator of cost 0 (never in a cut, as it lies in the goal zone with its
    effect). The goal is an operator of cost 0 adding a goal node.
    """

    name = "lmcut"

    def __init__(self, task):
        super().__init__(task)
        n = self.n_facts
        # Nodes: facts 0..n-1, then one node per condition of several facts, then the goal.
        node_of_condition = []
        link_ops = []  # (pre node, add node) of cost 0
        extra = n
        for facts in self.condition_facts:
            if len(facts) == 1:
                node_of_condition.append(facts[0])
            else:
                node_of_condition.append(extra)
                link_ops.extend((f, extra) for f in facts)
                extra += 1
        self.goal_node = extra
        self.start_node = extra + 1
        self.n_nodes = extra + 2
        pre, add, base_cost = [], [], []
        for op_index, ids in enumerate(self.op_conditions):
            nodes = tuple(dict.fromkeys(node_of_condition[c] for c in ids)) or (self.start_node,)
            pre.append(nodes)
            if op_index == self.goal:
                add.append((self.goal_node,))
                base_cost.append(0)
            else:
                add.append(self.op_add[op_index])
                base_cost.append(1)
        for f, node in link_ops:
            pre.append((f,))
            add.append((node,))
            base_cost.append(0)
        self.pre, self.add, self.base_cost = pre, add, base_cost
        self.node_ops = [[] for _ in range(self.n_nodes)]
        for op_index, nodes in enumerate(pre):
            for node in nodes:
                self.node_ops[node].append(op_index)

    def _hmax(self, state_nodes, cost):
        """hmax of every node under ``cost``, and each operator's hmax-cost precondition."""
        INF = math.inf
        value = [INF] * self.n_nodes
        counter = [len(p) for p in self.pre]
        op_value = [0] * len(self.pre)
        heap = [(0, node) for node in state_nodes]
        for node in state_nodes:
            value[node] = 0
        done = [False] * self.n_nodes
        add, node_ops = self.add, self.node_ops
        push, pop = heapq.heappush, heapq.heappop
        while heap:
            v, node = pop(heap)
            if done[node]:
                continue
            done[node] = True
            for op_index in node_ops[node]:
                if v > op_value[op_index]:
                    op_value[op_index] = v
                counter[op_index] -= 1
                if counter[op_index] == 0:
                    reached = op_value[op_index] + cost[op_index]
                    for e in add[op_index]:
                        if reached < value[e]:
                            value[e] = reached
                            push(heap, (reached, e))
        return value, counter

    def __call__(self, state):
        if self.goal_unreachable:
            return math.inf
        cost = list(self.base_cost)
        state_nodes = _bit_list(state) + [self.start_node]
        pre, add = self.pre, self.add
        total = 0
        while True:
            value, counter = self._hmax(state_nodes, cost)
            if value[self.goal_node] == math.inf:
                return math.inf
            if value[self.goal_node] == 0:
                return total
            # Precondition choice: the precondition of highest hmax of each reached operator.
            pcf = [
                max(p, key=value.__getitem__) if counter[i] == 0 else None
                for i, p in enumerate(pre)
            ]
            by_pcf = [[] for _ in range(self.n_nodes)]
            for i, node in enumerate(pcf):
                if node is not None:
                    by_pcf[node].append(i)
            # Goal zone: backwards from the goal over operators of cost 0.
            goal_zone = {self.goal_node}
            achievers = {}
            for i, node in enumerate(pcf):
                if node is not None:
                    for e in add[i]:
                        achievers.setdefault(e, []).append(i)
            stack = [self.goal_node]
            while stack:
                e = stack.pop()
                for i in achievers.get(e, ()):
                    if cost[i] == 0 and pcf[i] not in goal_zone:
                        goal_zone.add(pcf[i])
                        stack.append(pcf[i])
            # Before the cut: forwards from the state without entering the goal zone.
            before = set(state_nodes)
            stack = list(state_nodes)
            cut = set()
            while stack:
                node = stack.pop()
                for i in by_pcf[node]:
                    for e in add[i]:
                        if e in goal_zone:
                            cut.add(i)
                        elif e not in before:
                            before.add(e)
                            stack.append(e)
            m = min(cost[i] for i in cut)
            total += m
            for i in cut:
                cost[i] -= m


class Blind:
    """0 in a goal state, else 1 (every action costs 1): admissible, and costs nothing."""

    name = "blind"

    def __init__(self, task):
        self.task = task

    def __call__(self, state):
        return 0 if self.task.goal_reached(state) else 1
