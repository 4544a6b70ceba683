"""A*: best-first on ``g + h``; with an admissible heuristic (``hmax``) its plans are optimal."""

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
    )
