"""Verifiers: the geometric check as the search sees it, a callable (state, action) -> Verdict.

``none`` checks nothing (every action is feasible, no call is made); ``thesis`` is
the nearly disabled check of thesis 6.1 for the shoring domain (a block is put
only from the robot position that matches its slot) and nothing for logistics,
which the thesis planned without geometry. The ROS geometric check (an action
client of shoring_msgs/GeometricCheck) lives in the planner node.
"""

from .domains.shoring import ThesisPlacementRule

VERIFIERS = ("none", "thesis")


def make_verifier(name, problem):
    """The verifier called ``name`` for ``problem``, or None for no call at all."""
    if name == "none":
        return None
    if name == "thesis":
        if "tower" in problem.parameters:
            return ThesisPlacementRule()
        return None
    raise ValueError(f"unknown verifier {name!r} (choose from {', '.join(VERIFIERS)})")
