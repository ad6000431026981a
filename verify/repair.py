"""Plan repair: turn a rejected subgoal plan into one the validator accepts, edit by edit.

Walk the plan in the simulator. At a step that cannot apply, find the one step from
`suggestions` (the recipe's own subgoals: the knowledge of how this dish is made) that would
make it applicable. If the plan itself takes that step later, the blocked step was
proposed too early: it waits, and is moved to just after the plan's own step, or dropped
if by then it changes nothing (so the plan does not do the enabling step twice). Otherwise
insert the suggested step; failing that, and with `planner_seconds` to spend, insert the
steps Fast Downward finds from the current state to the step's preconditions; failing
both, drop the step. After the last step, complete towards the goal with the suggested
steps that apply, in their order, then, if the goal is still unmet, with Fast Downward's
plan from there. Every edit is recorded with its reason; the number of edits and the time
are bounded. The result is only a repair if `verify.symbolic.validate` accepts it: the
caller checks.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from unified_planning.exceptions import UPInvalidActionError
from unified_planning.model import FNode, State

from domains.core import Subgoal, Verdict
from domains.pddl.compile import CompiledProblem
from verify.planner import SymbolicOptions, plan_symbolic
from verify.symbolic import validate


@dataclass(frozen=True)
class RepairOptions:
    max_edits: int = 40
    time_limit: float = 20.0
    planner_seconds: float = 0.0  # Fast Downward's share per call; 0: knowledge only (it takes 5-50 s)


@dataclass(frozen=True)
class Edit:
    """One change to the plan: `kind` is insert, drop, move, complete or (by
    `verify.align`) replace; `step` its index in the repaired plan (for a drop, the index
    the dropped step had there)."""

    kind: str
    step: int
    subgoal: Subgoal
    reason: str

    def to_dict(self) -> dict:
        return {"kind": self.kind, "step": self.step, "subgoal": str(self.subgoal), "reason": self.reason}


@dataclass(frozen=True)
class RepairResult:
    subgoals: tuple[Subgoal, ...]
    edits: tuple[Edit, ...]
    exhausted: str | None  # why repair stopped early: edit or time budget; None if it ran out of work
    verdict: Verdict       # the validator's verdict on `subgoals`


class _Walker:
    """The simulator at the end of the plan built so far."""

    def __init__(self, compiled: CompiledProblem) -> None:
        self.compiled = compiled
        self.simulator = compiled.simulator()  # shared: what it grounded stays grounded
        self.state = self.simulator.get_initial_state()

    def applicable(self, subgoal: Subgoal, state: State | None = None) -> bool:
        grounding = self.compiled.ground(subgoal)
        if grounding.action is None:
            return False
        try:
            return self.simulator.is_applicable(state or self.state, grounding.action)
        except UPInvalidActionError:
            return False

    def after(self, subgoal: Subgoal, state: State | None = None) -> State:
        return self.simulator.apply(state or self.state, self.compiled.ground(subgoal).action)

    def goals_met(self) -> bool:
        return not self.simulator.get_unsatisfied_goals(self.state)

    def take(self, subgoal: Subgoal, plan: list[Subgoal]) -> None:
        """Apply `subgoal` and append it to `plan`."""
        self.state = self.after(subgoal)
        plan.append(subgoal)


def repair_plan(compiled: CompiledProblem, plan: Sequence[Subgoal], suggestions: Sequence[Subgoal],
                options: RepairOptions = RepairOptions()) -> RepairResult:
    """`plan` mended with `suggestions` (the recipe's own steps) and, with
    `options.planner_seconds`, Fast Downward; the result carries the final plan's verdict."""
    deadline = time.monotonic() + options.time_limit
    repaired: list[Subgoal] = []
    edits: list[Edit] = []

    def budget_left() -> str | None:
        if len(edits) >= options.max_edits:
            return f"edit budget of {options.max_edits} spent"
        if time.monotonic() > deadline:
            return f"time budget of {options.time_limit:.0f} s spent"
        return None

    walker = _Walker(compiled)
    waiting: list[tuple[Subgoal, Subgoal]] = []  # (a step proposed too early, the plan's later step it needs)
    for index, subgoal in enumerate(plan):
        stop = budget_left()
        if stop:
            _drop_waiting(waiting, edits, len(repaired), "when repair stopped")
            return _result(compiled, repaired, edits, stop)
        if not walker.applicable(subgoal):
            inserted = _enabling_step(walker, subgoal, suggestions, repaired)
            if inserted is not None and inserted in plan[index + 1:]:
                waiting.append((subgoal, inserted))
                continue
            steps = [inserted] if inserted is not None else _planned(
                walker, _preconditions(compiled, subgoal), options, deadline)
            if not steps:
                edits.append(Edit("drop", len(repaired), subgoal,
                                  "not applicable, and no suggested or planned step makes it so"))
                continue
            source = "" if inserted is not None else " (Fast Downward)"
            for step in steps:
                edits.append(Edit("insert", len(repaired), step, f"makes {subgoal} applicable{source}"))
                walker.take(step, repaired)
        walker.take(subgoal, repaired)
        _take_waiting(walker, waiting, repaired, edits)
    _drop_waiting(waiting, edits, len(repaired), "which did not make it applicable")
    stop = _complete(walker, suggestions, repaired, edits, budget_left)
    if stop is None and not walker.goals_met():
        for step in _planned(walker, None, options, deadline):
            edits.append(Edit("complete", len(repaired), step, "towards the unmet goal (Fast Downward)"))
            walker.take(step, repaired)
    return _result(compiled, repaired, edits, stop)


def _result(compiled: CompiledProblem, repaired: list[Subgoal], edits: list[Edit],
            stop: str | None) -> RepairResult:
    return RepairResult(tuple(repaired), tuple(edits), stop, validate(compiled, repaired))


def _take_waiting(walker: _Walker, waiting: list[tuple[Subgoal, Subgoal]], repaired: list[Subgoal],
                  edits: list[Edit]) -> None:
    """Take each waiting step whose awaited step is done and that applies now, in the order
    they waited; one that would change nothing (its effect came with the awaited step) is
    dropped instead."""
    for entry in list(waiting):
        step, needed = entry
        if needed not in repaired or not walker.applicable(step):
            continue
        waiting.remove(entry)
        if walker.after(step) == walker.state:
            edits.append(Edit("drop", len(repaired), step, f"changes nothing once {needed} is done"))
            continue
        edits.append(Edit("move", len(repaired), step, f"after {needed}, which the plan does later"))
        walker.take(step, repaired)


def _drop_waiting(waiting: list[tuple[Subgoal, Subgoal]], edits: list[Edit], at: int, why: str) -> None:
    edits.extend(Edit("drop", at, step, f"waited for {needed}, {why}") for step, needed in waiting)
    waiting.clear()


def _preconditions(compiled: CompiledProblem, subgoal: Subgoal) -> list[FNode] | None:
    """The grounded preconditions of a subgoal's action, as planner goals."""
    action = compiled.ground(subgoal).action
    if action is None:
        return None
    substitute = compiled.problem.environment.substituter.substitute
    bindings = dict(zip(action.action.parameters, action.actual_parameters, strict=True))
    return [substitute(condition, bindings) for condition in action.action.preconditions]


def _planned(walker: _Walker, goals: list[FNode] | None, options: RepairOptions,
             deadline: float) -> list[Subgoal]:
    """Fast Downward's steps from the current state to `goals` (None: the recipe's goal),
    when the options give it time; each step is checked as it is taken."""
    seconds = min(options.planner_seconds, deadline - time.monotonic())
    if seconds < 1.0 or goals == []:
        return []
    result = plan_symbolic(walker.compiled, SymbolicOptions(time_limit=seconds),
                           initial_state=walker.state, goals=goals)
    steps, state = [], walker.state
    for step in result.subgoals if result.solved else ():
        if not walker.applicable(step, state):
            return []
        state = walker.after(step, state)
        steps.append(step)
    return steps


def _enabling_step(walker: _Walker, blocked: Subgoal, suggestions: Sequence[Subgoal],
                   done: Sequence[Subgoal]) -> Subgoal | None:
    for candidate in suggestions:
        if candidate == blocked or candidate in done or not walker.applicable(candidate):
            continue
        if walker.applicable(blocked, walker.after(candidate)):
            return candidate
    return None


def _complete(walker: _Walker, suggestions: Sequence[Subgoal], repaired: list[Subgoal],
              edits: list[Edit], budget_left: Callable[[], str | None]) -> str | None:
    """While the goal is unmet, append the suggested steps that apply, in their order: first
    those not yet taken, then, in a second pass, any (toasting bread again needs the
    toaster switched on again)."""
    for second_pass in (False, True):
        for candidate in suggestions:
            if walker.goals_met():
                return None
            stop = budget_left()
            if stop:
                return stop
            taken = candidate in repaired
            if (taken and not second_pass) or (repaired and repaired[-1] == candidate) \
                    or not walker.applicable(candidate) or walker.after(candidate) == walker.state:
                continue  # a step that changes nothing is no step
            edits.append(Edit("complete", len(repaired), candidate, "towards the unmet goal"))
            walker.take(candidate, repaired)
    return None
