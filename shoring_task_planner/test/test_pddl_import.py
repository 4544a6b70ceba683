"""PDDL input: round trips through our export, plans checked by the independent simulator,
and bad files refused with the file, the line and what is wrong."""

import json
import re

import pytest
from conftest import problem_path
from pddl_sim import PddlWorld

from shoring_task_planner.cli import main
from shoring_task_planner.pddl_export import write_pddl
from shoring_task_planner.pddl_import import PddlError, load_pddl
from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchOptions, run_search

# A* with h_max proves the length optimal, so both sides must agree on it.
ROUND_TRIP = [
    "shoring_table6_1_variant1.yaml",
    "shoring_table6_1_variant2.yaml",
    "logistics_table6_3_variant1.yaml",
    "logistics_table6_3_variant2.yaml",
    "logistics_table6_3_variant3.yaml",
]


@pytest.mark.parametrize("name", ROUND_TRIP)
def test_round_trip_keeps_the_optimal_plan_length(name, tmp_path):
    problem = load_problem(problem_path(name))
    paths = write_pddl(problem, str(tmp_path))
    imported = load_pddl(*paths)
    ours = run_search("astar", problem, SearchOptions(length=False))
    again = run_search("astar", imported, SearchOptions(length=False))
    assert ours.found and again.found
    assert len(again.plan) == len(ours.plan)
    assert PddlWorld(*paths).validate(again.plan)


@pytest.mark.parametrize("search", ["gbfs"])
def test_imported_shoring_tower_plans_validate(search, tmp_path):
    problem = load_problem(problem_path("shoring_table6_1_variant4.yaml"))
    paths = write_pddl(problem, str(tmp_path))
    result = run_search(search, load_pddl(*paths), SearchOptions(length=False))
    assert result.found
    assert len(result.plan) >= 18  # the optimum (table 6.2)
    assert PddlWorld(*paths).validate(result.plan)


def test_cli_plans_a_pddl_pair(tmp_path, capsys):
    problem = load_problem(problem_path("logistics_table6_3_variant2.yaml"))
    paths = write_pddl(problem, str(tmp_path))
    status = main(list(paths) + ["--json", "--search", "astar"])
    summary = json.loads(capsys.readouterr().out)
    assert status == 0
    assert summary["search"] == "astar" and summary["length_bound"] is None
    assert summary["expansions"] > 0
    steps = [
        tuple(a.replace("(", " ").replace(")", "").replace(",", " ").split())
        for a in summary["plan"]
    ]
    assert PddlWorld(*paths).validate(steps)


def test_cli_default_search_for_pddl_is_gbfs(tmp_path, capsys):
    problem = load_problem(problem_path("logistics_table6_3_variant1.yaml"))
    paths = write_pddl(problem, str(tmp_path))
    assert main(list(paths) + ["--json"]) == 0
    assert json.loads(capsys.readouterr().out)["search"] == "gbfs"


DOMAIN = """(define (domain d)
  (:requirements :strips :typing)
  (:types box - object)
  (:predicates (at ?b - box) (gone ?b - box))
  (:action take :parameters (?b - box)
    :precondition (and (at ?b))
    :effect (and (not (at ?b)) (gone ?b))))
"""
PROBLEM = """(define (problem p) (:domain d)
  (:objects x - box)
  (:init (at x))
  (:goal (and (gone x))))
"""


def _files(tmp_path, domain=DOMAIN, problem=PROBLEM):
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return str(d), str(p)


def test_the_small_pair_plans(tmp_path):
    result = run_search("astar", load_pddl(*_files(tmp_path)), SearchOptions(length=False))
    assert [a for a in result.plan] == [("take", "x")]


BAD = [
    ("domain", DOMAIN.replace(":typing", ":typing :adl"), r"domain.pddl:2: requirement :adl"),
    ("domain", DOMAIN.replace(":typing", ":typing :equality"), r":2: requirement :equality"),
    ("domain", DOMAIN[:-3], r"domain.pddl:\d+: the file ends inside a '\('"),
    (
        "domain",
        DOMAIN.replace("(and (at ?b))", "(and (at ?b ?b))"),
        r"domain.pddl:6: action take precondition: at takes 1 arguments, got 2",
    ),
    (
        "domain",
        DOMAIN.replace("(and (at ?b))", "(or (at ?b) (gone ?b))"),
        r"domain.pddl:6: .*\(or \.\.\.\) is not STRIPS",
    ),
    (
        "domain",
        DOMAIN.replace("(and (at ?b))", "(and (not (gone ?b)))"),
        r"domain.pddl:6: .*needs :negative-preconditions",
    ),
    (
        "domain",
        DOMAIN.replace("(and (at ?b))", "(and (here ?b))"),
        r"domain.pddl:6: .*predicate here is not declared",
    ),
    (
        "domain",
        DOMAIN.replace("(at ?b - box) (gone", "(at ?b - crate) (gone"),
        r"domain.pddl:4: predicate at: type crate is not declared",
    ),
    (
        "domain",
        DOMAIN.replace("(:types", "(:functions (f)) (:types"),
        r"domain.pddl:3: section :functions is not supported",
    ),
    ("problem", PROBLEM.replace("(:domain d)", "(:domain e)"), r"problem.pddl:1: the problem is"),
    ("problem", PROBLEM.replace("(at x)", "(at y)"), r"problem.pddl:3: init: y is not a declared"),
    ("problem", PROBLEM.replace("(and (gone x))", "(and)"), r"pddl:\d+: the problem has no goal"),
    (
        "problem",
        PROBLEM.replace("(:objects x - box)", "(:objects x - crate)"),
        r"problem.pddl:2: object x: type crate is not declared",
    ),
    ("problem", PROBLEM + ")", r"problem.pddl:5: '\)' without a matching"),
]


def _pair(which, text):
    return lambda tmp_path: list(_files(tmp_path, **{which: text}))


# Every bad input, as the command line is given it: files -> the message (a regex) that must
# follow "plan: ". A PDDL pair is also refused by the library with the same message.
BAD_INPUT = [pytest.param(_pair(which, text), message, id=message) for which, text, message in BAD]
BAD_INPUT += [
    pytest.param(lambda tmp_path: [_files(tmp_path)[1]], "needs its domain", id="no domain"),
    pytest.param(
        lambda tmp_path: [_files(tmp_path)[0], str(tmp_path / "nothing.pddl")],
        r"nothing\.pddl: cannot read",
        id="missing file",
    ),
]


@pytest.mark.parametrize(("files", "message"), BAD_INPUT)
def test_bad_input_exits_2_naming_file_and_line(files, message, tmp_path, capsys):
    files = files(tmp_path)
    if len(files) == 2:
        with pytest.raises(PddlError, match=message):
            load_pddl(*files)
    try:
        code = main(files)
    except SystemExit as stop:  # a usage error, from argparse
        code = stop.code
    assert code == 2
    assert re.search("plan: .*" + message, capsys.readouterr().err)
