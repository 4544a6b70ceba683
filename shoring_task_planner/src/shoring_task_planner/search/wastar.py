"""Weighted A*: best-first on ``g + W h`` (W >= 1); plans at most W times longer than optimal
when ``h`` is admissible."""

import math

from .best_first import best_first
from .common import SearchLimits, SearchOptions

DEFAULT_HEURISTIC = "hff"
DEFAULT_WEIGHT = 2.0


def check_weight(weight):
    """The weight as a float; ValueError unless it is finite and at least 1."""
    try:
        value = float(weight)
    except (TypeError, ValueError):
        raise ValueError(f"weight must be a number, got {weight!r}") from None
    if not math.isfinite(value) or value < 1:
        raise ValueError(f"weight must be finite and at least 1, got {weight!r}")
    return value


def weighted_astar(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    heuristic=DEFAULT_HEURISTIC,
    checks="lazy",
    weight=DEFAULT_WEIGHT,
):
    weight = check_weight(weight)
    return best_first(
        problem,
        options,
        verifier,
        length_bound,
        limits,
        progress,
        heuristic,
        priority=lambda g, h: g + weight * h,
        search_name="wastar",
        reopen=True,
        checks=checks,
    )
