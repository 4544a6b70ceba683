"""Search algorithms behind one registry: ``SEARCHES[name](problem, options, verifier, ...)``."""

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
from .iterative_deepening import iterative_deepening

SEARCHES = {
    "dfs": depth_first,
    "id": iterative_deepening,
}

__all__ = [
    "OPTIMIZATIONS",
    "SEARCHES",
    "CompiledProblem",
    "Iteration",
    "SearchLimits",
    "SearchOptions",
    "SearchResult",
    "Verdict",
    "depth_first",
    "iterative_deepening",
]
