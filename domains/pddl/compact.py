"""A compiled problem's states as integers: every ground fact a bit, every grounded action
its preconditions as tests of bits and its effects as masks, for walking plans fast.

unified-planning's simulator keeps a state as a map from fluent expressions to value nodes
and evaluates every condition through its expression walker: some 3 ms a step of a plan
here. The problems this project compiles are boolean (typed objects, boolean fluents,
negative and disjunctive conditions, conditional and universal effects, constant values),
and on those a state is a set of true facts: here an int, one bit per fact, so that an
action's unconditional effects are two mask operations. Actions are grounded by the
problem's one `ExpandingSimulator` (each once), then translated once.

The semantics are the stock simulator's: preconditions and effect conditions are read in
the state before the step; a fact that one effect adds and another deletes ends true (its
add-after-delete rule); the goals are checked in order. A problem outside that fragment
(numeric fluents, state invariants, ...) has no compact form (`compact_problem` gives
None) and is walked by the simulator. tests/test_compact.py holds both to the same states
and verdicts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from unified_planning.model import FNode, InstantaneousAction, Problem
from unified_planning.model.operators import OperatorKind
from unified_planning.plans import ActionInstance

from domains.pddl.simulator import ExpandingSimulator

State = int  # bit i set: fact i is true
Test = Callable[[State], bool]


class NotCompact(Exception):
    """An expression or problem feature the compact form does not cover: walk the plan in
    the simulator instead."""


@dataclass(frozen=True)
class CompactAction:
    """A grounded action: its instance's text, its preconditions (the node, for naming an
    unmet one, and its test), the masks of its unconditional adds and deletes, and its
    conditional effects (test, bit, add or delete)."""

    text: str
    preconditions: tuple[tuple[FNode, Test], ...]
    adds: int
    deletes: int
    conditional: tuple[tuple[Test, int, bool], ...]

    def unmet(self, state: State) -> list[FNode]:
        """The preconditions false in `state`, in the action's order."""
        return [node for node, test in self.preconditions if not test(state)]

    def apply(self, state: State) -> State:
        adds, deletes = self.adds, self.deletes
        for test, bit, value in self.conditional:
            if test(state):  # read in the state before the step, as every effect is
                if value:
                    adds |= bit
                else:
                    deletes |= bit
        return (state & ~deletes) | adds  # a fact both added and deleted ends true


class CompactProblem:
    """A problem's facts as bits, its initial state and goals, and its grounded actions,
    each translated once (None: the simulator finds the action never applicable)."""

    def __init__(self, problem: Problem, simulator: ExpandingSimulator) -> None:
        if problem.state_invariants or any(not f.type.is_bool_type() for f in problem.fluents):
            raise NotCompact("numeric fluents or state invariants")
        defaults = problem.fluents_defaults
        if any(f not in defaults or defaults[f].bool_constant_value() for f in problem.fluents):
            raise NotCompact("a fluent without the default false")
        self.simulator = simulator
        self.facts: list[FNode] = []  # a fact gets its bit when first met; every fact starts false
        self.bits: dict[FNode, int] = {}
        initial = 0
        for fact, value in problem.explicit_initial_values.items():
            if not value.is_bool_constant():
                raise NotCompact(f"initial value {value}")
            if value.bool_constant_value():
                initial |= self._bit(fact)
        self.initial = initial
        self.goals = tuple((goal, self._test(goal)) for goal in problem.goals)
        self._actions: dict[tuple[str, tuple[FNode, ...]], CompactAction | None] = {}

    def action(self, instance: ActionInstance) -> CompactAction | None:
        """The instance's action, translated once; raises NotCompact for one outside the form.
        Keyed by the action's name (unique in a problem): hashing an action hashes its effects."""
        key = (instance.action.name, tuple(instance.actual_parameters))
        if key not in self._actions:
            grounded = self.simulator._ground_action(instance.action, instance.actual_parameters)
            self._actions[key] = None if grounded is None else self._translate(grounded, str(instance))
        return self._actions[key]

    def unmet_goals(self, state: State) -> list[FNode]:
        return [goal for goal, test in self.goals if not test(state)]

    def true_facts(self, state: State) -> frozenset[FNode]:
        return frozenset(f for f in self.facts if state & self.bits[f])

    def _translate(self, action: InstantaneousAction, text: str) -> CompactAction:
        if action.simulated_effect is not None:
            raise NotCompact("simulated effect")
        adds = deletes = 0
        conditional = []
        for effect in action.effects:
            if not effect.is_assignment() or effect.is_forall() or not effect.value.is_bool_constant():
                raise NotCompact(f"effect {effect}")
            bit, value = self._bit(effect.fluent), effect.value.bool_constant_value()
            if effect.is_conditional():
                conditional.append((self._test(effect.condition), bit, value))
            elif value:
                adds |= bit
            else:
                deletes |= bit
        return CompactAction(text, tuple((c, self._test(c)) for c in action.preconditions), adds, deletes,
                             tuple(conditional))

    def _bit(self, fact: FNode) -> int:
        bit = self.bits.get(fact)
        if bit is None:
            if not all(arg.is_object_exp() for arg in fact.args):
                raise NotCompact(f"fluent {fact} is not ground")
            bit = self.bits[fact] = 1 << len(self.facts)
            self.facts.append(fact)
        return bit

    def _test(self, node: FNode) -> Test:
        """`node` as a test of a state's bits."""
        kind = node.node_type
        if node.is_fluent_exp():
            bit = self._bit(node)
            return lambda state: state & bit != 0
        if node.is_bool_constant():
            value = node.bool_constant_value()
            return lambda state: value
        parts = [self._test(arg) for arg in node.args]
        if kind == OperatorKind.NOT:
            [inner] = parts
            if node.arg(0).is_fluent_exp():  # the commonest shape: a negated fact
                bit = self._bit(node.arg(0))
                return lambda state: state & bit == 0
            return lambda state: not inner(state)
        if kind == OperatorKind.AND:
            return lambda state: all(test(state) for test in parts)
        if kind == OperatorKind.OR:
            return lambda state: any(test(state) for test in parts)
        if kind == OperatorKind.IMPLIES:
            premise, conclusion = parts
            return lambda state: not premise(state) or conclusion(state)
        if kind == OperatorKind.IFF:
            left, right = parts
            return lambda state: left(state) == right(state)
        raise NotCompact(f"condition {node}")


def compact_problem(problem: Problem, simulator: ExpandingSimulator) -> CompactProblem | None:
    """The compact form of `problem`, or None where it uses what the form lacks."""
    try:
        return CompactProblem(problem, simulator)
    except NotCompact:
        return None
