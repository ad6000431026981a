"""unified-planning's sequential simulator, grounding each action once into a form that is
cheap to apply: its universal effects expanded, its parameters substituted without the
generic expression walker.

The stock simulator keeps a grounded action's `forall` effects lifted and expands them,
object by object through the expression substituter, every time it applies the action: a
move's "leave every place" is one effect per thing of the world, rebuilt on each step, and
it was two thirds of a validation's time. Here the expansion happens once, when the action
is grounded, and grounding itself substitutes bottom-up through the expression manager.
Grounding otherwise follows unified-planning's grounder step for step (its simplifier
decides which preconditions and effect conditions are constant, and a contradiction leaves
no action); states, conditions, effect evaluation and conflicts are the stock simulator's.
`tests/test_simulator.py` checks that it yields the stock simulator's states and verdicts.
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import product

from unified_planning.engines.compilers.utils import get_fresh_name
from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.exceptions import UPConflictingEffectsException, UPUsageError
from unified_planning.model import Action, Effect, FNode, InstantaneousAction, Problem
from unified_planning.model.operators import OperatorKind
from unified_planning.model.walkers import Simplifier

_QUANTIFIERS = frozenset({OperatorKind.EXISTS, OperatorKind.FORALL})
Binding = dict[FNode, FNode]


class ExpandingSimulator(UPSequentialSimulator):
    """A `UPSequentialSimulator` whose grounded actions carry no universal effect."""

    def __init__(self, problem: Problem, **options) -> None:
        super().__init__(problem, **options)
        self._grounded: dict[tuple[Action, tuple[FNode, ...]], InstantaneousAction | None] = {}

    def _ground_action(self, action: Action, params: tuple[FNode, ...]) -> InstantaneousAction | None:
        key = (action, tuple(params))
        if key not in self._grounded:
            if action not in self._actions or not isinstance(action, InstantaneousAction):
                raise UPUsageError(f"The given action: {action.name} does not belong to the given problem.")
            self._grounded[key] = ground(action, params, self._problem, self._grounder.simplifier)
        return self._grounded[key]


def ground(action: InstantaneousAction, params: tuple[FNode, ...], problem: Problem,
           simplifier: Simplifier) -> InstantaneousAction | None:
    """`action` with `params` for its parameters, as unified-planning's grounder makes it
    (`create_action_with_given_subs`) but with universal effects expanded; None when its
    preconditions simplify to false or two of its effects conflict."""
    em = problem.environment.expression_manager
    binding = {em.ParameterExp(p): v for p, v in zip(action.parameters, params, strict=True)}
    grounded = InstantaneousAction(get_fresh_name(problem, action.name, [str(v) for v in params]),
                                   _env=action.environment)
    preconditions = simplifier.simplify(em.And([_substitute(c, binding) for c in action.preconditions]))
    if preconditions.is_false():
        return None
    if not preconditions.is_true():
        for condition in preconditions.args if preconditions.is_and() else (preconditions,):
            grounded.add_precondition(condition)
    try:
        for effect in action.effects:
            condition = simplifier.simplify(_substitute(effect.condition, binding))
            if condition.is_false():
                continue
            for instance in _instances(effect, condition, binding, problem):
                grounded._add_effect_instance(instance)  # private, as unified-planning's grounder adds them
    except UPConflictingEffectsException:
        return None
    return grounded


def _instances(effect: Effect, condition: FNode, binding: Binding, problem: Problem) -> Iterator[Effect]:
    """The ground effects of one effect of the action, in `Effect.expand_effect`'s order."""
    fluent, value = _substitute(effect.fluent, binding), _substitute(effect.value, binding)
    if not effect.is_forall():
        yield Effect(fluent, value, condition, effect.kind)
        return
    em = problem.environment.expression_manager
    variables = [em.VariableExp(v) for v in effect.forall]
    for objects in product(*(problem.objects(v.type) for v in effect.forall)):
        each = dict(zip(variables, (em.ObjectExp(o) for o in objects), strict=True))
        yield Effect(_substitute(fluent, each), _substitute(value, each),
                     _substitute(condition, each), effect.kind)


def _substitute(node: FNode, binding: Binding) -> FNode:
    """`node.substitute(binding)`, rebuilt bottom-up through the expression manager (which
    shares equal nodes) rather than by the generic walker, which costs several times as
    much on these small expressions; a quantifier, which binds variables, goes to the walker."""
    if node in binding:
        return binding[node]
    if not node.args:
        return node
    if node.node_type in _QUANTIFIERS:
        return node.substitute(binding)
    args = tuple(_substitute(arg, binding) for arg in node.args)
    if args == tuple(node.args):
        return node
    payload = node._content.payload  # private: FNode has no public accessor for every kind
    return node.environment.expression_manager.create_node(node.node_type, args, payload)
