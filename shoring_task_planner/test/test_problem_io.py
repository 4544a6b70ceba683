"""Bad problem files give one clear error naming the file, the line and the key."""

import pytest
from conftest import problem_path

from shoring_task_planner.problem_io import ProblemFileError, load_problem, load_problem_text

GOOD = """\
domain: shoring
tower:
  blocks: [a, b, c, d]
  height: 2
"""


def _error(text):
    with pytest.raises(ProblemFileError) as info:
        load_problem_text(text, "bad.yaml")
    return info.value


def test_good_file_with_defaults():
    problem = load_problem_text(GOOD, "dir/tower.yaml")
    assert problem.name == "tower"
    assert problem.length_bound == 18
    assert problem.goal == (("done", 2),)


def test_every_shipped_problem_loads():
    for name in (
        [f"shoring_table6_1_variant{i}.yaml" for i in range(1, 5)]
        + [f"logistics_table6_3_variant{i}.yaml" for i in range(1, 4)]
        + ["jenga_two_levels.yaml"]
    ):
        assert load_problem(problem_path(name)).name == name[:-5]


def test_missing_key():
    error = _error("domain: shoring\ntower:\n  blocks: [a, b]\n")
    assert error.key == "tower.height" and "missing key" in str(error)
    assert str(error).startswith("bad.yaml:2:")


def test_missing_domain():
    assert _error("tower: {}\n").key == "domain"


def test_unknown_predicate_names_the_item_and_line():
    text = (
        "domain: logistics\nlength_bound: 3\ninit:\n  - pos(city1,1)\n"
        "  - pakage(a,city1,1)\ngoal: ['pos(city1,1)']\n"
    )
    error = _error(text)
    assert error.key == "init.1" and error.line == 5
    assert "unknown predicate 'pakage'" in str(error)


def test_wrong_arity():
    error = _error("domain: logistics\nlength_bound: 3\ninit: ['pos(c)']\ngoal: ['pos(c,1)']\n")
    assert "takes 2" in str(error)


def test_goal_of_zero_levels():
    error = _error(GOOD.replace("height: 2", "height: 0"))
    assert error.key == "tower.height" and "at least 1" in str(error) and error.line == 4


def test_block_named_twice():
    error = _error(GOOD.replace("[a, b, c, d]", "[a, b, a, d]"))
    assert error.key == "tower.blocks.2" and "'a' is named twice" in str(error)


def test_too_few_blocks():
    error = _error(GOOD.replace("[a, b, c, d]", "[a, b, c]"))
    assert "needs 4 blocks, only 3" in str(error)


def test_yaml_that_does_not_parse_names_the_line():
    error = _error("domain: shoring\ntower:\n  blocks: [a, b\n  height: 2\n")
    assert "YAML does not parse" in str(error) and error.line is not None


def test_unknown_key_is_a_typo_not_silence():
    error = _error(GOOD.replace("height: 2", "heigth: 2"))
    assert error.key == "tower.heigth" and "unknown key" in str(error)


def test_duplicate_key():
    error = _error(GOOD + "domain: logistics\n")
    assert error.key == "domain" and "appears twice" in str(error)


def test_unknown_domain():
    assert "unknown domain 'blocks'" in str(_error("domain: blocks\n"))


def test_not_a_mapping():
    assert "mapping" in str(_error("- a\n- b\n"))


def test_bad_integer():
    error = _error(GOOD.replace("height: 2", "height: two"))
    assert "must be an integer" in str(error)


def test_bad_atom_syntax():
    error = _error("domain: logistics\nlength_bound: 3\ninit: ['pos(city1,']\ngoal: ['pos(c,1)']\n")
    assert error.key == "init.0" and "expected" in str(error)


def test_logistics_needs_a_length_bound():
    error = _error('domain: logistics\ninit: ["pos(c,1)"]\ngoal: ["pos(c,1)"]\n')
    assert error.key == "length_bound"


def test_unreadable_file():
    with pytest.raises(ProblemFileError, match="cannot read"):
        load_problem("/nonexistent/problem.yaml")


def test_explicit_initial_state_for_shoring():
    text = GOOD + "init:\n  - position(tower,n,1)\n  - block(a,heap,0,0)\n  - done(0)\n"
    problem = load_problem_text(text, "x.yaml")
    assert problem.init[1] == ("block", "a", "heap", 0, 0)


def test_flow_list_split_at_commas_gets_a_hint():
    error = _error("domain: logistics\nlength_bound: 3\ninit: [pos(c,1)]\ngoal: ['pos(c,1)']\n")
    assert "YAML splits" in str(error)
