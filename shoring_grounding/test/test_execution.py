"""The executor's core: expected states, observation -> state, comparison, the plan runner.

The runner is driven against a small world kept in poses (blocks on slots, on the floor or at
the gripper; the robot at a grounded position) with the faults of the mission: a block that
slips out of the gripper, an obstacle at a tower position, an arm goal that fails once. Plans
and replans come from the real planner (depth-first search, the placement rule of thesis 6.1).
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from shoring_common.terms import parse_atom

from shoring_grounding import execution as ex
from shoring_grounding.grounding import Grounding
from shoring_grounding.transforms import transform
from shoring_grounding.world import load_world_text
from shoring_task_planner.domains import shoring
from shoring_task_planner.search import SearchOptions, Verdict, depth_first

WORLD = """
frame: map
block_size_m: [0.10, 0.60, 0.10]
blocks: [a, b, c, d, e]
areas:
  tower_area: {pose: [10.0, 8.0, 0.0], size_m: [4.0, 4.0]}
  heap_area: {pose: [4.0, 8.0, 0.0], size_m: [4.0, 5.0]}
tower: {name: t1, area: tower_area, pose: [2.0, 2.0, 0.0], blocks_per_level: 2,
        max_levels: 4, robot_positions: 4, standoff_m: 0.9}
heap:
  name: h1
  area: heap_area
  pose: [2.0, 2.5, 0.0]
  slots: [[0.0, -2.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0]]
  grab_positions: 2
  standoff_m: 0.8
