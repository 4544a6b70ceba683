"""A*: best-first on ``g + h``; with an admissible heuristic (``hmax``) its plans are optimal.

``evaluation``: ``eager`` (the default) computes h of every successor when it is generated,
``deferred`` when it is popped (``best_first.py`` says why its plans are optimal too). Deferring
saves about 1 % of LM-cut's evaluations on towers and IPC Logistics (nearly every new successor
has an f within the optimal cost, so it is popped anyway), so it is not the default.
"""

from .best_first import best_first
from .common import SearchLimits, SearchOptions

DEFAULT_HEURISTIC = "hmax"


def astar(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    heuristic=DEFAULT_HEURISTIC,
    checks="lazy",
    evaluation="eager",
):
    return best_first(
        problem,
        options,
        verifier,
        length_bound,
        limits,
        progress,
        heuristic,
        priority=lambda g, h: g + h,
        search_name="astar",
        reopen=True,
        checks=checks,
        evaluation=evaluation,
    )
