"""The planner node: plans the problem given by parameters and publishes the plan (latched).

Parameters (private):
  ~problem_file (str)            problem YAML (see the package README); or
  ~problem (dict)                the same schema inline, e.g. loaded with rosparam
  ~search (str, "dfs")           dfs | id | pid | astar | gbfs | wastar
  ~workers (int, cores <= 8)     pid: forked processes, in [1, 64]; with a geometric check
                                 server their checks are asked by this node, one at a time
  ~heuristic (str, "")           hadd | hff | hmax for astar, gbfs, wastar; "": the search's own
  ~weight (float, 2.0)           weight of wastar, finite and >= 1
  ~checks (str, "lazy")          astar, gbfs, wastar: lazy | eager geometric checking
  ~optimizations (str, "length,toggle,action")
  ~max_length (int, -1)          literal length bound Max; -1: the problem's own
  ~max_seconds (float, 0)        stop planning after this long; 0: no limit
  ~geometric_check_action (str, "")  GeometricCheck action server; empty: plan offline
  ~offline_verifier (str, "thesis")  verifier without a server: thesis | none | reach:TABLE.yaml
                                 | thesis+reach:TABLE.yaml (a reachability table, path as the
                                 CLI's: absolute, e.g. $(find pkg)/..., or relative to the
                                 node's working directory); a reach table that proves the
                                 tower impossible publishes that before any search (also
                                 for ~plan_from_state, with rejected_actions or not)
  ~server_wait_s (float, 5.0)    how long to wait for the server to come up
  ~answer_timeout_s (float, 30.0)  how long to wait for one check
  ~fault_retry_s (float, 0.0)    on a fault of the geometric check (server missing, died, frozen,
                                 aborted the check): ask again for this long; 0: end the planning
                                 at once with the cause (never counted as an infeasible action)
  ~cache_checks (bool, true)     ask the server once per distinct (state, action)
  ~plan_on_start (bool, true)
Topics: ~plan (shoring_msgs/Plan, latched). Services: ~replan (std_srvs/Trigger),
~plan_from_state (shoring_msgs/PlanFromState): plan from a given state to the problem's goal,
with the same search, optimizations and geometric check (a fresh check cache), and publish it;
the request's ``rejected_actions`` are infeasible in every state of that search (they are not
asked of the geometric check), e.g. a move that failed when it was executed.
"""

import dataclasses
import threading

import rospy
from shoring_common.ros.conversions import msg_to_action, msg_to_atoms
from shoring_common.terms import format_term
from shoring_common.yamldoc import load_from_parameters
from std_srvs.srv import Trigger, TriggerResponse

from shoring_msgs.msg import Plan
from shoring_msgs.srv import PlanFromState, PlanFromStateResponse

from ..parent_checks import ParentAnsweredVerifier
from ..problem_io import MAX_LENGTH_BOUND, ProblemFileError, load_problem, load_problem_text
from ..search import (
    CHECK_MODES,
    HEURISTICS,
    SEARCH_SETTINGS,
    SEARCHES,
    SearchLimits,
    SearchOptions,
    Verdict,
    run_search,
)
from ..search.parallel_deepening import DEFAULT_WORKERS
from ..search.wastar import DEFAULT_WEIGHT, check_weight
from ..strips import DomainError
from ..verifiers import CachingVerifier, make_verifier, verifier_chain
from .geometric_check import GeometricCheckUnavailable, GeometricCheckVerifier
from .plan_message import result_to_plan_msg


class PlannerConfigError(ValueError):
    """A parameter of the node is missing or wrong; the message names it."""


def load_problem_from_parameters(params):
    problem = load_from_parameters(
        params, "problem", load_problem, load_problem_text, PlannerConfigError
    )
    if problem is None:
        raise PlannerConfigError("set ~problem_file (a problem YAML) or ~problem (the same inline)")
    return problem


def offline_verifier_from_parameters(params, problem):
    """``~offline_verifier`` and the verifier it names for ``problem`` (None: no check); a bad
    spec or reachability table is PlannerConfigError naming the parameter and the table's
    file, line and key."""
    name = _text(params, "offline_verifier", "thesis")
    try:
        return name, make_verifier(name, problem)
    except ValueError as error:  # also a ReachTableError
        raise PlannerConfigError(f"~offline_verifier: {error}") from None