"""


@pytest.fixture(scope="module")
def grounding():
    return Grounding(load_world_text(WORLD, "mission_world.yaml"))


@pytest.fixture(scope="module")
def grounding8():
    """The same world with eight robot positions around the tower."""
    text = WORLD.replace("robot_positions: 4", "robot_positions: 8")
    return Grounding(load_world_text(text, "mission_world8.yaml"))


def problem_of(blocks="abcd", robot_positions=4):
    spec = shoring.TowerSpec(tuple(blocks), 2, robot_positions=robot_positions)
    return shoring.problem(spec, name="mission")


GRIPPER = transform(11.0, 9.0, 0.6, 0.0)  # wherever the arm holds a block: above the floor


class PoseWorld:
    """Blocks and robot as poses; actions move them; faults as the scenarios give them."""

    def __init__(
        self, grounding, problem, slip=None, blocked=(), arm_fails_at=None, unreachable=()
    ):
        self.g = grounding
        self.robot = ("position", "tower", "n", 1)
        self.blocks = {b: ("heap",) for b in problem.parameters["tower"].blocks}
        self.slip = slip
        self.blocked = set(blocked)
        # positions the check finds a path to but move_base never arrives at (oscillating)
        self.unreachable = set(unreachable)
        self.arm_goals = 0
        self.arm_fails_at = arm_fails_at
        self.executed = []

    def block_matrix(self, block):
        where = self.blocks[block]
        if where[0] == "heap":
            return self.g.world_matrix(self.g.heap_slot_frame(self.g.world.heap_slot_of(block) + 1))
        if where[0] == "tower":
            _t, level, slot, direction = where
            return self.g.world_matrix(self.g.tower_slot_frame(level, direction, slot))
        if where[0] == "grab":
            return GRIPPER
        return where[1]  # on the floor

    def execute(self, action, _state):
        self.executed.append(action)
        name = action[0]
        held = [b for b, w in self.blocks.items() if w[0] == "grab"]
        if name == "moveTo":
            target = ("position", *action[1:])
            if target in self.blocked:
                return False, "move_base aborted: no path to the goal"
            if target in self.unreachable:
                self.robot = ("here",)
                return False, "move_base aborted: oscillating"
            if held and held[0] == self.slip:
                self.blocks[held[0]] = ("floor", transform(9.3, 7.7, 0.05, 0.7))
                self.slip = None
            self.robot = target
            return True, "reached"
        if name in ("grabFromHeap", "putFirst", "putParallel"):
            self.arm_goals += 1
            if self.arm_goals == self.arm_fails_at:
                return False, "execution_failed: injected"
        if name == "grabFromHeap":
            self.blocks[action[1]] = ("grab",)
            return True, "held"
        if name == "putFirst":
            _n, block, level, slot, direction = action
            self.blocks[block] = ("tower", level, slot, direction)
            return True, "released"
        if name == "putParallel":
            _n, block, _other, level, slot, direction = action
            self.blocks[block] = ("tower", level, slot, direction)
            return True, "released"
        return True, "no motion"

    def observation(self):
        if self.robot == ("here",):  # stuck half way, at no named position
            robot = transform(9.0, 6.0, 0.0, 0.3)
        else:
            robot = self.g.world_matrix(self.g.robot_frame_of(self.robot))
        blocks = {b: self.block_matrix(b) for b in self.blocks}
        return ex.Observation(blocks, robot, GRIPPER)


class Verifier:
    """A stand-in for the geometric check: no path to a blocked robot position; a block is put
    only onto a slot at most 0.8 m away and 50 degrees off the robot's heading. With four robot
    positions that is the rule of thesis 6.1; with eight, a slot is reachable from three.
    """

    def __init__(self, grounding, blocked):
        self.g = grounding
        self.blocked = blocked

    def __call__(self, state, action):
        if action[0] == "moveTo":
            if ("position", *action[1:]) in self.blocked:
                return Verdict(False, "no path")
            return Verdict(True)
        if action[0] not in ("putFirst", "putParallel"):
            return Verdict(True)
        level, slot, direction = action[-3:]
        [robot] = state.of("position")
        if robot[1] != "tower":
            return Verdict(False, "not at the tower")
        frame = self.g.tower_slot_frame(level, direction, slot)
        target = self.g.pose(frame, relative_to=self.g.robot_frame_of(robot))
        reachable = math.hypot(target.x, target.y) <= 0.8
        reachable = reachable and abs(math.atan2(target.y, target.x)) <= math.radians(50)
        return Verdict(reachable, "" if reachable else "no_ik_solution")


def run(grounding, problem, world, max_replans=3, blocked_before_plan=()):
    spec = ex.TowerSpec.from_problem(problem)
    first = depth_first(problem, SearchOptions(), Verifier(grounding, set(blocked_before_plan)))
    runner = ex.MissionRunner(problem, max_replans=max_replans)
    command = runner.start(first.found, first.plan)
    seen, replans = [], []
    runner.replan_commands = replans  # for the tests to read
    while not isinstance(command, ex.Finish):
        seen.append(type(command).__name__)
        if isinstance(command, ex.Execute):
            ok, outcome = world.execute(command.action, command.state)
            command = runner.on_executed(ok, outcome, 1.0)
        elif isinstance(command, ex.Observe):
            observed = ex.observe_state(grounding, spec, world.observation())
            command = runner.on_observed(observed)
        elif isinstance(command, ex.Replan):
            replans.append(command)
            again = replace(problem, init=command.state, length_bound=command.length_bound)
            check = Verifier(grounding, world.blocked)
            rejected = set(command.rejected)

            def verifier(state, action, check=check, rejected=rejected):
                # what the planner node does with PlanFromState's rejected_actions
                return Verdict(False, "rejected") if action in rejected else check(state, action)

            result = depth_first(again, SearchOptions(), verifier)
            command = runner.on_replanned(result.found, result.plan, result.message)
        elif isinstance(command, ex.CheckTower):
            expected = ex.tower_blocks(grounding, command.state)
            ok = all(np.allclose(world.block_matrix(block), matrix) for block, matrix in expected)
            command = runner.on_tower_checked(ok and len(expected) == 4, "checked")
    return runner, command, first


# -- expected states and the inverse --------------------------------------------------------


def test_expected_states_replay_the_thesis_plan():
    problem = problem_of()
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    states = ex.expected_states(problem, problem.init, result.plan)
    assert len(states) == 18
    assert ex.goal_holds(problem, states[-1]) and not ex.goal_holds(problem, states[-2])
    assert ("block", "a", "grab", 0, 0) in states[1]


def test_an_action_that_does_not_apply_is_named():
    problem = problem_of()
    with pytest.raises(ex.ExecutionError, match=r"putFirst\(a,1,1,1\) is not applicable"):
        ex.expected_states(problem, problem.init, [("putFirst", "a", 1, 1, 1)])


def test_every_expected_state_is_observed_again(grounding):
    """Poses grounded from each expected state give back the same physical atoms."""
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    world = PoseWorld(grounding, problem)
    for action, expected in zip(
        result.plan, ex.expected_states(problem, problem.init, result.plan), strict=True
    ):
        assert world.execute(action, None)[0]
        observed = ex.observe_state(grounding, spec, world.observation())
        assert ex.differences(expected, observed) == [], action
        assert observed.lost == () and observed.robot_located


def test_observed_state_is_a_planner_state(grounding):
    """Half way up the tower the observed state plans the rest as the first plan does."""
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    world = PoseWorld(grounding, problem)
    for action in result.plan[:10]:  # level 1 built and finished, robot at the tower
        world.execute(action, None)
    observed = ex.observe_state(grounding, spec, world.observation())
    assert ("done", 1) in observed.atoms and ("constructing", 2) in observed.atoms
    assert ("direction", 2, 0) in observed.atoms
    bound = ex.replan_length_bound(observed.atoms, spec)
    assert bound == 8 + 1
    rest = depth_first(
        replace(problem, init=observed.atoms, length_bound=bound),
        SearchOptions(),
        shoring.ThesisPlacementRule(),
    )
    assert rest.found and rest.plan == result.plan[10:]


def test_replan_bound_from_the_initial_state_is_eq_5_9():
    problem = problem_of()
    assert ex.replan_length_bound(problem.init, ex.TowerSpec.from_problem(problem)) == 18


def test_a_block_off_every_slot_is_lost(grounding):
    problem = problem_of("abcde")
    spec = ex.TowerSpec.from_problem(problem)
    world = PoseWorld(grounding, problem)
    world.blocks["c"] = ("floor", transform(9.0, 9.0, 0.05, 0.3))
    world.blocks["d"] = ("floor", world.block_matrix("d") @ transform(0.03, 0.0, 0.0, 0.1))
    observed = ex.observe_state(grounding, spec, world.observation())
    assert observed.lost_names() == ("c",)  # d is within 5 cm and 0.2 rad of its slot
    assert ("block", "d", "heap", 0, 0) in observed.atoms
    world.blocks["d"] = ("floor", world.block_matrix("e"))  # on e's slot exactly
    observed = ex.observe_state(grounding, spec, world.observation())
    assert dict(observed.lost)["d"].endswith("on heap slot 5, not its own")
    assert not any(a[0] == "block" and a[1] in "cd" for a in observed.atoms)
    assert not any(a[0] == "possiblePos" and a[2] in "cd" for a in observed.atoms)


def test_robot_off_every_position_is_here(grounding):
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    world = PoseWorld(grounding, problem)
    obs = world.observation()
    moved = ex.Observation(obs.blocks, obs.robot @ transform(1.0, 0.0, 0.0, 0.0), obs.gripper)
    observed = ex.observe_state(grounding, spec, moved)
    assert observed.atoms[0] == ex.HERE and not observed.robot_located
    assert "stands at no named position" in observed.notes[0]


def test_a_tilted_level_two_block_without_level_one_is_lost(grounding):
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    world = PoseWorld(grounding, problem)
    world.blocks["a"] = ("tower", 2, 1, 2)
    observed = ex.observe_state(grounding, spec, world.observation())
    assert dict(observed.lost)["a"] == "on tower level 2 above an unfinished level"


def test_observation_numbers_are_checked(grounding):
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    bad = np.eye(4)
    bad[0, 3] = math.nan
    with pytest.raises(ex.ExecutionError, match="block a: not a finite 4x4"):
        ex.observe_state(grounding, spec, ex.Observation({"a": bad}, None, None))
    with pytest.raises(ex.ExecutionError, match="tolerance block_m"):
        ex.Tolerances(block_m=math.nan)
    with pytest.raises(ex.ExecutionError, match="tolerance robot_m"):
        ex.Tolerances(robot_m=-1.0)


def test_differences_name_the_atoms(grounding):
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    world = PoseWorld(grounding, problem)
    world.blocks["a"] = ("floor", transform(9.0, 9.0, 0.05, 0.3))
    observed = ex.observe_state(grounding, spec, world.observation())
    expected = list(problem.init)
    found = ex.differences(expected, observed)
    assert found == [
        "block(a,heap,0,0) expected, a is lost: at (9.00, 9.00, 0.05), no slot of the tower or heap"
    ]


# -- the runner -------------------------------------------------------------------------------


def test_transition_table_is_complete():
    terminal = {ex.SUCCEEDED, ex.FAILED}
    states = {s for s, _e in ex.TRANSITIONS} | set(ex.TRANSITIONS.values())
    for state in states - terminal:
        assert any(s == state for s, _e in ex.TRANSITIONS), state
    assert not any(s in terminal for s, _e in ex.TRANSITIONS)
    runner = ex.MissionRunner(problem_of())
    with pytest.raises(ex.ExecutionError, match="no transition for 'executed' in 'waiting'"):
        runner.on_executed(True, "reached", 1.0)


def test_nominal_mission(grounding):
    problem = problem_of()
    runner, finish, first = run(grounding, problem, PoseWorld(grounding, problem))
    assert finish.succeeded, finish.reason
    assert runner.replans == 0 and len(runner.records) == 18
    assert all(r.matches for r in runner.records)
    assert [r.action for r in runner.records] == list(first.plan)


def test_block_slip_counts_it_lost_and_uses_the_spare(grounding):
    problem = problem_of("abcde")
    world = PoseWorld(grounding, problem, slip="c")
    runner, finish, _first = run(grounding, problem, world)
    assert finish.succeeded, finish.reason
    assert runner.lost == ["c"] and runner.replans == 1
    slip = next(r for r in runner.records if not r.matches)
    assert slip.action[0] == "moveTo" and slip.ok
    assert any("c is lost" in d for d in slip.differences)
    on_tower = {b for b, w in world.blocks.items() if w[0] == "tower"}
    assert on_tower == {"a", "b", "d", "e"}


def test_obstacle_at_a_tower_position_is_driven_around(grounding8):
    """Four positions leave no other for a slot; with eight, the executor finds another."""
    problem = problem_of(robot_positions=8)
    world = PoseWorld(grounding8, problem)
    _runner, _finish, first = run(grounding8, problem, PoseWorld(grounding8, problem))
    assert first.plan[2] == ("moveTo", "tower", "n", 1)
    world.blocked = {("position", *first.plan[2][1:])}  # the first tower-side position
    runner, finish, _ = run(grounding8, problem, world)
    assert finish.succeeded, finish.reason
    assert runner.replans == 1
    failed = [r for r in runner.records if not r.ok]
    assert len(failed) == 1 and failed[0].outcome.startswith("move_base aborted")
    assert ("moveTo", *first.plan[2][1:]) not in runner.plans[1]


def test_arm_goal_failing_once_is_replanned(grounding):
    problem = problem_of()
    world = PoseWorld(grounding, problem, arm_fails_at=3)
    runner, finish, _ = run(grounding, problem, world)
    assert finish.succeeded, finish.reason
    assert runner.replans == 1
    failed = [r for r in runner.records if not r.ok]
    assert [r.outcome for r in failed] == ["execution_failed: injected"]
    assert runner.plans[1][0] == failed[0].action  # tried again first


def test_gives_up_after_max_replans_with_the_reason(grounding):
    problem = problem_of()
    world = PoseWorld(grounding, problem, arm_fails_at=1)
    runner, finish, _ = run(grounding, problem, world, max_replans=0)
    assert not finish.succeeded and runner.state == ex.FAILED
    assert finish.reason == (
        "gave up after 0 replans: grabFromHeap(a) failed: execution_failed: injected"
    )


def test_too_few_blocks_left_fails_without_a_search(grounding):
    problem = problem_of()  # no spare block: a lost block leaves too few
    world = PoseWorld(grounding, problem, slip="a")
    runner, finish, _ = run(grounding, problem, world)
    assert not finish.succeeded and runner.replans == 0  # no search: too few blocks
    assert "only 3 usable blocks are left (b, c, d; lost: a), the tower needs 4" in finish.reason


def test_tower_check_failure_fails_the_mission():
    problem = problem_of()
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    runner = ex.MissionRunner(problem)
    command = runner.start(True, result.plan)
    for expected in ex.expected_states(problem, problem.init, result.plan):
        command = runner.on_executed(True, "ok", 0.5)
        observed = ex.ObservedState(expected, True, ())
        command = runner.on_observed(observed)
    assert isinstance(command, ex.CheckTower)
    command = runner.on_tower_checked(False, "block b fell")
    assert command == ex.Finish(False, "block b fell")


def test_tower_blocks_are_grounded_slots(grounding):
    atoms = [parse_atom(t) for t in ("block(a,tower,1,1)", "direction(1,2)", "block(b,heap,0,0)")]
    [(block, matrix)] = ex.tower_blocks(grounding, atoms)
    assert block == "a"
    assert np.allclose(matrix, grounding.world_matrix("t1_l1_north_1"))


def test_a_block_on_its_slot_is_not_held_however_near_the_gripper(grounding):
    problem = problem_of()
    spec = ex.TowerSpec.from_problem(problem)
    world = PoseWorld(grounding, problem)
    obs = world.observation()
    gripper = world.block_matrix("a") @ transform(0.0, 0.0, 0.04, 0.0)  # a grasp stopped short
    observed = ex.observe_state(grounding, spec, ex.Observation(obs.blocks, obs.robot, gripper))
    assert ("block", "a", "heap", 0, 0) in observed.atoms
    gripper = world.block_matrix("a") @ transform(0.0, 0.0, 0.10, 0.0)  # lifted 10 cm
    lifted = dict(obs.blocks, a=gripper)  # off its slot, at the grasp point
    observed = ex.observe_state(grounding, spec, ex.Observation(lifted, obs.robot, gripper))
    assert ("block", "a", "grab", 0, 0) in observed.atoms


def test_no_plan_from_the_observed_state_fails():
    problem = problem_of()
    result = depth_first(problem, SearchOptions(), shoring.ThesisPlacementRule())
    runner = ex.MissionRunner(problem)
    runner.start(True, result.plan)
    runner.on_executed(False, "move_base aborted: blocked", 1.0)
    command = runner.on_observed(ex.ObservedState(problem.init, True, ()))
    assert isinstance(command, ex.Replan) and command.length_bound == 18
    first_move = result.plan[0]
    assert first_move[0] == "moveTo" and command.rejected == (first_move,)
    # no plan without that move: the same replan once more, leaving out nothing
    command = runner.on_replanned(False, [], "no plan with at most 19 actions")
    assert isinstance(command, ex.Replan) and command.rejected == ()
    assert command.state == problem.init and runner.replans == 1
    command = runner.on_replanned(False, [], "no plan with at most 19 actions")
    assert command == ex.Finish(
        False, "no plan from the observed state: no plan with at most 19 actions"
    )


def test_a_move_that_never_arrives_is_not_chosen_again(grounding):
    """env 3 on main: moveTo(heap,d,1) failed four times, because every replan chose it again."""
    problem = problem_of()
    _r, _f, first = run(grounding, problem, PoseWorld(grounding, problem))
    heap_moves = [a for a in first.plan if a[:2] == ("moveTo", "heap")]
    stuck = heap_moves[-1]  # the last block's heap position
    world = PoseWorld(grounding, problem, unreachable={("position", *stuck[1:])})
    runner, finish, _ = run(grounding, problem, world)
    assert finish.succeeded, finish.reason
    failed = [r.action for r in runner.records if not r.ok]
    assert failed == [stuck]  # once, not again
    assert runner.replans == 1
    [replan] = runner.replan_commands
    assert replan.rejected == (stuck,)
    assert stuck not in runner.plans[1]
    assert ("moveTo", stuck[1], stuck[2], 2) in runner.plans[1]  # its other heap position


def test_every_failed_move_so_far_is_rejected(grounding):
    """Both heap positions of a block fail in turn: the second replan leaves out both; with
    no position left for the block, the replan falls back to leaving out only the latest."""
    problem = problem_of()
    _r, _f, first = run(grounding, problem, PoseWorld(grounding, problem))
    stuck = [a for a in first.plan if a[:2] == ("moveTo", "heap")][-1]
    both = {("position", stuck[1], stuck[2], i) for i in (1, 2)}
    world = PoseWorld(grounding, problem, unreachable=both)
    runner, finish, _ = run(grounding, problem, world, max_replans=2)
    assert not finish.succeeded
    commands = runner.replan_commands
    other = ("moveTo", stuck[1], stuck[2], 2)
    assert commands[0].rejected == (stuck,)
    assert commands[1].rejected == (stuck, other)  # no plan: the block has no position left
    assert commands[2].rejected == (other,)  # the latest failure only
    assert runner.plans[2].count(stuck) == 1  # so the first position is tried again


def test_rejected_actions_policy():
    move, grab = ("moveTo", "heap", "d", 1), ("grabFromHeap", "d")
    assert ex.rejected_actions({move: 1, grab: 1}) == (move,)
    assert ex.rejected_actions({grab: 2, move: 1}) == (grab, move)
    assert ex.rejected_actions({}) == ()
