"""What every search takes and returns: options, limits, verdicts, results."""

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ..matching import compile_condition, compile_operator

OPTIMIZATIONS = ("length", "toggle", "action")


@dataclass(frozen=True)
class SearchOptions:
    """The thesis's optimizations (5.2.5), each switchable.

    length: ``length(Sofar, LEN), LEN =< Max`` before an action is added.
    toggle: the action may not equal the second-last action of the plan so far.
    action: the action's name may not equal the last action's name.
    """

    length: bool = True
    toggle: bool = True
    action: bool = True

    @classmethod
    def parse(cls, text):
        """``"length,toggle"`` -> options; ``""`` or ``"none"`` disables all."""
        names = [n.strip() for n in text.split(",") if n.strip() and n.strip() != "none"]
        unknown = [n for n in names if n not in OPTIMIZATIONS]
        if unknown:
            raise ValueError(
                f"unknown optimization {unknown[0]!r} (choose from {', '.join(OPTIMIZATIONS)})"
            )
        return cls(**{n: n in names for n in OPTIMIZATIONS})

    def names(self):
        return tuple(n for n in OPTIMIZATIONS if getattr(self, n))


@dataclass(frozen=True)
class SearchLimits:
    """Guards that stop a search that runs away; none of them changes a count that finishes.

    max_depth stands in for the Prolog interpreter's stack limit: a search that goes
    deeper is reported as ``runaway``. max_seconds and max_steps cap the whole run
    (status ``capped``).
    """

    max_depth: int = 2000
    max_seconds: float | None = None
    max_steps: int | None = None


@dataclass(frozen=True)
class Verdict:
    feasible: bool
    reason: str = ""
    cost: float = 0.0


# A verifier is any callable (state, action) -> Verdict (or a bool). ``state`` is the
# :class:`~shoring_task_planner.strips.State` before the action, ``action`` a ground tuple.
Verifier = Callable[[object, tuple], object]


@dataclass(frozen=True)
class Iteration:
    """One depth-limited run of iterative deepening."""

    length_bound: int
    planning_steps: int
    geometric_checks: int
    found: bool
    seconds: float


@dataclass(frozen=True)
class SearchResult:
    status: str  # "found", "exhausted" (no plan within the bound), "runaway" or "capped"
    plan: tuple[tuple, ...]
    planning_steps: int
    geometric_checks: int
    seconds: float
    length_bound: int | None
    search: str
    options: SearchOptions
    iterations: tuple[Iteration, ...] = ()
    message: str = ""
    rejected: int = 0  # candidate actions the verifier turned down
    extra: dict = field(default_factory=dict)
    expansions: int | None = None  # states whose successors were generated

    @property
    def found(self):
        return self.status == "found"


class Stop(Exception):
    """Raised inside a search to end it early; ``status`` says why."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.message = message


class CompiledProblem:
    """A problem's operators and goal compiled to matchers over per-predicate tables."""

    def __init__(self, problem):
        self.problem = problem
        self.domain = problem.domain
        slot_of = problem.domain.predicate_index()
        self.matchers = tuple(
            (op.name, compile_operator(op, slot_of)) for op in problem.domain.operators
        )
        self.goal = compile_condition(problem.goal, problem.goal_negative, slot_of)
        self.initial = problem.initial_state().table


class Clock:
    """Checks the time limit every few thousand steps, so the check costs nothing."""

    INTERVAL = 4096

    def __init__(self, limits, progress=None, progress_period_s=1.0):
        self.start = time.perf_counter()
        self.limits = limits
        self.next_check = self.INTERVAL
        self.progress = progress
        self.progress_period_s = progress_period_s
        self.next_progress = self.start + progress_period_s

    def elapsed(self):
        return time.perf_counter() - self.start

    def check(self, steps, checks, depth):
        self.next_check = steps + self.INTERVAL
        limits = self.limits
        if limits.max_steps is not None and steps >= limits.max_steps:
            raise Stop("capped", f"step cap of {limits.max_steps} reached")
        now = time.perf_counter()
        if limits.max_seconds is not None and now - self.start >= limits.max_seconds:
            raise Stop("capped", f"time cap of {limits.max_seconds:g} s reached")
        if self.progress is not None and now >= self.next_progress:
            self.next_progress = now + self.progress_period_s
            self.progress(steps, checks, depth)
