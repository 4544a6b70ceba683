"""Verifiers: the geometric check as the search sees it, a callable (state, action) -> Verdict.

``none`` checks nothing (every action is feasible, no call is made); ``thesis`` is
the nearly disabled check of thesis 6.1 for the shoring domain (a block is put
only from the robot position that matches its slot) and nothing for logistics,
which the thesis planned without geometry; ``reach:TABLE.yaml`` answers from the arm's
reachability table (``reach.py``). ``thesis+reach:TABLE.yaml`` asks both: an action is
feasible when each accepts it. The ROS geometric check (an action client of
shoring_msgs/GeometricCheck) lives in the planner node.
"""

import threading

from .domains.shoring import ThesisPlacementRule
from .reach import OK, ReachVerifier, find_impossibility, load_reach_table

VERIFIERS = ("none", "thesis")
SPEC_HELP = "none, thesis, reach:TABLE.yaml, or several joined by + (thesis+reach:TABLE.yaml)"


def make_verifier(name, problem):
    """The verifier that ``name`` (see SPEC_HELP) describes for ``problem``, or None for no
    call at all. ValueError (a ReachTableError for a bad table) naming what is wrong."""
    parts = [part.strip() for part in name.split("+")] if isinstance(name, str) else [name]
    if len(parts) > 1:
        verifiers = [make_verifier(part, problem) for part in parts]
        verifiers = [v for v in verifiers if v is not None]
        return AllOf(verifiers) if len(verifiers) > 1 else (verifiers or [None])[0]
    if name == "none":
        return None
    if name == "thesis":
        if "tower" in problem.parameters:
            return ThesisPlacementRule.for_problem(problem)
        return None
    if isinstance(name, str) and name.startswith("reach:"):
        path = name[len("reach:") :]
        if not path:
            raise ValueError("verifier reach: needs a table file, reach:TABLE.yaml")
        return ReachVerifier(load_reach_table(path), problem)
    raise ValueError(f"unknown verifier {name!r} (choose from {SPEC_HELP})")


def verifier_chain(verifier):
    """``verifier`` and the verifiers it wraps as ``.verifier``, outermost first."""
    while verifier is not None:
        yield verifier
        verifier = getattr(verifier, "verifier", None)


def _thesis_place_reason(rule):
    def place_reason(position, level, direction, slot, others):
        del level, others  # the rule looks at the position and the slot only
        return OK if rule.slot_of(position) == (direction, slot) else "thesis_rule"

    return place_reason


class AllOf:
    """Several verifiers at once: an action is feasible when every one accepts it; the first
    rejection is the verdict. Symmetric, and keyed by the grounded query, when all parts are.
    ``impossibility`` combines the parts that judge puts and picks by their keys (the reach
    table and the thesis rule)."""

    def __init__(self, verifiers):
        self.verifiers = tuple(verifiers)
        if all(hasattr(v, "query_key") for v in self.verifiers):
            self.query_key = self._query_key
        self.symmetric = all(getattr(v, "symmetric", False) for v in self.verifiers)

    def _query_key(self, state, action):
        return tuple(v.query_key(state, action) for v in self.verifiers)

    def __call__(self, state, action):
        for verifier in self.verifiers:
            verdict = verifier(state, action)
            if not getattr(verdict, "feasible", verdict):
                return verdict
        return verdict

    def impossibility(self, problem):
        places, picks = [], []
        for verifier in self.verifiers:
            if isinstance(verifier, ReachVerifier):
                places.append(verifier.place_reason)
                picks.append(verifier.pick_reason)
            elif isinstance(verifier, ThesisPlacementRule):
                places.append(_thesis_place_reason(verifier))
            else:  # a verifier that cannot be judged by keys: only a search can tell
                return None
        if not any(isinstance(v, ReachVerifier) for v in self.verifiers):
            return None

        def first_failure(judges, *key):
            return next((r for r in (judge(*key) for judge in judges) if r != OK), OK)

        return find_impossibility(
            problem,
            lambda *key: first_failure(places, *key),
            lambda *key: first_failure(picks, *key),
        )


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
    verifier, ``hits`` were answered from memory (``COUNTERS``: pid adds its workers' to
    them through ``add_counts``, under the lock, as the answering thread of a
    ``ParentAnsweredVerifier`` may be counting meanwhile). Exceptions are not kept.
    Thread-safe.
    """

    COUNTERS = ("calls", "hits")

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

    def add_counts(self, added):
        """Add ``added`` ({counter name: difference}) to the counters."""
        with self._lock:
            for name, delta in added.items():
                setattr(self, name, getattr(self, name) + delta)