class RejectingVerifier:
    """A verifier that turns down the ground actions in ``rejected`` in every state and asks
    ``verifier`` (None: no check) about all others. ROS-free; ``rejected_calls`` counts the
    candidates it turned down itself."""

    COUNTERS = ("rejected_calls",)  # parallel deepening adds its workers' to it

    def __init__(self, verifier, rejected):
        self.verifier = verifier
        self.rejected = frozenset(tuple(a) for a in rejected)
        self.rejected_calls = 0

    def impossibility(self, problem):
        """The wrapped verifier's proof that ``problem`` has no plan, or None: turning actions
        down only takes plans away, so what it proves impossible stays impossible."""
        inner = getattr(self.verifier, "impossibility", None)
        return inner(problem) if inner else None

    def __call__(self, state, action):
        if action in self.rejected:
            self.rejected_calls += 1
            return Verdict(False, "failed when it was executed (rejected_actions)", 0.0)
        if self.verifier is None:
            return Verdict(True)
        return self.verifier(state, action)


class PlannerNode:
    def __init__(self, params):
        self.params = params
        # Every parameter is read and checked here, so that a bad one stops the node at
        # start-up naming it, not at the first plan.
        self.search = _text(params, "search", "dfs")
        self.max_length = _integer(params, "max_length", -1, -1, MAX_LENGTH_BOUND)
        # 0: no limit (documented); NaN or a negative number is no way to say so.
        self.max_seconds = _finite(params, "max_seconds", 0.0, 0.0, 1e6) or None
        self.check_action = _text(params, "geometric_check_action", "")
        self.server_wait_s = _finite(params, "server_wait_s", 5.0, 0.0, 3600.0)
        self.answer_timeout_s = _finite(params, "answer_timeout_s", 30.0, 1e-3, 3600.0)
        self.fault_retry_s = _finite(params, "fault_retry_s", 0.0, 0.0, 3600.0)
        self.cache_checks = _flag(params, "cache_checks", True)
        self.plan_on_start = _flag(params, "plan_on_start", True)
        if self.search not in SEARCHES:
            raise PlannerConfigError(
                f"~search: unknown search {self.search!r} ({', '.join(SEARCHES)})"
            )
        self.search_settings = self._search_settings(params)
        optimizations = _text(params, "optimizations", "length,toggle,action")
        try:
            self.options = SearchOptions.parse(optimizations)
        except ValueError as error:
            raise PlannerConfigError(f"~optimizations: {error}") from None
        self.problem = load_problem_from_parameters(params)
        # Built once: a reach table is read and checked against the problem at start-up, and
        # a state given to ~plan_from_state does not change what the verifier judges by.
        self.offline_verifier, self._offline = offline_verifier_from_parameters(
            params, self.problem
        )
        self.plan_pub = rospy.Publisher("~plan", Plan, queue_size=1, latch=True)
        self.replan_srv = rospy.Service("~replan", Trigger, self._on_replan)
        self.plan_from_state_srv = rospy.Service(
            "~plan_from_state", PlanFromState, self._on_plan_from_state
        )
        self._lock = threading.Lock()
        self._check_client = None
        self._forwarder = None

    def _search_settings(self, params):
        """The heuristic and weight the search takes; PlannerConfigError names a bad one."""
        heuristic = _text(params, "heuristic", "") or None
        if heuristic is not None and heuristic not in HEURISTICS:
            raise PlannerConfigError(
                f"~heuristic: unknown heuristic {heuristic!r} (choose from "
                f"{', '.join(HEURISTICS)}, or '' for the search's default)"
            )
        try:
            weight = check_weight(params.get("weight", DEFAULT_WEIGHT))
        except ValueError as error:
            raise PlannerConfigError(f"~weight: {error}") from None
        checks = _text(params, "checks", "lazy")
        if checks not in CHECK_MODES:
            raise PlannerConfigError(
                f"~checks: unknown check mode {checks!r} (choose from {', '.join(CHECK_MODES)})"
            )
        if "workers" in params and "workers" not in SEARCH_SETTINGS[self.search]:
            raise PlannerConfigError(f"~workers: applies to ~search pid, not {self.search}")
        workers = _integer(params, "workers", DEFAULT_WORKERS, 1, 64)
        settings = {"heuristic": heuristic, "weight": weight, "checks": checks, "workers": workers}
        takes = SEARCH_SETTINGS[self.search]
        return {key: value for key, value in settings.items() if key in takes}

    @classmethod
    def from_parameters(cls):
        return cls(rospy.get_param("~", {}))

    def _verifier(self, problem):
        """The verifier and its name: the ROS server if configured, else the offline rule.
        For pid, the checks of the forked workers come back to this process through a
        ParentAnsweredVerifier (self._forwarder, closed when the plan is done)."""
        action = self.check_action
        if action:
            # One action client for the node's life: a client made anew for each plan (each
            # replan) can miss the answer to its first goal while its result subscriber is
            # still connecting.
            if self._check_client is None:
                self._check_client = GeometricCheckVerifier(
                    action, self.answer_timeout_s, self.fault_retry_s
                )
            verifier = self._check_client
            verifier.wait_for_server(self.server_wait_s)
            if self.search == "pid":
                if self.cache_checks:  # one cache for all processes, in front of the server
                    verifier = CachingVerifier(verifier)
                verifier = self._forwarder = ParentAnsweredVerifier(verifier, problem.domain)
            if self.cache_checks:
                rospy.loginfo("planner: candidate actions go to %s, each distinct one once", action)
                return CachingVerifier(verifier), "geometric_check"
            rospy.loginfo("planner: every candidate action goes to the geometric check %s", action)
            return verifier, "geometric_check"
        name = self.offline_verifier
        rospy.loginfo(
            "planner: no geometric check server configured (~geometric_check_action); "
            "planning offline with the %r verifier",
            name,
        )
        return self._offline, f"{name} (offline)"

    def plan(self, problem=None, rejected_actions=()):
        with self._lock:
            return self._plan(self.problem if problem is None else problem, rejected_actions)

    def problem_from_state(self, atoms, length_bound=-1):
        """The node's problem with ``atoms`` as its initial state; ValueError naming the atom."""
        if length_bound < -1:
            raise ValueError(f"length_bound must be -1 (the problem's) or >= 0, got {length_bound}")
        try:
            return dataclasses.replace(
                self.problem,
                init=tuple(atoms),
                length_bound=self.problem.length_bound if length_bound == -1 else length_bound,
            )
        except DomainError as error:
            raise ValueError(f"the state cannot be planned from: {error}") from None

    def _plan(self, problem, rejected_actions=()):
        rospy.loginfo(
            "planner: problem %s, search %s, optimizations %s, length bound %s",
            problem.name,
            self.search,
            ",".join(self.options.names()) or "none",
            problem.length_bound,
        )
        self._forwarder = None
        try:
            verifier, verifier_name = self._verifier(problem)
        except (GeometricCheckUnavailable, ValueError) as error:
            return self._publish_failure(str(error))
        try:
            return self._search(problem, verifier, verifier_name, rejected_actions)
        finally:
            if self._forwarder is not None:
                self._forwarder.close()

    def _search(self, problem, verifier, verifier_name, rejected_actions):
        if rejected_actions:
            rospy.loginfo(
                "planner: rejected in every state for this plan: %s",
                " ".join(format_term(a) for a in rejected_actions),
            )
            verifier = RejectingVerifier(verifier, rejected_actions)
        max_length = self.max_length if problem is self.problem else -1
        max_seconds = self.max_seconds
        # the offline reach table's, also through RejectingVerifier
        impossible = getattr(verifier, "impossibility", None)
        impossible = impossible(problem) if impossible else None
        if impossible is not None:
            bound = problem.length_bound if max_length < 0 else max_length
            result = impossible.as_result(self.search, self.options, bound)
            msg = result_to_plan_msg(result, verifier_name, rospy.Time.now(), 0)
            self.plan_pub.publish(msg)
            rospy.logwarn("planner: no plan (impossible): %s", result.message)
            return msg
        try:
            result = run_search(
                self.search,
                problem,
                self.options,
                verifier,
                length_bound=None if max_length < 0 else max_length,
                limits=SearchLimits(max_seconds=max_seconds),
                progress=self._progress,
                **self.search_settings,
            )
        except GeometricCheckUnavailable as error:
            return self._publish_failure(str(error))
        except RuntimeError as error:
            fault = self._forwarder and self._forwarder.fault
            if isinstance(fault, GeometricCheckUnavailable):  # a worker's check: name the cause
                return self._publish_failure(str(fault))
            if self.search == "pid":  # a worker died or failed: the error names it
                return self._publish_failure(str(error))
            raise
        calls = _server_calls(verifier)
        msg = result_to_plan_msg(result, verifier_name, rospy.Time.now(), calls)
        self.plan_pub.publish(msg)
        if result.found:
            rospy.loginfo(
                "planner: plan of %d actions after %d planning steps and %d geometric checks "
                "(%d rejected, %d asked of the verifier) in %.3f s: %s",
                len(result.plan),
                result.planning_steps,
                result.geometric_checks,
                result.rejected,
                msg.verifier_calls,
                result.seconds,
                " ".join(format_term(a) for a in result.plan),
            )
        else:
            rospy.logwarn("planner: no plan (%s): %s", result.status, result.message)
        parallel = result.extra.get("parallel")
        if parallel:  # the counts above are id's; this is what the processes did
            rospy.loginfo(
                "planner: pid on %d workers: %d subtrees, %d steps of work, %d processes "
                "started, %d stopped runs",
                parallel["workers"],
                parallel["subtrees"],
                parallel["work_steps"],
                parallel["processes_started"],
                parallel["stopped_runs"],
            )
        return msg

    def _progress(self, steps, checks, depth):
        rospy.loginfo(
            "planner: %d planning steps, %d geometric checks, depth %d", steps, checks, depth
        )

    def _publish_failure(self, message):
        rospy.logerr("planner: %s", message)
        msg = Plan(found=False, message=message, search=self.search, length_bound=-1)
        msg.header.stamp = rospy.Time.now()
        msg.optimizations = list(self.options.names())
        self.plan_pub.publish(msg)
        return msg

    def _on_plan_from_state(self, request):
        try:
            problem = self.problem_from_state(msg_to_atoms(request.state), request.length_bound)
            rejected = tuple(msg_to_action(a) for a in request.rejected_actions)
            for action in rejected:
                if not action[0]:
                    raise ValueError("rejected_actions: an action without a name")
        except ValueError as error:
            rospy.logerr("planner: plan_from_state: %s", error)
            msg = Plan(found=False, message=str(error), search=self.search, length_bound=-1)
            msg.header.stamp = rospy.Time.now()
            return PlanFromStateResponse(plan=msg)
        return PlanFromStateResponse(plan=self.plan(problem, rejected))

    def _on_replan(self, _request):
        msg = self.plan()
        return TriggerResponse(success=msg.found, message=msg.message or f"{msg.length} actions")


