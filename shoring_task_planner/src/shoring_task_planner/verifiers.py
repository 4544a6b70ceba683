"""Verifiers: the geometric check as the search sees it, a callable (state, action) -> Verdict.

``none`` checks nothing (every action is feasible, no call is made); ``thesis`` is
the nearly disabled check of thesis 6.1 for the shoring domain (a block is put
only from the robot position that matches its slot) and nothing for logistics,
which the thesis planned without geometry. The ROS geometric check (an action
client of shoring_msgs/GeometricCheck) lives in the planner node.
"""

import threading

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


class CachingVerifier:
    """Answers a (state, action) pair it has judged before from memory.

    The thesis's depth-first search asks about the same pair again and again on
    backtracking (table 6.2 variant 3 with length limitation: 1,642,484 checks of
    202 distinct pairs). A geometric check grounds the action in the environment
    that the abstract state describes (thesis 5.1, step 6), so its verdict depends on
    the pair alone and can be kept. The key is the state as a set (atom order is
    irrelevant to geometry). A verifier that can name the grounded query an action
    needs (``query_key(state, action)``: the same base goal among the same obstacles,
    the same put over the same tower) is keyed by that instead, so one answer serves
    every pair that needs the same geometry. Counts: ``calls`` reached the wrapped
    verifier, ``hits`` were answered from memory. Exceptions are not kept. Thread-safe.
    """

    def __init__(self, verifier):
        self.verifier = verifier
        self.calls = 0
        self.hits = 0
        self._verdicts = {}
        self._lock = threading.Lock()
        if hasattr(verifier, "query_key"):
            self.query_key = verifier.query_key
        if getattr(verifier, "symmetric", False):
            self.symmetric = True

    def _key(self, state, action):
        if hasattr(self.verifier, "query_key"):
            return ("query", self.verifier.query_key(state, action))
        return (state.as_set(), action)

    def __call__(self, state, action):
        key = self._key(state, action)
        with self._lock:
            if key in self._verdicts:
                self.hits += 1
                return self._verdicts[key]
        verdict = self.verifier(state, action)
        with self._lock:
            self._verdicts[key] = verdict
            self.calls += 1
        return verdict
