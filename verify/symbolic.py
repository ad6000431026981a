"""Symbolic validation of a subgoal plan against a compiled recipe problem.

unified-planning's sequential simulator decides: the plan is walked once, step by step,
exactly as its sequential plan validator walks it (the unmet conditions of each step in
the state before it, then the step applied, then the goals), and the walk itself names the
first inapplicable step, its unmet conditions and the goals left unmet, as structured data
rather than log text. The problem's one simulator is shared (`CompiledProblem.simulator`),
so an action grounded once is never grounded again.
"""

from __future__ import annotations

from collections.abc import Sequence

from unified_planning.exceptions import UPConflictingEffectsException, UPInvalidActionError
from unified_planning.model import State
from unified_planning.model.walkers import StateEvaluator
from unified_planning.plans import ActionInstance

from domains.core import Subgoal, Verdict
from domains.pddl.compact import CompactProblem, NotCompact
from domains.pddl.compile import CompiledProblem
from domains.pddl.simulator import ExpandingSimulator


def validate(compiled: CompiledProblem, subgoals: Sequence[Subgoal]) -> Verdict:
    """Whether `subgoals`, executed in order from the initial state, are applicable and
    reach the recipe's goal. A subgoal that cannot even be grounded (an object the problem
    lacks) is the failing step."""
    instances: list[ActionInstance] = []
    for index, subgoal in enumerate(subgoals):
        grounding = compiled.ground(subgoal)
        if grounding.action is None:
            assert grounding.error is not None  # a subgoal that grounds to nothing says why
            return _walk(compiled, instances, failing=(index, str(subgoal), grounding.error))
        instances.append(grounding.action)
    return _walk(compiled, instances)


def _walk(compiled: CompiledProblem, instances: list[ActionInstance],
          failing: tuple[int, str, str] | None = None) -> Verdict:
    """Replay the plan: on the compact states where the problem has them, else (or for a
    step whose action the simulator finds never applicable, whose failure it names from
    the schema) in the simulator. Both give the same verdict (tests/test_compact.py)."""
    compact = compiled.compact()
    if compact is not None:
        try:
            verdict = _walk_compact(compact, instances, failing)
        except NotCompact:
            verdict = None
        if verdict is not None:
            return verdict
    return _walk_simulator(compiled, instances, failing)


def _walk_compact(compact: CompactProblem, instances: list[ActionInstance],
                  failing: tuple[int, str, str] | None) -> Verdict | None:
    """The verdict from the compact states; None where the simulator must answer."""
    state, actions = compact.initial, []
    for instance in instances:
        action = compact.action(instance)
        if action is None:
            return None
        actions.append(action)
    steps = tuple(a.text for a in actions)
    for index, action in enumerate(actions):
        unmet = action.unmet(state)
        if unmet:
            return Verdict(False, index, action.text, tuple(str(c) for c in unmet), steps=steps)
        state = action.apply(state)
    if failing is not None:
        index, action_name, reason = failing
        return Verdict(False, index, action_name, (reason,), steps=steps)
    goals = tuple(str(goal) for goal in compact.unmet_goals(state))
    return Verdict(not goals, unsatisfied_goals=goals, steps=steps)


def _walk_simulator(compiled: CompiledProblem, instances: list[ActionInstance],
                    failing: tuple[int, str, str] | None = None) -> Verdict:
    """Replay the plan in the simulator: the verdict, and where and why it fails."""
    steps = tuple(str(a) for a in instances)
    simulator = compiled.simulator()
    state = simulator.get_initial_state()
    for index, instance in enumerate(instances):
        unmet = _unsatisfied(simulator, compiled, state, instance)
        if not unmet:
            state, unmet = _applied(simulator, state, instance)
        if unmet:
            return Verdict(False, index, str(instance), unmet, steps=steps)
    if failing is not None:
        index, action, reason = failing
        return Verdict(False, index, action, (reason,), steps=steps)
    goals = tuple(str(goal) for goal in simulator.get_unsatisfied_goals(state))
    return Verdict(not goals, unsatisfied_goals=goals, steps=steps)


def _unsatisfied(simulator: ExpandingSimulator, compiled: CompiledProblem, state: State,
                 instance: ActionInstance) -> tuple[str, ...]:
    try:
        conditions, _ = simulator.get_unsatisfied_conditions(state, instance)
    except UPInvalidActionError:
        # The grounded action's static preconditions are false: name them from the schema.
        return _static_failures(compiled, instance, state)
    return tuple(str(c) for c in conditions)


def _applied(simulator: ExpandingSimulator, state: State,
             instance: ActionInstance) -> tuple[State, tuple[str, ...]]:
    """The state after `instance`, or, as the validator has it, why it cannot be applied
    though its conditions hold (conflicting effects)."""
    try:
        return simulator.apply_unsafe(state, instance), ()
    except (UPInvalidActionError, UPConflictingEffectsException) as error:
        return state, (f"{instance} cannot be applied: {error}",)


def _static_failures(compiled: CompiledProblem, instance: ActionInstance, state: State) -> tuple[str, ...]:
    problem = compiled.problem
    substitute = problem.environment.substituter.substitute
    evaluator = StateEvaluator(problem)
    bindings = dict(zip(instance.action.parameters, instance.actual_parameters, strict=True))
    failed = []
    for condition in instance.action.preconditions:
        grounded = substitute(condition, {p: v for p, v in bindings.items()})
        if not evaluator.evaluate(grounded, state).bool_constant_value():
            failed.append(str(grounded))
    return tuple(failed) or (f"{instance} is never applicable",)
