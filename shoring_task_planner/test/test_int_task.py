"""The int task (bitset states, symmetry), its heuristics (LM-cut among them) and the orbit search,
each against the set-based reference of grounding.py / heuristics.py."""

import random
from collections import deque

import pytest
from conftest import problem_path
from plan_checks import reaches_goal

from shoring_task_planner.domains import shoring
from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.grounding import ground
from shoring_task_planner.heuristics import make_heuristic
from shoring_task_planner.int_task import IntTask, symmetry_classes
from shoring_task_planner.problem_io import load_problem, load_problem_text
from shoring_task_planner.search import SearchLimits, SearchOptions, Verdict, run_search
from shoring_task_planner.search.best_first import best_first
from shoring_task_planner.verifiers import CachingVerifier

NONE = SearchOptions.parse("none")
# The rule numbers positions as make_problem and the grounding do: tower()'s 8 positions,
# of which the odd ones face a slot, and the 4 of the thesis (all four face one).
RULE = shoring.ThesisPlacementRule(robot_positions=8)
RULE_P4 = shoring.ThesisPlacementRule(robot_positions=4)
FILES = [
    "shoring_table6_1_variant2.yaml",
    "shoring_table6_1_variant4.yaml",
    "jenga_two_levels.yaml",
    "logistics_table6_3_variant1.yaml",
    "logistics_table6_3_variant3.yaml",
]


def tower(levels, positions=8, grab=2, per_level=2):
    text = make_problem_text(levels, per_level, positions, grab)
    return load_problem_text(text, f"tower_{levels}.yaml")


def _random_states(task, count, seed, length=40):
    """Reference states (frozensets) met on random walks."""
    rng = random.Random(seed)
    found = []
    while len(found) < count:
        state = task.initial
        for _ in range(length):
            found.append(state)
            successors = sorted(
                {op.apply(state) for op in task.applicable(state)},
                key=lambda s: sorted(map(str, s)),
            )
            if not successors:
                break
            state = rng.choice(successors)
    return found[:count]


@pytest.mark.parametrize("problem", [load_problem(problem_path(n)) for n in FILES] + [tower(2)])
def test_int_successors_equal_the_reference_on_random_states(problem):
    reference, task = ground(problem), IntTask(problem)
    for state in _random_states(reference, 300, seed=5):
        bits = task.mask(state)
        assert frozenset(task.atoms(bits)) == state
        assert task.goal_reached(bits) == reference.goal_reached(state)
        expected = {}
        for op in reference.applicable(state):
            expected.setdefault(op.apply(state), set()).add(op.action)
        got = {}
        for op in task.applicable(bits):
            got.setdefault(frozenset(task.atoms(op.apply(bits))), set()).add(op.action(bits))
        assert set(got) == set(expected)
        for successor, actions in got.items():
            assert actions <= expected[successor]  # the action named is one of the reference's


def test_only_effect_variables_are_enumerated():
    problem = tower(10)
    counts = {}
    for op in IntTask(problem).operators:
        counts[op.name] = counts.get(op.name, 0) + 1
    # putParallel(A,B,LEVEL,POS,DIR): B and DIR are sets; putFirst's PRE_LEV a group. Levels
    # run to 11, the largest number of the problem (8 positions) being smaller.
    assert counts["putParallel"] == 20 * 11 * 2
    assert counts["putFirst"] == 20 * 11 * 2 * 2
    assert len(ground(tower(2)).operators) > 5 * len(IntTask(tower(2)).operators)


def test_blocks_are_the_interchangeable_objects_and_logistics_has_none():
    problem = tower(3)
    task = IntTask(problem)
    assert task.classes == [problem.parameters["tower"].blocks]
    assert IntTask(problem, symmetric=False).classes == []
    logistics = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    facts = ground(logistics).facts
    assert all(len(c) > 1 for c in symmetry_classes(logistics, facts))
    # A goal that names a block sets it apart from the others.
    import dataclasses

    named = dataclasses.replace(problem, goal=problem.goal + (("block", "b2", "grab", 0, 0),))
    assert "b2" not in IntTask(named).classes[0]


def _permute(atoms, mapping):
    return [tuple(mapping.get(x, x) for x in atom) for atom in atoms]


def test_canonical_states_are_one_per_orbit():
    problem = tower(3)
    reference, task = ground(problem), IntTask(problem)
    blocks = list(problem.parameters["tower"].blocks)
    rng = random.Random(11)
    for state in _random_states(reference, 200, seed=2):
        bits = task.mask(state)
        canonical = task.canonical(bits)
        assert task.canonical(canonical) == canonical
        assert task.goal_reached(canonical) == task.goal_reached(bits)
        shuffled = blocks[:]
        rng.shuffle(shuffled)
        image = task.mask(_permute(state, dict(zip(blocks, shuffled))))
        assert task.canonical(image) == canonical
        # The canonical state is a member of the orbit: some renaming maps the state onto it.
        atoms = task.atoms(canonical)
        assert sorted(a[0] for a in atoms) == sorted(a[0] for a in state)


