"""IPC 2000 instances (problems/ipc/): planned from their PDDL and validated by the
independent simulator over the `pddl` package's AST."""

import os

import pytest
from conftest import PROBLEMS
from pddl_sim import PddlWorld

from shoring_task_planner.pddl_import import load_pddl
from shoring_task_planner.search import SearchOptions, run_search

IPC = os.path.join(PROBLEMS, "ipc")
# (directory, instance, shortest plan length: A* with h_max proves it for Blocksworld)
INSTANCES = [
    ("blocks", "probBLOCKS-4-0.pddl", 6),
    ("blocks", "probBLOCKS-5-0.pddl", 12),
    ("blocks", "probBLOCKS-6-0.pddl", 12),
    ("logistics00", "problogistics-4-0.pddl", 20),
    ("logistics00", "problogistics-5-0.pddl", 27),
    ("logistics00", "problogistics-6-0.pddl", 25),
]


def _paths(directory, instance):
    return os.path.join(IPC, directory, "domain.pddl"), os.path.join(IPC, directory, instance)


@pytest.mark.parametrize(("directory", "instance", "shortest"), INSTANCES)
def test_gbfs_plans_are_valid(directory, instance, shortest):
    paths = _paths(directory, instance)
    result = run_search("gbfs", load_pddl(*paths), SearchOptions(length=False))
    assert result.found
    assert len(result.plan) >= shortest
    world = PddlWorld(*paths)
    assert world.validate(result.plan)
    assert not world.validate(result.plan[:-1])


@pytest.mark.parametrize(("directory", "instance", "shortest"), INSTANCES[:3])
def test_astar_finds_the_shortest_blocksworld_plans(directory, instance, shortest):
    paths = _paths(directory, instance)
    result = run_search("astar", load_pddl(*paths), SearchOptions(length=False))
    assert len(result.plan) == shortest
    assert PddlWorld(*paths).validate(result.plan)


def test_the_domain_files_are_plain_strips():
    for directory in ("blocks", "logistics00"):
        problem = load_pddl(
            *_paths(directory, INSTANCES[0][1] if directory == "blocks" else INSTANCES[3][1])
        )
        assert not any(op.negative for op in problem.domain.operators)
