"""Search algorithms behind one registry: ``SEARCHES[name](problem, options, verifier, ...)``.

``dfs`` and ``id`` are the thesis's searches (their counts are the thesis's tables), ``pid``
runs the bounds of ``id`` in parallel processes (``workers=``);
``astar``, ``gbfs`` and ``wastar`` search the ground task with a heuristic
(``heuristic=``, ``checks=`` lazy or eager; ``wastar`` also ``weight=``, ``astar`` also
``evaluation=`` eager or deferred).
:func:`run_search` passes each search only the settings it takes.
"""

from ..heuristics import HEURISTICS
from .astar import astar
from .best_first import CHECK_MODES, EVALUATION_MODES
from .common import (
    OPTIMIZATIONS,
    CompiledProblem,
    Iteration,
    SearchLimits,
    SearchOptions,
    SearchResult,
    Verdict,
)
from .dfs import depth_first
from .gbfs import greedy_best_first
from .iterative_deepening import iterative_deepening
from .parallel_deepening import parallel_iterative_deepening
from .wastar import check_weight, weighted_astar

SEARCHES = {
    "dfs": depth_first,
    "id": iterative_deepening,
    "pid": parallel_iterative_deepening,
    "astar": astar,
    "gbfs": greedy_best_first,
    "wastar": weighted_astar,
}

# The settings each search takes beyond the common ones.
SEARCH_SETTINGS = {
    "dfs": (),
    "id": (),
    "pid": ("workers",),
    "astar": ("heuristic", "checks", "evaluation"),
    "gbfs": ("heuristic", "checks"),
    "wastar": ("heuristic", "weight", "checks"),
}


def run_search(
    name,
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    heuristic=None,
    weight=None,
    checks=None,
    workers=None,
    evaluation=None,
):
    """Run ``SEARCHES[name]``; ``heuristic``/``weight`` None means the search's default.

    ValueError when a setting is given that the search does not take.
    """
    if name not in SEARCHES:
        raise ValueError(f"unknown search {name!r} (choose from {', '.join(SEARCHES)})")
    settings = {
        "heuristic": heuristic,
        "weight": weight,
        "checks": checks,
        "workers": workers,
        "evaluation": evaluation,
    }
    given = {key: value for key, value in settings.items() if value is not None}
    for key in given:
        if key not in SEARCH_SETTINGS[name]:
            takes = [s for s, keys in SEARCH_SETTINGS.items() if key in keys]
            raise ValueError(f"{key} applies to the searches {', '.join(takes)}, not {name}")
    return SEARCHES[name](
        problem,
        options,
        verifier,
        length_bound=length_bound,
        limits=limits,
        progress=progress,
        **given,
    )


__all__ = [
    "CHECK_MODES",
    "EVALUATION_MODES",
    "HEURISTICS",
    "OPTIMIZATIONS",
    "SEARCHES",
    "SEARCH_SETTINGS",
    "CompiledProblem",
    "Iteration",
    "SearchLimits",
    "SearchOptions",
    "SearchResult",
    "Verdict",
    "astar",
    "check_weight",
    "depth_first",
    "greedy_best_first",
    "iterative_deepening",
    "parallel_iterative_deepening",
    "run_search",
    "weighted_astar",
]
