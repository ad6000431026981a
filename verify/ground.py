"""A boolean planning problem grounded here, in plain Python, for Fast Downward's search.

Fast Downward's translator spent some 3 s of CPU on the reduced club sandwich (its
Datalog instantiation 1.7 s, the translation of conditional effects 1.2 s, its relaxed
reachability 0.3 s) for a search of 0.1 s, and unified-planning wrote the problem out as
PDDL for it first. The problems this project plans on are a small fragment of PDDL (typed
objects, boolean fluents, conditions built of atoms, not, and, or, implies and equalities
of objects, conditional and universal effects of constant values, a conjunctive goal), and
in that fragment grounding is direct: every action instance over objects of its parameters'
types, its conditions evaluated with what cannot change (a fluent no action writes keeps its
initial value; one no action deletes stays true where it starts true; one no action adds
stays false where it starts false) and written in disjunctive normal form, one operator per
disjunct, as the translator splits them. What the translator does after that is done here
too: an operator's effects on one fact follow PDDL's rule (a fact both added and deleted
ends true: a delete fires only where no add does), effects that cannot change a fact are
dropped, and a relaxed reachability analysis keeps the operators and facts a plan can reach,
the facts with one reachable value becoming constants. Beyond the translator, deletes of
facts nothing adds and effects on facts nothing reads go. The result is a `GroundTask`
of binary facts, which `verify.downward` writes as Fast Downward's SAS+ input.

Anything outside the fragment raises `NotGroundable`, and the planner then gives the
problem to Fast Downward's own translator. Nothing here is trusted: a plan found on the
ground task is mapped back and validated on the full problem by whoever called the planner.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from unified_planning.model import FNode, InstantaneousAction, Problem
from unified_planning.model.types import Type

from domains.pddl.compile import is_a

MAX_TERMS = 256  # disjuncts one condition may expand to before the task counts as too large

# A fact's literal: +(i + 1) is fact i true, -(i + 1) fact i false. A condition after
# grounding is True, False, a literal, or ("&" | "|", parts).
Literal = int
Term = frozenset[Literal]  # a conjunction of literals
_EMPTY: Term = frozenset()
_ALWAYS: list[Term] = [_EMPTY]  # the disjuncts of an unconditional effect's condition, shared
Formula = Any  # bool | Literal | tuple[str, tuple[Formula, ...]]
# A lifted expression compiled once per action: (kind, ...), its arguments an object's name
# or the index of a parameter (or of a universal effect's variable) in the binding.
_CONST, _ATOM, _NOT, _AND, _OR, _EQ = range(6)


class NotGroundable(Exception):
    """The problem is outside the fragment grounded here, or grows too large grounded."""


class OutOfTime(Exception):
    """The grounding did not finish by its deadline."""


@dataclass(frozen=True)
class Operator:
    """A ground action: the problem's action and its arguments (object names), its
    precondition (a conjunction of literals), its unconditional effects as the literals it
    makes true (`sets`: +(i + 1) adds fact i, -(i + 1) deletes it) and its conditional
    effects (condition, literal)."""

    action: str
    args: tuple[str, ...]
    precondition: Term
    sets: frozenset[Literal]
    conditional: tuple[tuple[Term, Literal], ...] = ()


@dataclass(frozen=True)
class GroundTask:
    """Facts (their names), the facts true at the start, the goal (a conjunction of
    literals) and the operators. `unsolvable` says the relaxed analysis found the goal
    unreachable; the task then has no operators."""

    facts: tuple[str, ...]
    initial: frozenset[int]
    goal: Term
    operators: tuple[Operator, ...]
    unsolvable: bool = False


def ground(problem: Problem, max_terms: int = MAX_TERMS, deadline: float | None = None) -> GroundTask:
    """`problem` ground to binary facts and operators (see the module's docstring); raises
    OutOfTime once `time.monotonic()` passes `deadline`."""
    return _Grounder(problem, max_terms, deadline).task()


class _Grounder:
    def __init__(self, problem: Problem, max_terms: int, deadline: float | None) -> None:
        _check_fragment(problem)
        self.problem, self.max_terms, self.deadline = problem, max_terms, deadline
        self.keys: list[tuple[str, tuple[str, ...]]] = []
        self.index: dict[tuple[str, tuple[str, ...]], int] = {}
        self.start: set[tuple[str, tuple[str, ...]]] = set()
        for atom, value in problem.explicit_initial_values.items():
            if not value.is_bool_constant():
                raise NotGroundable(f"initial value {value} is not a boolean constant")
            if value.bool_constant_value():
                self.start.add(_key(atom))
        self.domains: dict[Type, tuple[str, ...]] = {}
        self.effects: dict[tuple, list[tuple[list[Term], int, bool]]] = {}  # see `_instances`
        self.adds: set[str] = set()
        self.deletes: set[str] = set()
        for action in problem.actions:
            for effect in action.effects:
                name = effect.fluent.fluent().name
                (self.adds if effect.value.bool_constant_value() else self.deletes).add(name)

    def task(self) -> GroundTask:
        goal = self._terms(self._evaluate(_compile(_conjunction(self.problem.goals), {}), ()))
        if not goal:  # a goal false by facts that never change
            return GroundTask((), frozenset(), frozenset(), (), unsolvable=True)
        if len(goal) != 1:
            raise NotGroundable("the goal is not a conjunction")
        instances = [i for action in self.problem.actions for i in self._instances(action)]
        # A delete of a fact that no instance adds and that starts false changes nothing: the
        # universal "a moved thing leaves every place" is one delete per place.
        addable = {fact for _, _, _, effects in instances for group in effects for _, fact, value in group
                   if value} | {self.index[k] for k in self.start if k in self.index}
        blocks: dict[int, _Block] = {}
        operators = []
        for count, (name, binding, condition, effects) in enumerate(instances):
            if count % 256 == 0:
                self._in_time()
            ground = [blocks[id(g)] if id(g) in blocks else blocks.setdefault(id(g), _Block(g, addable))
                      for g in effects]
            for term in self._terms(condition):
                op = _operator(name, binding, term, ground, self.max_terms)
                if op is not None:
                    operators.append(op)
        self._in_time()
        return _pruned(self.keys, {self.index[k] for k in self.start if k in self.index},
                       goal[0], operators)

    def _in_time(self) -> None:
        if self.deadline is not None and time.monotonic() > self.deadline:
            raise OutOfTime("grounding ran past its deadline")

    def _instances(self, action: InstantaneousAction) -> Iterable[tuple[str, tuple[str, ...], Formula, list]]:
        """Each instance of `action` whose precondition is not false: its name, binding,
        precondition and ground effects, in groups (condition, fact, value) that are shared
        by the instances, of any action, that bind the parameters an effect reads alike."""
        slots = {p: i for i, p in enumerate(action.parameters)}
        precondition = self._static_first(_compile(_conjunction(action.preconditions), slots))
        effects: list[tuple] = []
        for effect in action.effects:
            variables = {v: len(slots) + i for i, v in enumerate(effect.forall)}
            every = {**slots, **variables}
            fluent, when = _compile(effect.fluent, every), _compile(effect.condition, every)
            reads = sorted(i for i in _slots(fluent) | _slots(when) if i < len(slots))
            effects.append((fluent, effect.value.bool_constant_value(), when,
                            tuple(self._domain(v.type) for v in effect.forall), reads))
        bindings = itertools.product(*(self._domain(p.type) for p in action.parameters))
        for count, binding in enumerate(bindings):
            if count % 256 == 0:
                self._in_time()
            condition = self._evaluate(precondition, binding)
            if condition is False:
                continue
            groups = []
            for fluent, value, effect_condition, domains, reads in effects:
                # The same effect, bound alike, in any action: the reduced problem has one
                # action per thing, and most effects do not name it.
                key = (fluent, value, effect_condition, domains, len(binding),
                       tuple([binding[i] for i in reads]))
                group = self.effects.get(key)
                if group is None:
                    group = self.effects[key] = self._effects(fluent, value, effect_condition, domains,
                                                              binding)
                groups.append(group)
            yield action.name, binding, condition, groups

    def _effects(self, fluent: tuple, value: bool, condition: tuple, domains: tuple,
                 binding: tuple[str, ...]) -> list[tuple[list[Term], int, bool]]:
        ground = []
        for values in itertools.product(*domains):
            full = binding + values
            when = self._terms(self._evaluate(condition, full))
            if when:
                ground.append((when, self._fact(_atom_key(fluent, full)), value))
        return ground

    def _static_first(self, node: tuple) -> tuple:
        """A conjunction with its equalities and the atoms of fluents no action writes first:
        most instances fail on them, and the evaluation stops at the first false part."""
        def cost(part: tuple) -> int:
            atom = part[1] if part[0] == _NOT else part
            if atom[0] == _EQ or (atom[0] == _ATOM and atom[1] not in self.adds | self.deletes):
                return 0
            return 1
        return (_AND, tuple(sorted(node[1], key=cost))) if node[0] == _AND else node

    def _domain(self, kind: Type) -> tuple[str, ...]:
        if kind not in self.domains:
            self.domains[kind] = tuple(o.name for o in self.problem.all_objects if is_a(o.type, kind))
        return self.domains[kind]

    def _fact(self, key: tuple[str, tuple[str, ...]]) -> int:
        found = self.index.get(key)
        if found is None:
            found = self.index[key] = len(self.keys)
            self.keys.append(key)
        return found

    def _constant(self, key: tuple[str, tuple[str, ...]]) -> bool | None:
        """The fact's value where no action can change it, else None."""
        fluent, start = key[0], key in self.start
        if fluent not in self.adds and (fluent not in self.deletes or not start):
            return start
        if fluent not in self.deletes and start:
            return True
        return None

    def _evaluate(self, node: tuple, binding: Sequence[str]) -> Formula:
        """The compiled `node` under `binding`, its constant parts folded."""
        kind = node[0]
        if kind == _ATOM:
            key = _atom_key(node, binding)
            known = self._constant(key)
            return known if known is not None else self._fact(key) + 1
        if kind == _CONST:
            return node[1]
        if kind == _EQ:
            return _argument(node[1], binding) == _argument(node[2], binding)
        if kind == _NOT:
            inner = self._evaluate(node[1], binding)
            return (not inner) if isinstance(inner, bool) else _negation(inner)
        disjunction, parts = kind == _OR, []
        for n in node[1]:
            part = self._evaluate(n, binding)
            if part is disjunction:  # True decides a disjunction, False a conjunction
                return disjunction
            if part is not (not disjunction):
                parts.append(part)
        return _folded(parts, disjunction)

    def _terms(self, formula: Formula) -> list[Term]:
        return _dnf(formula, self.max_terms)


def _check_fragment(problem: Problem) -> None:
    if problem.state_invariants or problem.quality_metrics:
        raise NotGroundable("state invariants or quality metrics")
    for fluent in problem.fluents:
        default = problem.fluents_defaults.get(fluent)
        if not fluent.type.is_bool_type() or default is None or default.bool_constant_value():
            raise NotGroundable(f"fluent {fluent.name} is not boolean with the default false")
    for action in problem.actions:
        if not isinstance(action, InstantaneousAction) or action.simulated_effect is not None:
            raise NotGroundable(f"action {action.name} is not an instantaneous action")
        for effect in action.effects:
            if not effect.is_assignment() or not effect.value.is_bool_constant():
                raise NotGroundable(f"effect {effect} does not assign a constant")


def _conjunction(expressions: Sequence[FNode]) -> FNode | None:
    return None if not expressions else expressions[0] if len(expressions) == 1 \
        else expressions[0].environment.expression_manager.And(*expressions)


def _compile(node: FNode | None, slots: dict) -> tuple:
    """`node` as nested tuples (`_CONST`, ...), its parameters and variables as slots."""
    if node is None or node.is_bool_constant():
        return (_CONST, True if node is None else node.bool_constant_value())
    if node.is_fluent_exp():
        return (_ATOM, node.fluent().name, tuple(_slot(a, slots) for a in node.args))
    if node.is_equals():
        return (_EQ, _slot(node.arg(0), slots), _slot(node.arg(1), slots))
    if node.is_not():
        return (_NOT, _compile(node.arg(0), slots))
    if node.is_and() or node.is_or():
        return (_OR if node.is_or() else _AND, tuple(_compile(a, slots) for a in node.args))
    if node.is_implies():
        return (_OR, ((_NOT, _compile(node.arg(0), slots)), _compile(node.arg(1), slots)))
    raise NotGroundable(f"expression {node} ({node.node_type.name}) is outside the fragment")


def _slot(node: FNode, slots: dict) -> str | int:
    if node.is_object_exp():
        return node.object().name
    if node.is_parameter_exp() and node.parameter() in slots:
        return slots[node.parameter()]
    if node.is_variable_exp() and node.variable() in slots:
        return slots[node.variable()]
    raise NotGroundable(f"argument {node} is neither an object nor a parameter")


def _slots(node: tuple) -> set[int]:
    """The binding's indices a compiled expression reads."""
    if node[0] == _ATOM:
        return {a for a in node[2] if isinstance(a, int)}
    if node[0] == _EQ:
        return {a for a in node[1:] if isinstance(a, int)}
    if node[0] == _NOT:
        return _slots(node[1])
    if node[0] in (_AND, _OR):
        return set().union(*(_slots(n) for n in node[1]))
    return set()


def _argument(slot: str | int, binding: Sequence[str]) -> str:
    return slot if isinstance(slot, str) else binding[slot]


def _atom_key(node: tuple, binding: Sequence[str]) -> tuple[str, tuple[str, ...]]:
    return node[1], tuple([a if a.__class__ is str else binding[a] for a in node[2]])


def _key(atom: FNode) -> tuple[str, tuple[str, ...]]:
    if not all(a.is_object_exp() for a in atom.args):
        raise NotGroundable(f"initial value of {atom}, which is not ground")
    return atom.fluent().name, tuple(a.object().name for a in atom.args)


def _negation(formula: Formula) -> Formula:
    if isinstance(formula, int):
        return -formula
    kind, parts = formula
    return ("|" if kind == "&" else "&", tuple(_negation(p) for p in parts))


def _folded(parts: list[Formula], disjunction: bool) -> Formula:
    """A conjunction or disjunction without its constants (True absorbs a disjunction,
    False a conjunction)."""
    left = []
    for part in parts:
        if isinstance(part, bool):
            if part == disjunction:
                return disjunction
            continue
        left.append(part)
    if not left:
        return not disjunction
    return left[0] if len(left) == 1 else ("|" if disjunction else "&", tuple(left))


def _dnf(formula: Formula, limit: int) -> list[Term]:
    """The disjuncts of `formula`, each a consistent conjunction of literals; raises
    NotGroundable past `limit` disjuncts."""
    if formula is True:
        return _ALWAYS
    if formula is False:
        return []
    if isinstance(formula, int):
        return [frozenset((formula,))]
    kind, parts = formula
    if kind == "|":
        terms = list(dict.fromkeys(t for p in parts for t in _dnf(p, limit)))
    else:
        terms = [frozenset()]
        for part in parts:
            disjuncts = _dnf(part, limit)  # once: a comprehension's inner loop is evaluated per term
            terms = list(dict.fromkeys(t | u for t in terms for u in disjuncts if _consistent(t, u)))
            if not terms:
                break
    if len(terms) > limit:
        raise NotGroundable(f"a condition with more than {limit} disjuncts")
    return terms


def _consistent(term: Term, other: Term) -> bool:
    return not any(-literal in term for literal in other)


class _Block:
    """One effect group of `_Grounder._instances`, less the deletes of facts never true:
    its unconditional adds and deletes as literals, and its conditional effects."""

    def __init__(self, effects: list[tuple[list[Term], int, bool]], addable: set[int]) -> None:
        self.adds = frozenset(fact + 1 for terms, fact, value in effects if terms is _ALWAYS and value)
        self.deletes = frozenset(-(fact + 1) for terms, fact, value in effects
                                 if terms is _ALWAYS and not value and fact in addable)
        self.added = frozenset(-literal for literal in self.adds)  # the deletes these adds beat
        self.conditional = [(terms, fact + 1 if value else -(fact + 1)) for terms, fact, value in effects
                            if terms is not _ALWAYS and (value or fact in addable)]


def _operator(action: str, binding: tuple[str, ...], precondition: Term, blocks: list[_Block],
              limit: int) -> Operator | None:
    """One operator for one disjunct of an instance's precondition: each effect's condition
    read under the precondition, a delete of a fact guarded by "no add of it fires" (the
    add wins), and the effects that change nothing dropped; None without effects. The
    unconditional effects are set operations; only conditional ones, and deletes of what
    a conditional effect adds, are taken one by one."""
    adds = frozenset().union(*(b.adds for b in blocks))
    beaten = frozenset().union(*(b.added for b in blocks))
    sets = adds | (frozenset().union(*(b.deletes for b in blocks)) - beaten)
    conditional: dict[Literal, list[Term]] = {}
    for block in blocks:
        for terms, literal in block.conditional:
            under = [t - precondition for t in terms if _consistent(precondition, t)]
            # An unconditional effect of the same covers it, as an unconditional add does a delete.
            if under and literal not in sets and not (literal < 0 and -literal in sets):
                conditional.setdefault(literal, []).extend(under)
    # An unconditional add wins over a delete (above); an effect that its precondition makes
    # a no-op goes; an unconditional delete of what a conditional effect adds becomes conditional.
    sets -= precondition
    guarded = [literal for literal in sets if literal < 0 and -literal in conditional]
    if guarded:
        sets -= set(guarded)
        for literal in guarded:
            conditional.setdefault(literal, []).append(_EMPTY)
    effects: list[tuple[Term, Literal]] = []
    for literal, terms in conditional.items():
        if literal in precondition:
            continue
        if literal < 0 and -literal in conditional:
            guard = _folded([_folded([-c for c in t], disjunction=True) for t in conditional[-literal]],
                            disjunction=False)
            guards = _dnf(guard, limit)
            terms = [t | g for t in terms for g in guards if _consistent(t, g)]
        for t in dict.fromkeys(terms) if len(terms) > 1 else terms:
            if literal not in t:  # an effect that sets what its condition says is none
                effects.append((t - {-literal} if -literal in t else t, literal))
    if not sets and not effects:
        return None
    return Operator(action, binding, precondition, sets, tuple(effects))


def _pruned(keys: list[tuple[str, tuple[str, ...]]], initial: set[int], goal: Term,
            operators: list[Operator]) -> GroundTask:
    """The task less what relaxed reachability excludes: operators whose precondition, and
    effects whose condition, can never hold; facts with one reachable value become
    constants; effects on facts that no precondition, condition or goal reads are dropped."""
    reached = _reachable({i + 1 if i in initial else -(i + 1) for i in range(len(keys))}, operators)
    names = tuple(_name(key) for key in keys)
    if not goal <= reached:
        return GroundTask(names, frozenset(initial), goal, (), unsolvable=True)

    # The literals of facts with one reachable value: always true.
    constant = frozenset(literal for literal in reached if -literal not in reached)
    kept = []
    for op in operators:
        if op.precondition <= reached:
            conditional = tuple((c - constant, literal) for c, literal in op.conditional
                                if c <= reached and literal not in constant)
            kept.append(Operator(op.action, op.args, op.precondition - constant, op.sets - constant,
                                 conditional))
    goal = goal - constant
    read: set[Literal] = set(goal)
    for op in kept:
        read.update(op.precondition)
        for c, _ in op.conditional:
            read.update(c)
    read |= {-literal for literal in read}  # either value of a fact read
    operators = []
    for op in kept:
        sets, conditional = op.sets & read, tuple((c, x) for c, x in op.conditional if x in read)
        if sets or conditional:
            operators.append(Operator(op.action, op.args, op.precondition, sets, conditional))
    return GroundTask(names, frozenset(initial), goal, tuple(operators))


def _reachable(reached: set[Literal], operators: list[Operator]) -> set[Literal]:
    """The literals reachable from `reached` with deletes read as effects that make a fact
    false but never make the other value unreachable (the relaxation): each operator's
    effects, grouped by condition, fire once all of the precondition's and the condition's
    literals are reached; a literal wakes the groups that wait for it."""
    waiting: dict[Literal, list[list[Any]]] = {}  # a literal -> the groups [missing, literals] it wakes
    ready: list[list[Any]] = []
    for op in operators:
        groups: dict[Term, Iterable[Literal]] = {_EMPTY: op.sets}
        for condition, literal in op.conditional:
            groups[condition] = {*groups.get(condition, ()), literal}
        for condition, literals in groups.items():
            missing = (op.precondition | condition) - reached
            group: list[Any] = [len(missing), literals]
            if missing:
                for c in missing:
                    waiting.setdefault(c, []).append(group)
            else:
                ready.append(group)
    queue: list[Literal] = []
    for _, literals in ready:
        for literal in literals:
            if literal not in reached:
                reached.add(literal)
                queue.append(literal)
    while queue:
        for group in waiting.pop(queue.pop(), ()):
            group[0] -= 1
            if group[0] == 0:
                for literal in group[1]:
                    if literal not in reached:
                        reached.add(literal)
                        queue.append(literal)
    return reached


def _name(key: tuple[str, tuple[str, ...]]) -> str:
    return f"{key[0]}({', '.join(key[1])})"
