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
- ``lmcut``: Helmert and Domshlak's landmark-cut heuristic (int task only); admissible
  and at least ``hmax``; evaluated by the C++ module ``shoring_lmcut`` when it is built
  (:class:`CompiledLMCut`), by :class:`LMCut`, the reference, otherwise.
- ``blind``: 0 in a goal state, else 1; admissible, and costs nothing to evaluate.
- ``trips`` (shoring only, int task): the robot's trips to the heap, one block at a time;
  admissible, and exact on a tower no check turns down (see :class:`Trips`).

Each works on the set-based task of :mod:`.grounding` (the reference) and on the int task
of :mod:`.int_task` (what the searches use; a test checks that the two give the same
``hmax`` and ``hadd``). A state from which the goal cannot be reached even relaxed gets
``math.inf``.
"""

import heapq
import math

from .int_task import _bits

try:  # the compiled LM-cut (src_cpp/, built by catkin); without it the Python one is used
    import shoring_lmcut
except ImportError:
    shoring_lmcut = None

HEURISTICS = ("hadd", "hff", "hmax", "lmcut", "blind", "trips")
ADMISSIBLE = ("hmax", "lmcut", "blind", "trips")


class _Relaxation:
    """The structures every relaxed heuristic shares: conditions, and who waits for them."""

    def __init__(self, task, relaxed_ops=None, goal=None):
        """``relaxed_ops``: (conditions, add) pairs, each condition a set of alternative
        facts (default: the merged operators of a set-based task); ``goal``: conditions."""
        self.task = task
        condition_id = {}
        self.condition_ops = []  # condition -> operators waiting for it
        self.condition_options = []  # condition -> its facts
        self.fact_conditions = {}  # fact -> conditions it satisfies
        op_conditions = []
        if relaxed_ops is None:
            relaxed_ops, goal = _merge_alternatives(task.operators), task.goal_any
        for items in [conditions for conditions, _ in relaxed_ops] + [goal]:
            ids = []
            for options in items:
                if options not in condition_id:
                    condition_id[options] = len(self.condition_ops)
                    self.condition_ops.append([])
                    self.condition_options.append(tuple(options))
                    for fact in options:
                        self.fact_conditions.setdefault(fact, []).append(condition_id[options])
                ids.append(condition_id[options])
            op_conditions.append(tuple(dict.fromkeys(ids)))
        self.goal = len(relaxed_ops)  # the goal is the last pseudo-operator
        for op_index, ids in enumerate(op_conditions):
            for cid in ids:
                self.condition_ops[cid].append(op_index)
        self.op_conditions = op_conditions
        self.op_n_conditions = [len(ids) for ids in op_conditions]  # copied per evaluation
        self.op_add = [tuple(add) for _, add in relaxed_ops]
        self.n_conditions = len(self.condition_ops)
        self.free_ops = [i for i, ids in enumerate(op_conditions) if not ids]

    def explore(self, state, combine_max, left_out=()):
        """Costs of facts from ``state``; returns (goal cost, fact costs, achievers, supports).
        Operators in ``left_out`` never fire."""
        counter = self.op_n_conditions[:]
        for op_index in left_out:
            counter[op_index] = -1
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
            if counter[op_index] == 0:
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
    if name == "trips":
        return Trips(task)
    if hasattr(task, "goal_masks"):  # an int_task.IntTask
        lmcut = LMCut if shoring_lmcut is None else CompiledLMCut
        return {"hadd": IntHAdd, "hff": IntHFF, "hmax": IntHMax, "lmcut": lmcut}[name](task)
    if name == "lmcut":
        raise ValueError("lmcut needs the int task (int_task.IntTask)")
    return {"hadd": HAdd, "hff": HFF, "hmax": HMax}[name](task)


# -- the same heuristics over the int task (int_task.IntTask), and LM-cut -----------------


def _relaxed_operators(task):
    """(conditions, add, object) of the relaxed operators of an :class:`~.int_task.IntTask`:
    each condition a mask of alternative facts, ``object`` the interchangeable object the
    operator is about (or None). Operators of one schema and object with the same add
    effects that differ in one condition only are merged into one whose condition is the
    union of theirs (as :func:`_merge_alternatives` does; hmax, hadd and hff do not change)."""
    items = [(op.name, op.object, op.conditions, op.add) for op in task.operators]
    sizes, keys = {}, []
    for name, thing, conditions, add in items:
        op_keys = []
        for j in range(len(conditions)):
            key = (name, thing, add, j, conditions[:j] + conditions[j + 1 :])
            sizes[key] = sizes.get(key, 0) + 1
            op_keys.append(key)
        keys.append(op_keys)
    merged, out = {}, []
    for (_, thing, conditions, add), op_keys in zip(items, keys):
        best = max(op_keys, key=sizes.__getitem__, default=None)
        if best is None or sizes[best] < 2:
            out.append((tuple(dict.fromkeys(conditions)), add, thing))
            continue
        merged[best] = merged.get(best, 0) | conditions[best[3]]
    for (_, thing, add, j, rest), union in merged.items():
        out.append((tuple(dict.fromkeys(rest[:j] + (union,) + rest[j:])), add, thing))
    return out


class _IntRelaxation(_Relaxation):
    """The relaxation of an int task: facts are bit indices, a condition the set of bits of
    its mask, and a state is handed to :meth:`explore` as the list of its bits.

    Twins collapse: objects that are interchangeable and have the same facts in the state
    (the blocks still on the heap) keep one representative, the first; the operators and
    facts of the others are left out of the evaluation. When no operator names two such
    objects this changes neither hmax nor hadd nor h+: mapping every twin onto its
    representative maps each relaxed operator onto one of the representative that is no
    more expensive (the state's facts of twins are the same), so no fact gets dearer,
    and leaving operators out makes none cheaper. ``lmcut`` stays admissible (it is at
    most h+ of the smaller task, which is h+).
    """

    def __init__(self, task):
        relaxed = _relaxed_operators(task)
        # A condition met by an initial fact that no operator deletes (done(0), possibleDir)
        # holds in every reachable state: it is left out rather than met again and again.
        deleted = 0
        for op in task.operators:
            deleted |= op.delete
        always = task.initial & ~deleted

        def conditions(masks):
            return tuple(frozenset(_bits(m)) for m in masks if not m & always)

        super().__init__(
            task,
            [(conditions(c), tuple(_bits(add))) for c, add, _ in relaxed],
            conditions(task.goal_masks),
        )
        self.n_facts = len(task.facts)
        self.goal_unreachable = any(not m for m in task.goal_masks)
        self.collapse = bool(task.symmetry) and task.single_object
        self.ops_of_object = {}
        for op_index, (_, _, thing) in enumerate(relaxed):
            if thing is not None:
                self.ops_of_object.setdefault(thing, []).append(op_index)

    def _reduced(self, state):
        """The state without the facts of twins, and the relaxed operators to leave out."""
        if not self.collapse:
            return state, ()
        left_out = []
        for thing in self.task.twins(state):
            state &= ~self.task.object_mask(*thing)
            left_out.extend(self.ops_of_object.get(thing, ()))
        return state, left_out


class IntHMax(_IntRelaxation):
    """hmax with unit costs as a breadth-first sweep over layers: conditions are met in
    order of cost, so an operator whose last condition is met in layer k costs k, and its
    effects form layer k + 1 (no priority queue needed).

    A condition that many operators wait for (``position(tower,_,_)``, met in nearly every
    state) is a gate: it is not counted down in each of them; an operator whose other
    conditions are met waits at its first open gate and fires when the last one opens.
    """

    name = "hmax"
    GATE_FAN_OUT = 100

    def __init__(self, task):
        super().__init__(task)
        gates = {cid for cid, ops in enumerate(self.condition_ops) if len(ops) >= self.GATE_FAN_OUT}
        self.gates_of = [tuple(c for c in ids if c in gates) for ids in self.op_conditions]
        self.counter = [
            len(ids) - len(self.gates_of[i]) for i, ids in enumerate(self.op_conditions)
        ]
        self.gated_from_start = [
            i for i, gated in enumerate(self.gates_of) if gated and not self.counter[i]
        ]
        # Lists and tuples indexed by fact and condition: the inner loop's lookups.
        self.by_fact = [tuple(self.fact_conditions.get(f, ())) for f in range(self.n_facts)]
        self.ops_by_condition = [
            () if cid in gates else tuple(ops) for cid, ops in enumerate(self.condition_ops)
        ]
        self.is_gate = bytearray(cid in gates for cid in range(self.n_conditions))
        self.adds = [tuple(add) for add in self.op_add]

    def __call__(self, state):
        if self.goal_unreachable:
            return math.inf
        goal = self.goal
        if not self.op_conditions[goal]:
            return 0
        counter = self.counter[:]
        state, left_out = self._reduced(state)
        for op_index in left_out:
            counter[op_index] = -1  # never reaches 0
        condition_done = bytearray(self.n_conditions)
        reached = bytearray(self.n_facts)
        layer = _bits(state)
        for f in layer:
            reached[f] = 1
        following = []
        for op_index in self.free_ops:
            if op_index == goal or counter[op_index] < 0:
                continue
            for f in self.op_add[op_index]:
                if not reached[f]:
                    reached[f] = 1
                    following.append(f)
        waiting = {}  # gate -> operators whose other conditions are met
        gates_of = self.gates_of
        for op_index in self.gated_from_start:
            if not counter[op_index]:
                waiting.setdefault(gates_of[op_index][0], []).append(op_index)
        by_fact, ops_by_condition, adds = self.by_fact, self.ops_by_condition, self.adds
        is_gate = self.is_gate
        cost = 0
        while layer:
            for fact in layer:
                for cid in by_fact[fact]:
                    if condition_done[cid]:
                        continue
                    condition_done[cid] = 1
                    if is_gate[cid]:
                        ready = waiting.pop(cid, ())
                    else:
                        ready = []
                        for op_index in ops_by_condition[cid]:
                            left = counter[op_index] - 1
                            counter[op_index] = left
                            if not left:
                                ready.append(op_index)
                    for op_index in ready:
                        gate = next((g for g in gates_of[op_index] if not condition_done[g]), None)
                        if gate is not None:
                            waiting.setdefault(gate, []).append(op_index)
                            continue
                        if op_index == goal:
                            return cost
                        for e in adds[op_index]:
                            if not reached[e]:
                                reached[e] = 1
                                following.append(e)
            layer, following = following, []
            cost += 1
        return math.inf


class IntHAdd(_IntRelaxation):
    name = "hadd"

    def __call__(self, state):
        state, left_out = self._reduced(state)
        return self.explore(_bits(state), False, left_out)[0]


class IntHFF(_IntRelaxation):
    name = "hff"

    def __call__(self, state):
        state, left_out = self._reduced(state)
        facts = _bits(state)
        value, _, achiever, support = self.explore(facts, False, left_out)
        if value == math.inf:
            return value
        return len(HFF.relaxed_plan(self, frozenset(facts), achiever, support))


class LMCut(_IntRelaxation):
    """Helmert and Domshlak's LM-cut: repeatedly compute hmax, take the cut of the
    justification graph between the state and the goal zone (the facts from which the goal
    is reached by operators of cost 0), add its cheapest cost and make its operators that
    much cheaper. Admissible and at least hmax.

    A condition with several alternative facts is a node of its own, reached from each of
    them by an operator of cost 0 (never in a cut, as it lies in the goal zone with its
    effect). The goal is an operator of cost 0 adding a goal node.

    As Fast Downward computes it: hmax once per state with a supporter (the precondition
    of highest hmax, the one met last) per operator; after each cut only the cut's
    operators are cheaper, so hmax is updated from their effects on (values only fall,
    and an operator is looked at again only when its supporter fell). Each node keeps the
    operators it supports, so the search for the cut follows only the justification
    graph's edges. The operators are flat tables of ints built once; a call allocates a
    few lists of their size.
    """

    name = "lmcut"

    def __init__(self, task):
        super().__init__(task)
        n = self.n_facts
        # Nodes: facts 0..n-1, then one node per condition of several facts, then the goal.
        node_of_condition = []
        link_ops = []  # (pre node, add node) of cost 0
        extra = n
        for facts in self.condition_options:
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
                add.append(tuple(self.op_add[op_index]))
                base_cost.append(1)
        for f, node in link_ops:
            pre.append((f,))
            add.append((node,))
            base_cost.append(0)
        self._index(pre, add, base_cost)

    @classmethod
    def from_tables(cls, n_facts, pre, add, cost):
        """LM-cut of a relaxed task given as tables (hand-made tasks in the tests): nodes
        ``0 .. n_facts - 1`` are facts, ``n_facts`` the goal, ``n_facts + 1`` the start
        (the precondition of an operator without one); ``pre[i]``, ``add[i]``: operator i's
        nodes, ``cost[i]`` its cost. A state is an int over the facts' bits."""
        self = cls.__new__(cls)
        self.goal_unreachable = self.collapse = False
        self.n_facts = n_facts
        self.goal_node, self.start_node, self.n_nodes = n_facts, n_facts + 1, n_facts + 2
        self._index([tuple(p) for p in pre], [tuple(a) for a in add], list(cost))
        return self

    def _index(self, pre, add, base_cost):
        self.pre, self.add, self.base_cost = tuple(pre), tuple(add), base_cost
        self.n_pre = [len(p) for p in pre]
        node_ops = [[] for _ in range(self.n_nodes)]
        achievers = [[] for _ in range(self.n_nodes)]
        for op_index, nodes in enumerate(pre):
            for node in nodes:
                node_ops[node].append(op_index)
            for node in add[op_index]:
                achievers[node].append(op_index)
        self.node_ops = tuple(tuple(ops) for ops in node_ops)
        self.achievers = tuple(tuple(ops) for ops in achievers)
        self._finish()

    def _finish(self):
        """Called once the tables are built (the compiled variant loads them)."""

    def __call__(self, state):
        if self.goal_unreachable:
            return math.inf
        state, left_out = self._reduced(state)
        state_nodes = _bits(state)
        state_nodes.append(self.start_node)
        pre, add, node_ops, achievers = self.pre, self.add, self.node_ops, self.achievers
        push, pop = heapq.heappush, heapq.heappop
        INF = math.inf
        cost = self.base_cost[:]
        # -- hmax from the state, with supporters ------------------------------------------
        value = [INF] * self.n_nodes
        counter = self.n_pre[:]
        for op_index in left_out:
            counter[op_index] = -1  # never reaches 0
        supporter = [-1] * len(pre)  # -1: not reached
        support_value = [0] * len(pre)
        supported = [[] for _ in range(self.n_nodes)]  # node -> operators it supports
        for node in state_nodes:
            value[node] = 0
        heap = [(0, node) for node in state_nodes]
        while heap:
            v, node = pop(heap)
            if v > value[node]:
                continue  # an older entry
            for op_index in node_ops[node]:
                left = counter[op_index] - 1
                counter[op_index] = left
                if left:
                    continue
                # Nodes leave the heap in order of value: the last precondition met is
                # one of highest hmax.
                supporter[op_index] = node
                support_value[op_index] = v
                supported[node].append(op_index)
                reached = v + cost[op_index]
                for e in add[op_index]:
                    if reached < value[e]:
                        value[e] = reached
                        push(heap, (reached, e))
        goal_node = self.goal_node
        if value[goal_node] == INF:
            return INF
        total = 0
        while value[goal_node]:
            # -- the goal zone: backwards from the goal over operators of cost 0 ------------
            zone = bytearray(self.n_nodes)  # 1: goal zone, 2: before the cut
            zone[goal_node] = 1
            stack = [goal_node]
            while stack:
                for op_index in achievers[stack.pop()]:
                    node = supporter[op_index]
                    if node >= 0 and not cost[op_index] and zone[node] != 1:
                        zone[node] = 1
                        stack.append(node)
            # -- the cut: forwards from the state, over supporters, up to the goal zone -----
            cut = []
            stack = state_nodes[:]
            for node in stack:
                zone[node] = 2
            while stack:
                for op_index in supported[stack.pop()]:
                    effects = add[op_index]
                    for e in effects:
                        if zone[e] == 1:
                            cut.append(op_index)
                            break
                    else:
                        for e in effects:
                            if not zone[e]:
                                zone[e] = 2
                                stack.append(e)
            m = min(cost[op_index] for op_index in cut)
            total += m
            # -- hmax again, from the effects of the cheaper operators ----------------------
            for op_index in cut:
                cost[op_index] -= m
                reached = support_value[op_index] + cost[op_index]
                for e in add[op_index]:
                    if reached < value[e]:
                        value[e] = reached
                        heap.append((reached, e))
            heapq.heapify(heap)
            while heap:
                v, node = pop(heap)
                if v > value[node]:
                    continue
                for op_index in tuple(supported[node]):
                    if support_value[op_index] <= v:
                        continue
                    best = max(pre[op_index], key=value.__getitem__)
                    new_value = value[best]
                    if best != node:
                        supported[node].remove(op_index)
                        supported[best].append(op_index)
                        supporter[op_index] = best
                    support_value[op_index] = new_value
                    reached = new_value + cost[op_index]
                    for e in add[op_index]:
                        if reached < value[e]:
                            value[e] = reached
                            push(heap, (reached, e))
        return total


class CompiledLMCut(LMCut):
    """:class:`LMCut` evaluated by the extension module ``shoring_lmcut`` (src_cpp/), which
    follows the Python code step by step, ties included, so the values are the same
    (test_lmcut.py); this class builds the tables and collapses twins and, per call, the
    state's bytes; the module's core allocates nothing once warmed up. ImportError when the
    module is not built; ValueError when the costs add up to more than its 32-bit values
    hold."""

    def _finish(self):
        if shoring_lmcut is None:
            raise ImportError("the module shoring_lmcut is not built (catkin build this package)")
        self.core = shoring_lmcut.LMCut(
            self.n_nodes,
            self.n_facts,
            self.goal_node,
            self.start_node,
            self.pre,
            self.add,
            self.base_cost,
        )
        self.n_bytes = (self.n_facts + 7) // 8

    def __call__(self, state):
        if self.goal_unreachable:
            return math.inf
        state, left_out = self._reduced(state)
        return self.core(state.to_bytes(self.n_bytes, "little"), left_out)


class Blind:
    """0 in a goal state, else 1 (every action costs 1): admissible, and costs nothing."""

    name = "blind"

    def __init__(self, task):
        self.task = task

    def __call__(self, state):
        return 0 if self.task.goal_reached(state) else 1


class Trips:
    """A lower bound for the shoring domain that sees what the delete relaxation does not:
    the robot holds one block at a time, grabs at the heap and puts at the tower.

    With ``d`` the highest level done, ``L`` the goal's (``done(L)``), ``k`` blocks per
    level, ``r`` the blocks still to put (``k (L - d)`` less those on level ``d + 1``) and
    ``g = r - held`` those still to grab, every plan has ``L - d`` finishLevel, ``r`` puts,
    ``g`` grabs and moves between them: a grab needs the robot at the heap, a put and
    finishLevel at the tower, two grabs need a put between them (grabFromHeap wants the
    gripper empty), and the plan ends with finishLevel, at the tower. So each of the ``g``
    visits to the heap costs a move there and one back, less the move there when the robot
    stands at the heap with the gripper empty (its first grab may be there), plus the move
    back when it stands at the heap now: moves >= ``2g`` from the tower, ``2g + 1`` from the
    heap holding a block, ``max(2g - 1, 1)`` from the heap without one. The sum is ``9L``
    in the initial state of a 2-block tower, the length of its shortest plan. Rejected
    checks and infeasible positions only remove actions, so it stays a lower bound. A state
    with fewer blocks on the heap than ``g`` (blocks never go back) is a dead end.
    """

    name = "trips"

    def __init__(self, task):
        problem = task.problem
        tower = problem.parameters.get("tower")
        goal = problem.goal
        if (
            not problem.domain.name.startswith("shoring")
            or tower is None
            or len(goal) != 1
            or goal[0][0] != "done"
            or type(goal[0][1]) is not int
        ):
            raise ValueError(
                f"trips needs a shoring problem with the goal done(L) (problem {problem.name})"
            )
        self.task = task
        self.goal_level = goal[0][1]
        self.per_level = tower.blocks_per_level
        # Per fact bit: what it says (kind, level); facts of no interest are left out.
        self.done_level, self.tower_level = {}, {}
        self.held = self.heap = self.at_heap = 0
        for bit, fact in enumerate(task.facts):
            if fact[0] == "done":
                self.done_level[bit] = fact[1]
            elif fact[0] == "block" and fact[2] == "tower":
                self.tower_level[bit] = fact[3]
            elif fact[0] == "block" and fact[2] == "grab":
                self.held |= 1 << bit
            elif fact[0] == "block" and fact[2] == "heap":
                self.heap |= 1 << bit
            elif fact[0] == "position" and fact[1] == "heap":
                self.at_heap |= 1 << bit
        self.done_mask = sum(1 << b for b in self.done_level)
        self.tower_mask = sum(1 << b for b in self.tower_level)

    def __call__(self, state):
        done = max((self.done_level[b] for b in _bits(state & self.done_mask)), default=0)
        finishes = self.goal_level - done
        if finishes <= 0:
            return 0
        placed = sum(1 for b in _bits(state & self.tower_mask) if self.tower_level[b] > done)
        puts = self.per_level * finishes - placed
        held = 1 if state & self.held else 0
        grabs = max(0, puts - held)
        if grabs > (state & self.heap).bit_count():
            return math.inf
        if not state & self.at_heap:
            moves = 2 * grabs
        elif held:
            moves = 2 * grabs + 1
        else:
            moves = max(2 * grabs - 1, 1)
        return finishes + puts + grabs + moves