def _distances_to_goal(task, state, limit=60):
    """h*: breadth-first over the orbits from ``state`` (exact: see best_first.py)."""
    start = task.canonical(state)
    depth = {start: 0}
    queue = deque([start])
    while queue:
        current = queue.popleft()
        if task.goal_reached(current):
            return depth[current]
        if depth[current] >= limit:
            continue
        for op in task.applicable(current):
            successor = task.canonical(op.apply(current))
            if successor not in depth:
                depth[successor] = depth[current] + 1
                queue.append(successor)
    return float("inf")


@pytest.mark.parametrize(
    "problem",
    [
        load_problem(problem_path("shoring_table6_1_variant4.yaml")),
        load_problem(problem_path("logistics_table6_3_variant1.yaml")),
        tower(1),
    ],
)
def test_int_heuristics_agree_with_the_reference_and_lmcut_is_admissible(problem):
    reference, task = ground(problem), IntTask(problem)
    ref = {n: make_heuristic(n, reference) for n in ("hmax", "hadd")}
    ints = {n: make_heuristic(n, task) for n in ("hmax", "hadd", "hff", "lmcut", "blind")}
    states = _random_states(reference, 60, seed=9)
    above_hmax = 0
    for state in states:
        bits = task.mask(state)
        values = {n: h(bits) for n, h in ints.items()}
        assert values["hmax"] == ref["hmax"](state)
        assert values["hadd"] == ref["hadd"](state)
        assert values["hmax"] <= values["hff"] <= values["hadd"]
        assert values["hmax"] <= values["lmcut"] <= _distances_to_goal(task, bits)
        assert values["blind"] == (0 if task.goal_reached(bits) else 1)
        above_hmax += values["lmcut"] > values["hmax"]
    assert above_hmax > len(states) // 4  # LM-cut is the stronger bound, not just equal


@pytest.mark.parametrize(
    "levels, heuristics",
    [
        (1, ("lmcut", "hmax", "blind", "trips")),
        (2, ("lmcut", "hmax", "trips")),
        (4, ("hmax", "trips")),
    ],
)
def test_astar_plans_small_towers_in_the_known_optimal_length(levels, heuristics):
    problem = tower(levels)
    for heuristic in heuristics:
        for checks in ("lazy", "eager"):
            result = run_search("astar", problem, NONE, RULE, heuristic=heuristic, checks=checks)
            assert result.found and reaches_goal(problem, result.plan)
            assert len(result.plan) == 4 * 2 * levels + levels  # 4N + N/2, N = 2 levels
            assert result.extra["symmetric_objects"] == 2 * levels


def test_astar_proves_no_shorter_plan_of_a_3_level_tower_exists():
    result = run_search(
        "astar", tower(3), SearchOptions.parse("length"), RULE, length_bound=25, heuristic="blind"
    )
    assert result.status == "exhausted" and "26 actions" in result.message


def test_symmetry_gives_the_same_length_as_the_plain_search():
    problem = tower(2, positions=4)
    task = IntTask(problem, symmetric=False)
    with_symmetry = run_search("astar", problem, NONE, RULE_P4, heuristic="hmax")
    plain = best_first(
        problem,
        NONE,
        RULE_P4,
        None,
        SearchLimits(),
        None,
        "hmax",
        priority=lambda g, h: g + h,
        search_name="astar",
        reopen=True,
        task=task,
    )
    assert plain.extra["symmetric_objects"] == 0
    assert len(plain.plan) == len(with_symmetry.plan) == 18
    assert with_symmetry.expansions < plain.expansions


class _NoHeapB1:
    """Block b1 cannot be reached on the heap: not symmetric in blocks, and says so by not
    declaring ``symmetric``."""

    def query_key(self, state, action):
        return (action,) if action[0] == "moveTo" else RULE_P4.query_key(state, action)

    def __call__(self, state, action):
        if action[:3] == ("moveTo", "heap", "b1"):
            return Verdict(False, "b1 is out of reach")
        return RULE_P4(state, action)


@pytest.mark.parametrize("checks", ["lazy", "eager"])
def test_a_verifier_that_tells_blocks_apart_turns_symmetry_off(checks):
    problem = load_problem_text(
        make_problem_text(1, 2, 4, 2).replace("[b1, b2]", "[b1, b2, b3]"), "three_blocks.yaml"
    )
    result = run_search("astar", problem, NONE, _NoHeapB1(), heuristic="hmax", checks=checks)
    assert result.extra["symmetric_objects"] == 0
    assert result.found and len(result.plan) == 9
    assert not any(a[:3] == ("moveTo", "heap", "b1") for a in result.plan)
    # The thesis rule through the cache keeps its symmetry.
    cached = run_search("astar", problem, NONE, CachingVerifier(RULE_P4), heuristic="hmax")
    assert cached.extra["symmetric_objects"] == 3 and len(cached.plan) == 9


