"""The arm-reach verifier: plans from a reachability table, impossibility up front, bad tables.

The tables in problems/reach/ were made by shoring_arm's reach_table from the real arm planner
(shoring_arm's tests check them against direct plan_query calls and the current geometry).
"""

import json

import pytest
from conftest import problem_path
from plan_checks import reaches_goal, replay

from shoring_task_planner.cli import main
from shoring_task_planner.domains.shoring import slot_reachable_from
from shoring_task_planner.generate import make_problem_text
from shoring_task_planner.problem_io import load_problem_text
from shoring_task_planner.reach import (
    ReachTableError,
    ReachVerifier,
    find_impossibility,
    load_reach_table,
    load_reach_table_text,
)
from shoring_task_planner.search import SearchOptions, run_search
from shoring_task_planner.strips import State
from shoring_task_planner.verifiers import AllOf, CachingVerifier, make_verifier

NONE = SearchOptions.parse("none")
TABLE_P4 = problem_path("reach/lwa4p_l20_k2_p4_g2.yaml")
TABLE_P8 = problem_path("reach/lwa4p_l20_k2_p8_g2.yaml")


def tower(levels, positions=4, infeasible=()):
    text = make_problem_text(levels, 2, positions, 2, list(infeasible))
    return load_problem_text(text, f"tower{levels}.yaml")


def states_along(problem, plan):
    """(state, action) for every step of ``plan``, each state replayed independently."""
    for i, action in enumerate(plan):
        yield State.from_atoms(problem.domain, tuple(replay(problem, plan[:i]))), action


def table_text():
    with open(TABLE_P4, encoding="utf-8") as stream:
        return stream.read()


@pytest.fixture(scope="module")
def table():
    return load_reach_table(TABLE_P4)


def test_the_committed_table_knows_what_the_arm_reaches_from_0_65_m(table):
    # From the tower position facing a slot (0.65 m ahead) levels 1-7 can be placed, level 8
    # not (the descent is blocked), higher levels have no IK solution; the far slot never.
    facing = table.places[(1, 1, 1, "empty")]
    assert facing[:7] == ("ok",) * 7 and facing[7] == "approach_blocked"
    assert set(facing[8:]) == {"no_ik_solution"}
    assert set(table.places[(1, 1, 2, "empty")]) == {"no_ik_solution"}
    assert table.picks == {1: "ok", 2: "ok"}


def test_up_to_level_7_the_arm_places_exactly_what_the_thesis_rule_allows(table):
    # Thesis 6.1's rule (position n places one slot) is the real arm's reach with 4 positions.
    for (position, direction, slot, _others), reasons in table.places.items():
        allowed = slot_reachable_from(position) == (direction, slot)
        assert all((r == "ok") == allowed for r in reasons[:7]), (position, direction, slot)


def _uses_only_reachable_puts(problem, plan, table):
    for state, action in states_along(problem, plan):
        if action[0] in ("putFirst", "putParallel"):
            robot = next(r for r in state.of("position") if r[1] == "tower")
            level, direction, slot = (
                (action[2], action[4], action[3])
                if action[0] == "putFirst"
                else (action[3], action[5], action[4])
            )
            others = "empty" if action[0] == "putFirst" else "filled"
            if table.place_reason(robot[3], level, direction, slot, others) != "ok":
                return False
    return True


@pytest.mark.parametrize("spec", ["reach", "thesis+reach"])
def test_a_7_level_tower_plans_with_reachable_puts_only(table, spec):
    problem = tower(7)
    verifier = make_verifier(f"{spec}:{TABLE_P4}", problem)
    assert verifier.impossibility(problem) is None
    result = run_search("astar", problem, NONE, verifier, heuristic="blind")
    assert result.found and reaches_goal(problem, result.plan)
    assert len(result.plan) == 4 * 14 + 7  # optimal: the table rejects no needed put
    assert result.rejected > 0  # puts from the wrong positions were turned down
    assert _uses_only_reachable_puts(problem, result.plan, table)


def test_without_the_verifier_the_same_search_puts_from_unreachable_positions(table):
    # Control: the check above could fail.
    problem = tower(3)
    result = run_search("astar", problem, NONE, None, heuristic="blind")
    assert result.found and not _uses_only_reachable_puts(problem, result.plan, table)


