"""The pure-symbolic baseline: a classical planner on the same compiled problem.

Fast Downward (or pyperplan) solves the recipe's problem, or a variant of it: another
initial state (a mid-plan state, for repair) and other goals (a failing step's
preconditions). Its plan comes back as subgoals, so it validates, compares and repairs
like a proposal. The planner runs in a child process of its own process group, so the time
limit is hard: on expiry the whole group, planner binaries included, is killed.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.model import FNode, Problem
from unified_planning.plans import ActionInstance
from unified_planning.shortcuts import OneshotPlanner

from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.pddl.compile import CompiledProblem
from domains.pddl.environment import quiet_environment

PLANNERS = ("fast-downward", "pyperplan")
SOLVED, UNSOLVABLE, TIMEOUT, ERROR = "solved", "unsolvable", "timeout", "error"
_STATUS = {Status.SOLVED_SATISFICING: SOLVED, Status.SOLVED_OPTIMALLY: SOLVED,
           Status.UNSOLVABLE_PROVEN: UNSOLVABLE, Status.UNSOLVABLE_INCOMPLETELY: UNSOLVABLE,
           Status.TIMEOUT: TIMEOUT}
_GRACE = 5.0  # seconds the child has, past the limit, to report its planner's own timeout

# A plan as it crosses the process boundary: (action name, object names) per step.
RawPlan = list[tuple[str, tuple[str, ...]]]


@dataclass(frozen=True)
class SymbolicOptions:
    planner: str = "fast-downward"
    time_limit: float = 60.0  # seconds, wall clock, for the whole call

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise InvalidInputError(f"planner {self.planner!r} is not one of {', '.join(PLANNERS)}")
        if not self.time_limit > 0:
            raise InvalidInputError(f"time limit {self.time_limit!r} must be a positive number of seconds")


@dataclass(frozen=True)
class SymbolicResult:
    status: str                      # solved | unsolvable | timeout | error
    subgoals: tuple[Subgoal, ...]    # the plan, when solved
    seconds: float
    reason: str | None = None        # why there is no plan

    @property
    def solved(self) -> bool:
        return self.status == SOLVED


def plan_symbolic(compiled: CompiledProblem, options: SymbolicOptions = SymbolicOptions(),
                  initial_state: Mapping[FNode, object] | None = None,
                  goals: Iterable[FNode] | None = None) -> SymbolicResult:
    """Plan from `initial_state` (fluent -> value, overriding the recipe's initial values;
    a simulator state works too) to `goals` (boolean expressions over the problem's
    fluents, replacing the recipe's goal), within `options.time_limit` seconds."""
    start = time.monotonic()
    problem = planning_problem(compiled, initial_state, goals)
    status, raw, reason = _run_in_child(problem, options)
    subgoals = tuple(_subgoal(compiled, name, args) for name, args in raw)
    return SymbolicResult(status, subgoals, time.monotonic() - start, reason)


def planning_problem(compiled: CompiledProblem, initial_state: Mapping[FNode, object] | None = None,
                     goals: Iterable[FNode] | None = None) -> Problem:
    """The compiled problem, or a copy with another initial state and goal."""
    if initial_state is None and goals is None:
        return compiled.problem
    problem = compiled.problem.clone()
    if initial_state is not None:
        for fluent, value in _values(compiled.problem, initial_state).items():
            problem.set_initial_value(fluent, value)
    if goals is not None:
        goals = list(goals)
        if not goals:
            raise InvalidInputError("goals is empty: give at least one condition to reach")
        problem.clear_goals()
        for goal in goals:
            problem.add_goal(goal)
    return problem


def _values(problem: Problem, state) -> dict[FNode, object]:
    """A dict as it is; a simulator state read at every fluent the problem starts with."""
    if isinstance(state, Mapping):
        return dict(state)
    if hasattr(state, "get_value"):
        return {fluent: state.get_value(fluent) for fluent in problem.initial_values}
    raise InvalidInputError(f"initial state {state!r} is neither a dict of fluent values nor a state")


def _run_in_child(problem: Problem, options: SymbolicOptions) -> tuple[str, RawPlan, str | None]:
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(problem, options, sender), daemon=True)
    child.start()
    sender.close()
    try:
        if receiver.poll(options.time_limit + _GRACE):
            return receiver.recv()
        return TIMEOUT, [], f"no plan within {options.time_limit:g} s"
    except EOFError:
        return ERROR, [], f"the {options.planner} process died (exit code {child.exitcode})"
    finally:
        _kill_group(child)
        receiver.close()


def _child(problem: Problem, options: SymbolicOptions, sender) -> None:
    os.setpgrp()  # planner binaries join this group, so one kill ends them all
    try:
        sender.send(_solve(problem, options))
    except Exception as error:  # reported to the parent, which has no other way to see it
        sender.send((ERROR, [], f"{type(error).__name__}: {error}"))


def _solve(problem: Problem, options: SymbolicOptions) -> tuple[str, RawPlan, str | None]:
    quiet_environment()
    params = {}
    if options.planner == "fast-downward":
        params["fast_downward_search_time_limit"] = f"{max(1, int(options.time_limit))}s"
    with OneshotPlanner(name=options.planner, params=params) as planner:
        result = planner.solve(problem, timeout=options.time_limit)
    status = _STATUS.get(result.status, ERROR)
    if status == SOLVED:
        raw = [(a.action.name, tuple(p.object().name for p in a.actual_parameters))
               for a in result.plan.actions]
        return status, raw, None
    return status, [], f"{options.planner}: {result.status.name.lower()}"


def _kill_group(child) -> None:
    if child.is_alive():
        try:
            os.killpg(child.pid, signal.SIGKILL)
        except ProcessLookupError:  # the child had not made its group yet
            child.kill()
    child.join()


def _subgoal(compiled: CompiledProblem, action: str, args: tuple[str, ...]) -> Subgoal:
    schema = next(a for a in compiled.actions.values() if a.name == action)
    objects = {o.name: o for o in compiled.problem.all_objects}
    return compiled.subgoal_of(ActionInstance(schema, tuple(objects[name] for name in args)))
