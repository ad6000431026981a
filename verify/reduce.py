"""A smaller problem for the classical planner, whose every plan is a plan of the full one.

Fast Downward's time on the compiled problems went to its translator, not its search: each
schema takes a thing, a target and a relation, typed but otherwise free, so the translator
instantiated every thing to every place, then split each instance once per disjunct of its
precondition (an affordance is `product or pourable or crackable or cooked`, a target must
exist "if it is food", ...), copying every effect into each split: 23,938 operators for
the club sandwich, whose plan uses 20. What it could not see is that most of those
disjuncts are facts of the kitchen that never change. So the planner gets a problem
rewritten from the planning problem (`verify.planner.planning_problem`):

- its objects less the tools nothing lies in and no goal names (a tool serves through the
  kitchen's nullary `tool_to_...` facts, which stay; as an object it is only ever a place);
- each schema instantiated here for every thing it can act on (target and relation stay
  parameters), the instance's conditions simplified with what cannot change:
  a fluent no action writes keeps its initial value (item, cookware, pourable, ...); one no
  action deletes stays true where it starts true (raw things exist); one no action adds
  stays false where it starts false; equalities of objects are decided. An instance whose
  precondition comes out false is left out, an effect whose condition does is dropped, and
  what remains of a disjunction is what can still change;
- a move's target restricted to what takes things, and to the ways it takes them
  (`receivers`: not into the package an ingredient came in; onto a board, into a pot),
  and its "not already there that way" made "not already there" (`_not_there`). These
  two only strengthen preconditions; should they leave no plan, `verify.planner` asks
  again without them (`sources=True`), then on the planning problem itself.

The guarantee: every plan of the reduced problem, mapped back through `full_plan`, is a
plan of the planning problem. Each reduced action is one full schema with its thing fixed,
its effects those of the full instance (the dropped ones had conditions false in every
reachable state), its precondition the full instance's (equal in every reachable state,
or stronger where targets are restricted); a tool left out is no constant of any schema
and takes part in no precondition of a step that does not name it, so the facts of the
kept objects evolve in the full problem exactly as in the reduced one, and the goals are
over kept objects. With `sources=True` the converse holds too: no plan is lost, except one
that uses a left-out tool as a place.
Whoever calls the planner still validates its plan on the full problem
(`verify.symbolic.validate`); `tests/test_planner_reduce.py` does so for the recipes.
"""

from __future__ import annotations

import itertools
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from unified_planning.model import Effect, Fluent, FNode, InstantaneousAction, Object, Problem
from unified_planning.shortcuts import BoolType

from domains.kinds import TABLE
from domains.pddl.compile import CompiledProblem, is_a
from domains.pddl.schemas import Vocabulary

TAKES = "hp_takes"  # the reduced problem's static fluent: what may take things, and how

# A plan step as the planner returns it: (action name, argument names).
Step = tuple[str, tuple[str, ...]]
# A full schema with some arguments fixed: (schema name, per parameter its object's name,
# or None where the reduced action takes it as a parameter, in order).
Origin = tuple[str, tuple[str | None, ...]]


@dataclass(frozen=True)
class ReducedProblem:
    problem: Problem
    origins: dict[str, Origin]  # reduced action name -> the full schema and fixed arguments

    def full_plan(self, steps: Iterable[Step]) -> list[Step]:
        """The reduced plan's steps as steps of the full problem's schemas."""
        plan = []
        for name, args in steps:
            schema, pattern = self.origins[name]
            given = iter(args)
            plan.append((schema, tuple(next(given) if fixed is None else fixed for fixed in pattern)))
        return plan


