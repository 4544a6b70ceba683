"""Greedy best-first search: best-first on ``h`` alone, each state expanded once."""

from .best_first import best_first
from .common import SearchLimits, SearchOptions

DEFAULT_HEURISTIC = "hff"


def greedy_best_first(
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
        priority=lambda g, h: h,
        search_name="gbfs",
        reopen=False,
        checks=checks,
    )