def test_lmcut_is_offered_by_name_and_proves_optimal_plans():
    problem = load_problem(problem_path("logistics_table6_3_variant3.yaml"))
    result = run_search("astar", problem, NONE, None, heuristic="lmcut")
    assert result.found and len(result.plan) == 10 and reaches_goal(problem, result.plan)
    with pytest.raises(ValueError, match="lmcut needs the int task"):
        make_heuristic("lmcut", ground(problem))


@pytest.mark.parametrize("problem", [tower(3), load_problem(problem_path("jenga_two_levels.yaml"))])
def test_the_successor_generator_and_the_symmetric_pruning_lose_no_orbit(problem):
    reference, task = ground(problem), IntTask(problem)
    assert task.classes
    for state in _random_states(reference, 150, seed=4):
        bits = task.canonical(task.mask(state))
        every = [op for op in task.operators if op.applicable(bits)]
        assert task.applicable(bits) == every
        kept = task.expansion_ops(bits)
        assert set(kept) <= set(every)
        orbits = {task.canonical(op.apply(bits)) for op in every}
        assert {task.canonical(op.apply(bits)) for op in kept} == orbits


def test_lazy_astar_learns_from_the_last_search_and_stays_optimal():
    problem = tower(3)
    eager = run_search("astar", problem, NONE, RULE, heuristic="blind", checks="eager")
    lazy = run_search("astar", problem, NONE, RULE, heuristic="blind", checks="lazy")
    assert len(lazy.plan) == len(eager.plan) == 27 and reaches_goal(problem, lazy.plan)
    assert lazy.extra["plans"] == lazy.rejected + 1 > 2
    # Each search after the first is guided by C - g of the last one: a later search expands
    # under a fifth of what the first did, on average (of 8 positions 4 face no slot: 12
    # plans are turned down here, and the later searches together expand about as much as
    # the first).
    first = run_search("astar", problem, NONE, None, heuristic="blind")
    later = lazy.expansions - first.expansions
    assert 0 < later / lazy.rejected < first.expansions / 5


@pytest.mark.parametrize(
    "problem",
    [
        tower(1),
        tower(2),
        tower(2, positions=4, grab=1),
        tower(1, positions=6, per_level=3),
        load_problem_text(
            make_problem_text(2, 2, 4, 2, ["possiblePos(tower,n,2)", "possiblePos(heap,b1,1)"]),
            "infeasible.yaml",
        ),
        load_problem(problem_path("jenga_two_levels.yaml")),
    ],
    ids=["1_level", "2_levels", "2_levels_p4_g1", "jenga_1_level", "infeasible", "jenga_2"],
)
def test_trips_is_admissible_and_exact_at_the_start(problem):
    """The trips bound never exceeds the optimal cost (breadth-first over the orbits) on
    states of random walks, is above hmax and LM-cut on most of them, and is the optimal
    length in the initial state."""
    task = IntTask(problem)
    reference = ground(problem)
    trips, lmcut = make_heuristic("trips", task), make_heuristic("lmcut", task)
    stronger = 0
    states = _random_states(reference, 80, seed=13)
    for state in states:
        bits = task.mask(state)
        value, optimal = trips(bits), _distances_to_goal(task, bits)
        assert value <= optimal, (sorted(map(str, state)), value, optimal)
        stronger += value > lmcut(bits)
    assert stronger > len(states) // 2
    assert trips(task.initial) == _distances_to_goal(task, task.initial)


def test_trips_needs_a_shoring_tower():
    with pytest.raises(ValueError, match="trips needs a shoring problem with the goal done"):
        make_heuristic(
            "trips", IntTask(load_problem(problem_path("logistics_table6_3_variant1.yaml")))
        )


def test_astar_with_trips_expands_little_more_than_the_plan():
    for levels in (2, 5):
        problem = tower(levels)
        trips = run_search("astar", problem, NONE, None, heuristic="trips")
        hmax = run_search("astar", problem, NONE, None, heuristic="hmax")
        assert len(trips.plan) == len(hmax.plan) == 9 * levels
        assert trips.expansions < hmax.expansions // 5


@pytest.mark.parametrize("checks", ["lazy", "eager"])
def test_astar_places_from_the_positions_that_face_the_slots_of_8(checks):
    """Of 8 tower positions the odd ones face the slots (the grounding's numbering): a plan
    that stood at 2 or 4 to put a block, as the thesis's numbering of 4 would, could not be
    executed."""
    problem = tower(2)
    result = run_search("astar", problem, NONE, RULE, heuristic="hmax", checks=checks)
    assert result.found and reaches_goal(problem, result.plan)
    stands = {a[3] for a in result.plan if a[:3] == ("moveTo", "tower", "n")}
    assert stands and stands <= {1, 3, 5, 7}, result.plan