def _server_calls(verifier):
    """The checks that reached the verifier behind the caches: the calls of the innermost
    CachingVerifier (pid's in the node, in front of the server), None without a cache."""
    caches = [v for v in verifier_chain(verifier) if isinstance(v, CachingVerifier)]
    return caches[-1].calls if caches else None


def _text(params, name, default):
    value = params.get(name, default)
    if not isinstance(value, str):
        raise PlannerConfigError(f"~{name} is {value!r}: give a text")
    return value


def _flag(params, name, default):
    value = params.get(name, default)
    if not isinstance(value, bool):
        raise PlannerConfigError(f"~{name} is {value!r}: give true or false")
    return value


def _integer(params, name, default, low, high):
    value = params.get(name, default)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise PlannerConfigError(f"~{name} is {value!r}: give an integer in [{low}, {high}]")
    return value


def _finite(params, name, default, low, high):
    """~name as a finite number in [low, high]; PlannerConfigError naming it otherwise."""
    value = params.get(name, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
        raise PlannerConfigError(
            f"~{name} is {value!r}: give a finite number in [{low:g}, {high:g}]"
        )
    return float(value)


def main():
    rospy.init_node("planner")
    try:
        node = PlannerNode.from_parameters()
    except (PlannerConfigError, ProblemFileError) as error:
        rospy.logfatal("planner: %s", error)
        raise SystemExit(2) from None
    if node.plan_on_start:
        node.plan()
    rospy.spin()
