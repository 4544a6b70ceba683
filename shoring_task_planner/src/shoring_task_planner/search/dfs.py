"""Prolog-order depth-first search: ``solve/5`` of listings 5.12 and 5.19.

The goal test comes first. Then operators are selected in the domain's order;
each selection is one planning step (the count the thesis's tables print).
For every binding of the selected operator, in Prolog order, the optimizations
filter it, the verifier (the geometric check) judges it, and the search
recurses on ``(State - Delete) ++ Add``. The first plan found ends the search.
"""

import sys

from ..strips import State, apply_effects
from .common import Clock, CompiledProblem, SearchLimits, SearchOptions, SearchResult, Stop


def depth_first(
    problem,
    options=SearchOptions(),
    verifier=None,
    length_bound=None,
    limits=SearchLimits(),
    progress=None,
    compiled=None,
):
    """Search ``problem``; ``length_bound`` defaults to the problem's (the literal ``Max``).

    ``verifier(state, action)`` returns a truthy verdict (or a :class:`Verdict`) for
    actions that are geometrically feasible; None accepts every action without a call.
    ``progress(steps, checks, depth)`` is called about once a second.
    """
    compiled = compiled or CompiledProblem(problem)
    bound = problem.length_bound if length_bound is None else length_bound
    if options.length and bound is None:
        raise ValueError(f"problem {problem.name}: length limitation needs a length bound")
    run = _Run(compiled, options, verifier, bound, limits, progress)
    return run.result("dfs")


class _Run:
    def __init__(self, compiled, options, verifier, bound, limits, progress):
        self.compiled = compiled
        self.options = options
        self.verifier = verifier
        self.bound = bound if options.length else None
        self.limits = limits
        self.clock = Clock(limits, progress)
        self.steps = 0
        self.checks = 0
        self.rejected = 0
        self.expansions = 0
        self.plan = []

    def result(self, search_name, prefix=(), table=None):
        """Search from the initial state, or from the node that ``prefix`` (the plan so far)
        reaches in ``table`` (a subtree of parallel deepening)."""
        status, message = "exhausted", ""
        self.plan = list(prefix)
        old_limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old_limit, 2 * self.limits.max_depth + 200))
        try:
            start = self.compiled.initial if table is None else table
            if self._solve(start, len(self.plan)):
                status = "found"
            elif self.bound is not None:
                message = (
                    f"no plan with at most {self.bound + 1} actions (length bound {self.bound})"
                )
            else:
                message = "no plan: the search space is exhausted"
        except Stop as stop:
            status, message = stop.status, stop.message
        finally:
            sys.setrecursionlimit(old_limit)
        return SearchResult(
            status=status,
            plan=tuple(self.plan) if status == "found" else (),
            planning_steps=self.steps,
            geometric_checks=self.checks,
            seconds=self.clock.elapsed(),
            length_bound=self.bound,
            search=search_name,
            options=self.options,
            message=message,
            rejected=self.rejected,
            expansions=self.expansions,
        )

    def _solve(self, table, depth):
        compiled = self.compiled
        if compiled.goal(table):
            return True
        self.expansions += 1
        if self.steps >= self.clock.next_check:
            self.clock.check(self.steps, self.checks, depth)
        if depth >= self.limits.max_depth:
            raise Stop(
                "runaway",
                f"search depth reached {self.limits.max_depth} without a plan "
                "(the stack limit a Prolog interpreter would hit)",
            )
        options = self.options
        plan = self.plan
        if self.bound is not None and depth > self.bound:
            # Every operator is selected, and each fails the length test.
            self.steps += len(compiled.matchers)
            return False
        last_name = plan[-1][0] if depth else None
        second_last = plan[-2] if depth >= 2 and options.toggle else None
        verifier = self.verifier
        for name, match in compiled.matchers:
            self.steps += 1
            if options.action and name == last_name:
                continue
            for action, deletes, adds in match(table):
                if action == second_last:
                    continue
                self.checks += 1
                if verifier is not None and not _feasible(
                    verifier(State(compiled.domain, table), action)
                ):
                    self.rejected += 1
                    continue
                plan.append(action)
                if self._solve(apply_effects(table, deletes, adds), depth + 1):
                    return True
                plan.pop()
        return False


def _feasible(verdict):
    return verdict.feasible if hasattr(verdict, "feasible") else bool(verdict)
