"""GeometricCheck goals for the dispatcher's rostests (imported by rostest_dispatcher*.py)."""

import actionlib
import rospy

from shoring_msgs.msg import (
    AbstractAction,
    AbstractState,
    Atom,
    GeometricCheckAction,
    GeometricCheckGoal,
)


def atom(*parts):
    return Atom(name=parts[0], args=[str(p) for p in parts[1:]])


def heap_state(robot=("position", "heap", "a", 1), holding=None, on_tower=()):
    """Every block on the heap but ``holding`` (in the gripper) and ``on_tower`` (level 1)."""
    atoms = []
    for block in "abcd":
        if block == holding:
            atoms.append(atom("block", block, "grab", 0, 0))
        elif block in on_tower:
            atoms.append(atom("block", block, "tower", 1, on_tower.index(block) + 1))
        else:
            atoms.append(atom("block", block, "heap", 0, 0))
    atoms.append(atom("direction", 1, 1 if on_tower else 0))
    if robot:
        atoms.append(atom(*robot))
    return AbstractState(atoms=atoms)


class DispatcherClient:
    def __init__(self, name="/geometric_check", wait_s=60.0):
        self.client = actionlib.SimpleActionClient(name, GeometricCheckAction)
        if not self.client.wait_for_server(rospy.Duration(wait_s)):
            raise RuntimeError(f"no GeometricCheck server {name}")

    def check(self, state, *action, execute=False, timeout_s=60.0):
        goal = GeometricCheckGoal(
            state=state,
            action=AbstractAction(name=action[0], args=[str(a) for a in action[1:]]),
            execute=execute,
        )
        self.client.send_goal(goal)
        if not self.client.wait_for_result(rospy.Duration(timeout_s)):
            raise RuntimeError(f"no answer for {action}")
        return self.client.get_state(), self.client.get_result()
