"""sim.launch's timeouts nest: a move outlasts move_base's recoveries, an action the move.

The dispatcher ends a move after ~move_timeout_s; ended while move_base still runs its
recovery behaviours, the move fails where move_base could still have freed the base. The
executor's ~action_timeout_s in turn must outlast the dispatcher's longest executed action.
"""

import os

import yaml

from shoring_grounding.dispatch import move_base_recovery_budget

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CONFIG = os.path.join(ROOT, "launch", "config")


def _yaml(*parts):
    with open(os.path.join(*parts), encoding="utf-8") as stream:
        return yaml.safe_load(stream)


def _mission_move_base():
    """move_base's parameters as sim.launch loads them: shoring_nav's, then the mission's."""
    params = _yaml(ROOT, "shoring_nav", "config", "move_base_params.yaml")
    params.update(_yaml(CONFIG, "move_base_mission.yaml"))
    return params


def test_the_dispatchers_move_timeout_outlasts_move_bases_recoveries():
    budget = move_base_recovery_budget(_mission_move_base())
    dispatcher = _yaml(CONFIG, "dispatcher.yaml")
    timeout_s = dispatcher.get("move_timeout_s")
    if timeout_s is None:  # derived at start-up
        timeout_s = budget.seconds + dispatcher.get("move_drive_allowance_s", 120.0)
    assert budget.recoveries == 6  # the mission turns the back-out recovery on
    assert timeout_s > budget.seconds + 60.0, budget.describe()


def test_the_executors_action_timeout_outlasts_the_dispatchers_longest_action():
    budget = move_base_recovery_budget(_mission_move_base())
    dispatcher = _yaml(CONFIG, "dispatcher.yaml")
    move_s = dispatcher.get("move_timeout_s") or (
        budget.seconds + dispatcher.get("move_drive_allowance_s", 120.0)
    )
    # a moveTo first stows the arm (up to arm_execute_timeout_s), then drives
    longest_s = dispatcher["arm_execute_timeout_s"] + move_s
    assert _yaml(CONFIG, "executor.yaml")["action_timeout_s"] > longest_s