def reduce_problem(compiled: CompiledProblem, problem: Problem, sources: bool = False
                   ) -> ReducedProblem | None:
    """The reduced problem of `problem` (a planning problem of `compiled`), or None when its
    goal is decided by facts that never change (true already, or never reachable): the
    planner then gets the problem as it is and says so itself. Unless `sources`, nothing
    is moved into a source (`receivers`)."""
    v = compiled.vocabulary
    constant = _Constants(problem)
    kept = _kept_objects(problem, v)
    goals = [_simplify(goal, {}, constant.value) for goal in problem.goals]
    if any(g.is_false() for g in goals) or all(g.is_true() for g in goals):
        return None
    reduced = Problem(problem.name)
    reduced.add_objects(kept)
    origins: dict[str, Origin] = {}
    takes = None
    if not sources:
        takes = Fluent(TAKES, BoolType(), p=v.thing, r=v.spatial)
        reduced.add_fluent(takes, default_initial_value=False)
        for obj, relation in receivers(compiled, problem, kept):
            reduced.set_initial_value(takes(obj, relation), True)
    for action in problem.actions:
        moves = v.at in {e.fluent.fluent() for e in action.effects}
        for instance, origin in _instances(action, kept, v, constant.value, len(origins),
                                           strengthen=moves and takes is not None):
            if moves and takes is not None:
                instance.add_precondition(takes(*instance.parameters))
            reduced.add_action(instance)
            origins[instance.name] = origin
    for goal in goals:
        if not goal.is_true():
            reduced.add_goal(goal)
    _add_fluents(reduced, problem, set(kept))
    return ReducedProblem(reduced, origins)


def receivers(compiled: CompiledProblem, problem: Problem, kept: Sequence[Object]
              ) -> list[tuple[Object, Object]]:
    """What a step may put things into or onto, and how (in, on): every kept thing but the
    sources. A source is a vessel or machine something starts in that is none of the places
    a cook uses (a work surface, cookware, tableware, a heat source, the table) and that no
    goal names: the bag, package, jar or carton an ingredient comes in. A cook takes out of
    it and puts nothing into it. A vessel or machine takes things the way the goal or the
    start has things lie in it (a plate: on; a pot: in), both ways where neither says; a
    food takes things both ways. Should a plan need more, the planner is asked again with
    `sources`."""
    v = compiled.vocabulary
    initial = problem.explicit_initial_values
    named = set().union(set(), *(objects_in(goal) for goal in problem.goals))
    starts = {atom.args[1].object() for atom, value in initial.items()
              if atom.fluent() == v.at and value.is_true()}
    used = (v.work_surface, v.cookware, v.tableware, v.heat_source)
    table = compiled.objects.get(TABLE)

    def source(obj: Object) -> bool:
        em = problem.environment.expression_manager
        if obj.type == v.food or obj not in starts or obj in named or obj == table:
            return False
        return not any(initial.get(em.FluentExp(fluent, [em.ObjectExp(obj)]), em.FALSE()).is_true()
                       for fluent in used)

    ways: dict[Object, set[Object]] = {}
    for atoms in (problem.goals, [a for a, value in initial.items() if value.is_true()]):
        places = {a.args[0]: a.args[1] for a in atoms if a.is_fluent_exp() and a.fluent() == v.at}
        for a in atoms:
            if a.is_fluent_exp() and a.fluent() == v.lies and a.args[0] in places:
                ways.setdefault(places[a.args[0]].object(), set()).add(a.args[1].object())
    spatial = [o for o in problem.all_objects if o.type == v.spatial]
    return [(o, r) for o in kept if is_a(o.type, v.thing) and not source(o)
            for r in (spatial if o.type == v.food else ways.get(o, spatial))]


