"""The logistics domain of 6.1.1: tables 6.3 and 6.4 and listing 6.2, exactly."""

import pytest
from conftest import problem_path
from plan_checks import reaches_goal
from shoring_common.terms import format_term

from shoring_task_planner.problem_io import load_problem
from shoring_task_planner.search import SearchOptions, depth_first, iterative_deepening

TABLE_6_3 = {
    1: (132_834, 76_860, 14_868),
    2: (66_264, 45_966, 15_285),
    3: (1_514_868, 986_538, 214_848),
}
COLUMNS = ("length", "length,toggle", "length,toggle,action")


def _variant(n):
    return load_problem(problem_path(f"logistics_table6_3_variant{n}.yaml"))


@pytest.mark.parametrize("variant", [1, 2, 3])
@pytest.mark.parametrize("column", [0, 1, 2])
def test_table_6_3_cells(variant, column):
    problem = _variant(variant)
    result = depth_first(problem, SearchOptions.parse(COLUMNS[column]))
    assert result.planning_steps == TABLE_6_3[variant][column]
    assert result.found and reaches_goal(problem, result.plan)


def test_listing_6_2_is_the_plan_of_variant_1():
    result = depth_first(_variant(1), SearchOptions.parse("length,toggle,action"))
    assert [format_term(a) for a in result.plan] == [
        "driveTruck(truck1,city1,1)",
        "loadTruck(a,truck1)",
        "driveTruck(truck1,city1,2)",
        "unloadTruck(truck1)",
        "loadPlane(a,plane1)",
        "flyPlane(plane1,city2,2)",
        "unloadPlane(plane1)",
        "loadTruck(a,truck2)",
        "driveTruck(truck2,city2,1)",
        "unloadTruck(truck2)",
    ]


def test_table_6_4_iterative_deepening():
    result = iterative_deepening(_variant(3), SearchOptions.parse("length,toggle,action"))
    rows = [(it.length_bound, it.planning_steps, it.found) for it in result.iterations]
    assert rows == [
        (1, 102, False),
        (2, 348, False),
        (3, 1212, False),
        (4, 4386, False),
        (5, 16032, False),
        (6, 59070, False),
        (7, 220002, False),
        (8, 827142, False),
        (9, 214848, True),
    ]
    assert result.planning_steps == 1_343_142
    assert result.found and len(result.plan) == 10