@pytest.mark.parametrize("levels", [8, 10])
@pytest.mark.parametrize("spec", ["reach", "thesis+reach"])
def test_a_tower_above_the_arms_reach_is_impossible_before_any_search(
    tmp_path, capsys, levels, spec
):
    path = tmp_path / "tower.yaml"
    path.write_text(make_problem_text(levels, 2, 4, 2))
    code = main([str(path), "--search", "astar", "--verifier", f"{spec}:{TABLE_P4}", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 1
    assert summary["status"] == "impossible" and not summary["found"]
    assert summary["planning_steps"] == 0 and summary["geometric_checks"] == 0
    assert summary["impossible"]["level"] == 8
    assert summary["impossible"]["reason"] == "approach_blocked"
    assert summary["message"] == (
        "impossible: level 8 cannot be placed from any tower position (approach_blocked)"
    )


def test_the_impossibility_is_stated_in_the_text_report_too(tmp_path, capsys):
    path = tmp_path / "tower.yaml"
    path.write_text(make_problem_text(9, 2, 8, 2))
    assert main([str(path), "--verifier", f"reach:{TABLE_P8}"]) == 1
    captured = capsys.readouterr()
    assert "no plan (impossible)" in captured.out
    assert "level 8 cannot be placed from any tower position" in captured.err


def test_positions_left_out_of_the_problem_make_a_direction_impossible():
    # Without tower positions 2 and 4 no block can be put in direction 2: level 1 may go in
    # direction 1, but level 2 must then turn.
    problem = tower(2, infeasible=["possiblePos(tower,n,2)", "possiblePos(tower,n,4)"])
    found = make_verifier(f"reach:{TABLE_P4}", problem).impossibility(problem)
    assert found.level == 2 and found.reason == "no_ik_solution"
    assert "in direction 2, the only direction left after level 1" in found.message
    # A one-level tower is still possible, and planned.
    one = tower(1, infeasible=["possiblePos(tower,n,2)", "possiblePos(tower,n,4)"])
    verifier = make_verifier(f"reach:{TABLE_P4}", one)
    assert verifier.impossibility(one) is None
    assert run_search("gbfs", one, NONE, verifier).found


def test_the_analysis_follows_alternating_directions():
    # Levels 3 and 4 unreachable in direction 1: starting in direction 1
    # fails at level 3, starting in direction 2 builds levels 1-3 and fails at 4.
    def place(position, level, direction, slot, others):
        if (level, direction) in ((3, 1), (4, 1)):
            return "goal_in_collision"
        return "ok"

    assert find_impossibility(tower(3), place, lambda grab: "ok") is None
    found = find_impossibility(tower(5), place, lambda grab: "ok")
    assert found.level == 4 and found.reason == "goal_in_collision"
    assert "level 4 cannot be placed from any tower position in direction 1" in found.message


def test_no_pickable_block_is_impossible_too():
    found = find_impossibility(tower(2), lambda *key: "ok", lambda grab: "no_ik_solution")
    assert found.level is None and found.reason == "no_ik_solution"
    assert "0 of the 4 blocks on the heap can be picked" in found.message


def test_verdicts_name_the_position_and_the_arms_reason(table):
    problem = tower(2)
    verifier = ReachVerifier(table, problem)
    state = State.from_atoms(
        problem.domain,
        [a for a in problem.init if a[0] != "block" or a[1] != "b1"]
        + [("block", "b1", "grab", 0, 0)],
    )
    ok = verifier(state, ("putFirst", "b1", 1, 1, 1))
    far = verifier(state, ("putFirst", "b1", 1, 2, 1))
    assert ok.feasible and not far.feasible
    assert far.reason == (
        "from position(tower,n,1) the arm cannot reach level 1 direction 1 slot 2: no_ik_solution"
    )
    assert verifier(state, ("moveTo", "tower", "n", 2)).feasible
    # The grounded query: one key for every put of a slot from a position, whatever block.
    assert verifier.query_key(state, ("putFirst", "b1", 1, 2, 1)) == verifier.query_key(
        state, ("putFirst", "b7", 1, 2, 1)
    )
    cached = CachingVerifier(verifier)
    assert cached.symmetric and hasattr(cached, "query_key")
    composed = make_verifier(f"thesis+reach:{TABLE_P4}", problem)
    assert isinstance(composed, AllOf) and composed.symmetric
    assert "only direction 1 slot 1" in composed(state, ("putFirst", "b1", 1, 2, 1)).reason


def _mutated(old, new, count=1):
    text = table_text()
    assert text.count(old) >= count, old
    return text.replace(old, new, count)


BAD_TABLES = [
    (("format: shoring_reach_table 1", "format: shoring_reach_table 2"), "'format'"),
    (("  levels: 20", "  levels: .nan"), "key 'geometry.levels': must be an integer"),
    (("  levels: 20", "  levels: 0"), "key 'geometry.levels': must be at least 1"),
    (("  tower_standoff_m: 0.9", "  tower_standoff_m: .inf"), "'geometry.tower_standoff_m'"),
    (("  heap_spacing_m: 0.8", "  heap_spacing_m: -0.8"), "'geometry.heap_spacing_m'"),
    (("  block_size_m: [0.1, 0.6, 0.1]", "  block_size_m: [0.1, 0.6]"), "'geometry.block_size_m'"),
    (("  block_size_m: [0.1, 0.6, 0.1]", "  block_size_m: [0.1, 0, 0.1]"), "block_size_m.1'"),
    (("  arm_mount_m: [0.3, 0.0, 0.36]", "  arm_mount_m: [0.3, nan, 0.36]"), "arm_mount_m.1'"),
    (("  timeout_s: 1.0", "  timeout_s: 1.0e+9"), "key 'geometry.timeout_s': must be at most 600"),
    (("  timeout_s: 1.0", "  timeout_s: '1.0'"), "key 'geometry.timeout_s': must be a number"),
    (('  planner: "RRTConnect"\n', ""), "key 'geometry.planner': missing key"),
    (("  planner:", "  planer:"), "key 'geometry.planer': unknown key"),
    (("[0.9, 0.0, 3.141593], ", ""), "'geometry.tower_robot_poses': must be a list of 4 poses"),
    (("[0.9, 0.0, 3.141593]", "[0.9, 0.0, 99]"), "'geometry.tower_robot_poses.0.2'"),
    (("reasons: [ok, ok, ok", "reasons: [okay, ok, ok"), "key 'places.0.reasons.0'"),
    (("reasons: [ok, ok, ok", "reasons: [ok, ok"), "'places.0.reasons': must list one reason"),
    (("{position: 1, direction: 1", "{position: 5, direction: 1"), "'places.0.position'"),
    (("{position: 1, direction: 1", "{position: true, direction: 1"), "'places.0.position'"),
    (("slot: 1, others: empty", "slot: 1, others: half"), "key 'places.0.others'"),
    (("slot: 1, others: filled", "slot: 1, others: empty"), "is listed twice"),
    (("{grab_position: 2", "{grab_position: 3"), "key 'picks.1.grab_position'"),
    (("{grab_position: 2, reason: ok}", "{grab_position: 2, reason: 1}"), "'picks.1.reason'"),
    (("{grab_position: 2", "{grab_position: 1"), "grab position 1 is listed twice"),
]


@pytest.mark.parametrize("change, fragment", BAD_TABLES)
def test_a_malformed_table_is_refused_naming_the_field(change, fragment):
    with pytest.raises(ReachTableError) as error:
        load_reach_table_text(_mutated(*change), "table.yaml")
    assert fragment in str(error.value)
    assert str(error.value).startswith("table.yaml:")


def test_a_missing_row_is_named():
    lines = table_text().splitlines(keepends=True)
    row = next(i for i, line in enumerate(lines) if "{position: 3, direction: 2, slot: 1, " in line)
    with pytest.raises(ReachTableError, match="has no row for position 3 direction 2 slot 1"):
        load_reach_table_text("".join(lines[:row] + lines[row + 1 :]), "table.yaml")


@pytest.mark.parametrize(
    "problem, fragment",
    [
        (tower(2, positions=8), "key 'geometry.tower_positions': the table is for 4 tower"),
        (
            load_problem_text(make_problem_text(2, 2, 4, 3), "g3.yaml"),
            "key 'geometry.grab_positions': the table is for 2 grab positions",
        ),
        (tower(21), "key 'geometry.levels': the table covers levels 1-20"),
    ],
)
def test_a_table_for_another_tower_is_refused(table, problem, fragment):
    with pytest.raises(ReachTableError, match=fragment.replace("(", r"\(")):
        ReachVerifier(table, problem)


def test_a_table_for_other_geometry_is_refused():
    with pytest.raises(ReachTableError) as error:
        load_reach_table(TABLE_P4, expected_geometry={"arm_mount_m": [0.25, 0.0, 0.36]})
    message = str(error.value)
    assert "key 'geometry.arm_mount_m': the table was computed for [0.3, 0.0, 0.36]" in message
    assert "reach_table" in message
    assert load_reach_table(TABLE_P4, expected_geometry={"tower_standoff_m": 0.9 + 1e-9})


def test_the_cli_refuses_a_bad_table_or_spec_with_exit_2(tmp_path, capsys):
    problem = tmp_path / "tower.yaml"
    problem.write_text(make_problem_text(2, 2, 4, 2))
    bad = tmp_path / "table.yaml"
    bad.write_text(_mutated("  heap_standoff_m: 0.8", "  heap_standoff_m: .nan"))
    assert main([str(problem), "--verifier", f"reach:{bad}"]) == 2
    assert "key 'geometry.heap_standoff_m': must be a finite number" in capsys.readouterr().err
    assert main([str(problem), "--verifier", "reach:"]) == 2
    assert "needs a table file" in capsys.readouterr().err
    assert main([str(problem), "--verifier", f"reach:{tmp_path / 'none.yaml'}"]) == 2
    assert "cannot read the file" in capsys.readouterr().err
    assert main([str(problem), "--verifier", "thesis+geometry"]) == 2
    assert "unknown verifier 'geometry'" in capsys.readouterr().err
    logistics = problem_path("logistics_table6_3_variant1.yaml")
    assert main([logistics, "--verifier", f"reach:{TABLE_P4}"]) == 2
    assert "judges shoring problems" in capsys.readouterr().err


def test_reach_verifier_goes_through_every_search_of_a_small_tower():
    problem = tower(2)
    verifier = make_verifier(f"thesis+reach:{TABLE_P4}", problem)
    for search in ("dfs", "id", "astar", "gbfs"):
        options = SearchOptions.parse("length,toggle,action" if search in ("dfs", "id") else "none")
        result = run_search(search, problem, options, verifier)
        assert result.found, search
        assert reaches_goal(problem, result.plan)
        assert _uses_only_reachable_puts(problem, result.plan, verifier.verifiers[1].table)