class _Constants:
    """The fluents' values that no action can change, as `value(fluent_exp)`: True, False,
    or None where the value may change."""

    def __init__(self, problem: Problem) -> None:
        adds: set[Fluent] = set()
        deletes: set[Fluent] = set()
        for action in problem.actions:
            for effect in action.effects:
                value = effect.value
                changed = adds if not value.is_bool_constant() or value.is_true() else deletes
                changed.add(effect.fluent.fluent())
                if not value.is_bool_constant():
                    deletes.add(effect.fluent.fluent())
        self._adds, self._deletes = adds, deletes
        self._initial = problem.explicit_initial_values
        self._defaults = problem.fluents_defaults

    def value(self, atom: FNode) -> bool | None:
        fluent = atom.fluent()
        start = self._initial.get(atom, self._defaults.get(fluent))
        if start is None or not start.is_bool_constant():
            return None
        if fluent not in self._adds and (fluent not in self._deletes or not start.is_true()):
            return start.is_true()
        if fluent not in self._deletes and start.is_true():
            return True
        return None


def _kept_objects(problem: Problem, v: Vocabulary) -> list[Object]:
    """Every object but the tools nothing starts in, no goal names and no schema names."""
    named: set[Object] = set()
    for goal in problem.goals:
        named |= objects_in(goal)
    for action in problem.actions:
        for condition in action.preconditions:
            named |= objects_in(condition)
        for effect in action.effects:
            named |= objects_in(effect.fluent) | objects_in(effect.condition)
    for atom, value in problem.explicit_initial_values.items():
        if atom.fluent() == v.at and value.is_true():
            named.add(atom.args[1].object())
    return [o for o in problem.all_objects if o.type != v.utensil or o in named]


def objects_in(expression: FNode) -> set[Object]:
    """The objects an expression names, at any depth."""
    if expression.is_object_exp():
        return {expression.object()}
    return set().union(set(), *(objects_in(a) for a in expression.args))


def _instances(action: InstantaneousAction, kept: Sequence[Object], v: Vocabulary,
               constant: Callable[[FNode], bool | None], numbered: int, strengthen: bool = False
               ) -> Iterable[tuple[InstantaneousAction, Origin]]:
    """`action` with its first parameter, the thing acted on, fixed to each kept object it
    can take, each simplified by `constant` (with `strengthen`, a move's "not there that
    way" made "not there", `_not_there`); instances whose precondition is false are not
    made. They are named `<action>__<n>`, numbered on from `numbered`. Fixing the target
    too left the translator less to do but cost more here in unified-planning's objects
    (1,656 actions for the club sandwich: 20 s to build and 22 s to write out on the busy
    machine, against 96 actions in 1.2 s and 1.6 s)."""
    fixed = action.parameters[:1]
    free = [p for p in action.parameters if p not in fixed]
    domains = [[o for o in kept if is_a(o.type, p.type)] for p in fixed]
    em = action.environment.expression_manager
    for objects in itertools.product(*domains):
        instance = InstantaneousAction(f"{action.name}__{numbered}",
                                       OrderedDict((p.name, p.type) for p in free), action.environment)
        # Bound: the fixed parameters to their objects, the free ones to the instance's own
        # (unified-planning's substituter is not thread-safe, and planners run in threads).
        binding = {p: em.ObjectExp(o) for p, o in zip(fixed, objects, strict=True)}
        binding |= {p: em.ParameterExp(instance.parameter(p.name)) for p in free}
        condition = _simplify(em.And(*action.preconditions), binding, constant)
        if condition.is_false():
            continue
        if strengthen:
            condition = _not_there(condition, v)
        numbered += 1
        if not condition.is_true():
            instance.add_precondition(condition)
        for effect in action.effects:
            _add_effect(instance, effect, binding, constant)
        names = {p: o.name for p, o in zip(fixed, objects, strict=True)}
        yield instance, (action.name, tuple(names.get(p) for p in action.parameters))


def _not_there(condition: FNode, v: Vocabulary) -> FNode:
    """A move's "not already there that way", not (at(x, t) and lies(x, r)), made "not
    already there": stronger, so sound, and the planner need not split the step in two.
    With one way a target takes things (`receivers`) it loses nothing but re-laying a thing
    where it already lies."""
    em = condition.environment.expression_manager
    conjuncts = list(condition.args) if condition.is_and() else [condition]
    for index, c in enumerate(conjuncts):
        inner = c.args[0] if c.is_not() else None
        if inner is not None and inner.is_and() and len(inner.args) == 2 \
                and [a.fluent() if a.is_fluent_exp() else None for a in inner.args] == [v.at, v.lies]:
            conjuncts[index] = em.Not(inner.args[0])
    return em.And(*conjuncts) if len(conjuncts) > 1 else conjuncts[0]


def _add_effect(instance: InstantaneousAction, effect: Effect, binding: dict,
                constant: Callable[[FNode], bool | None]) -> None:
    condition = _simplify(effect.condition, binding, constant)
    if not condition.is_false():
        instance.add_effect(_simplify(effect.fluent, binding, _never),
                            _simplify(effect.value, binding, _never), condition, forall=effect.forall)


def _never(atom: FNode) -> bool | None:
    """No atom is a constant: for the atom an effect writes."""
    return None


def _simplify(expression: FNode, binding: dict, constant: Callable[[FNode], bool | None]) -> FNode:
    """`expression` with parameters bound, ground atoms that `constant` knows replaced by
    their values, equalities of objects decided, and the Boolean connectives folded."""
    em = expression.environment.expression_manager
    if expression.is_parameter_exp():
        return binding.get(expression.parameter(), expression)
    if expression.is_bool_constant() or expression.is_object_exp() or expression.is_variable_exp():
        return expression
    args = [_simplify(a, binding, constant) for a in expression.args]
    if expression.is_fluent_exp():
        atom = em.FluentExp(expression.fluent(), args)
        known = constant(atom) if all(a.is_object_exp() for a in args) else None
        return atom if known is None else em.Bool(known)
    if expression.is_equals() and all(a.is_object_exp() for a in args):
        return em.Bool(args[0] == args[1])
    if expression.is_not():
        return _negated(args[0])
    if expression.is_implies():
        return _folded([_negated(args[0]), args[1]], disjunction=True)
    if expression.is_and() or expression.is_or():
        return _folded(args, disjunction=expression.is_or())
    return em.create_node(expression.node_type, tuple(args))  # an equality left open: rebuilt


def _negated(e: FNode) -> FNode:
    em = e.environment.expression_manager
    return em.Bool(not e.is_true()) if e.is_bool_constant() else em.Not(e)


def _folded(args: list[FNode], disjunction: bool) -> FNode:
    """A conjunction or disjunction of `args` without its constants: True absorbs a
    disjunction, False a conjunction, and the other constant drops out."""
    em = args[0].environment.expression_manager
    left = []
    for a in args:
        if a.is_bool_constant():
            if a.is_true() == disjunction:
                return em.Bool(disjunction)
            continue
        left.append(a)
    if not left:
        return em.Bool(not disjunction)
    return left[0] if len(left) == 1 else (em.Or(*left) if disjunction else em.And(*left))


def _add_fluents(reduced: Problem, problem: Problem, kept: set[Object]) -> None:
    """The fluents the reduced actions and goals read or write, with their initial values
    over the kept objects."""
    used: set[Fluent] = set()
    expressions = [*reduced.goals]
    for action in reduced.actions:
        expressions += action.preconditions
        expressions += [x for e in action.effects for x in (e.fluent, e.condition)]
    for expression in expressions:
        used |= _fluents(expression)
    for fluent in problem.fluents:
        if fluent in used:
            reduced.add_fluent(fluent, default_initial_value=problem.fluents_defaults.get(fluent))
    for atom, value in problem.explicit_initial_values.items():
        if atom.fluent() in used and objects_in(atom) <= kept:
            reduced.set_initial_value(atom, value)


def _fluents(expression: FNode) -> set[Fluent]:
    found = {expression.fluent()} if expression.is_fluent_exp() else set()
    return found.union(*(_fluents(a) for a in expression.args))
