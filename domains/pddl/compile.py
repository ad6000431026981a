"""Compile a recipe's world into a unified-planning problem, and subgoals into its actions.

One object per thing of the world (instance names sanitised for PDDL), the shared
vocabulary of `domains.pddl.schemas`, one action schema per skill and per compound skill
FOON uses, the initial kitchen state and the finished dish as the goal.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from unified_planning.model import InstantaneousAction, Object, Problem, ProblemKind
from unified_planning.model.types import Type
from unified_planning.plans import ActionInstance, SequentialPlan

from domains.cooking.kitchen import Kitchen
from domains.core import Subgoal
from domains.errors import CompileError
from domains.kinds import APPLIANCE, CONTAINER, ITEM, TOOL, is_cookware, is_tableware
from domains.motions import MOTION_SKILLS, unit_skills
from domains.pddl.compact import CompactProblem, compact_problem
from domains.pddl.environment import quiet_environment
from domains.pddl.schemas import (
    Facts,
    Vocabulary,
    action_name,
    make_action,
    make_vocabulary,
)
from domains.pddl.simulator import ExpandingSimulator
from domains.pddl.world import AffordanceLookup, World, build_world
from domains.recipe import Recipe
from domains.skills import SKILLS

# unified-planning's environment is set once, for every problem this process compiles.
quiet_environment()

# Every type name, so that no object takes one (the problem names only the types it uses).
TYPE_NAMES = frozenset({"thing", "body", "food", "vessel", "machine", "utensil", "relation",
                        "spatial", "power", "lid", "state"})
# Every skill alone, and every compound a FOON motion names.
SKILL_SETS: tuple[tuple[str, ...], ...] = tuple(sorted(
    {(skill,) for skill in SKILLS} | {tuple(sorted(s)) for s in MOTION_SKILLS.values()}))


@dataclass(frozen=True)
class Grounding:
    """A subgoal as an action instance, or the reason it cannot be one."""

    action: ActionInstance | None
    error: str | None = None


class RecipeProblem(Problem):
    """A problem complete once compiled, whose kind is worked out once. unified-planning
    recomputes `Problem.kind` on every read, walking every action (tens of ms here), and
    reads it several times for each simulator or validator it makes."""

    _kind: ProblemKind | None = None

    @property
    def kind(self) -> ProblemKind:
        if self._kind is None:
            self._kind = super().kind
        return self._kind


@dataclass
class CompiledProblem:
    """A recipe's planning problem with the maps between its names and the problem's."""

    world: World
    problem: RecipeProblem
    vocabulary: Vocabulary
    objects: dict[str, Object]                       # instance name -> object
    actions: dict[tuple[str, ...], InstantaneousAction]
    names: dict[str, str] = field(default_factory=dict)  # object name -> instance name
    _simulator: ExpandingSimulator | None = field(default=None, init=False, repr=False, compare=False)
    # made on first use; a one-tuple, as the compact form itself may be None
    _compact: tuple[CompactProblem | None, ...] = field(default=(), init=False, repr=False, compare=False)
    _groundings: dict[Subgoal, Grounding] = field(default_factory=dict, init=False, repr=False, compare=False)

    def simulator(self) -> ExpandingSimulator:
        """unified-planning's sequential simulator of this problem, made once and shared:
        it grounds an action (milliseconds) the first time it meets it and keeps it, with
        its universal effects expanded, so every validation and repair of the problem
        grounds and expands each action once."""
        if self._simulator is None:
            self._simulator = ExpandingSimulator(self.problem)
        return self._simulator

    def compact(self) -> CompactProblem | None:
        """The problem's facts as bits and its actions as masks (domains/pddl/compact.py),
        made once, on the shared simulator's groundings; None for a problem outside that form."""
        if not self._compact:
            self._compact = (compact_problem(self.problem, self.simulator()),)
        return self._compact[0]

    def ground(self, subgoal: Subgoal) -> Grounding:
        """The subgoal's action instance, made once per problem (validation, repair and
        beams ask for the same subgoals again), or why it has none."""
        grounding = self._groundings.get(subgoal)
        if grounding is None:
            grounding = self._groundings[subgoal] = self._ground(subgoal)
        return grounding

    def _ground(self, subgoal: Subgoal) -> Grounding:
        action = self.actions.get(subgoal.actions)
        if action is None:
            return Grounding(None, f"no skill combines {'+'.join(subgoal.actions)}")
        names = {n: self.world.resolve(n) for n in (subgoal.object, subgoal.target)}
        missing = [n for n, instance in names.items() if instance is None]
        if missing:
            return Grounding(None, f"object {missing[0]!r} is not in the problem")
        instances = {n: str(instance) for n, instance in names.items()}
        relation = self.vocabulary.relations.get(_relation_key(subgoal))
        # an action takes relations of one sort only: a lid's open or closed, not "in"
        if relation is None or not is_a(relation.type, action.parameters[2].type):
            return Grounding(None, f"relation {subgoal.relation!r} does not fit "
                                   f"{'+'.join(subgoal.actions)}")
        x = self.objects[instances[subgoal.object]]
        t = self.objects[instances[subgoal.target]]
        for name, obj, parameter in zip((subgoal.object, subgoal.target), (x, t),
                                        action.parameters[:2], strict=True):
            if not is_a(obj.type, parameter.type):
                return Grounding(None, f"{'+'.join(subgoal.actions)} cannot take {name!r}, "
                                       f"a {self.world.kinds[instances[name]]}")
        return Grounding(ActionInstance(action, (x, t, relation)))

    def plan(self, subgoals: Sequence[Subgoal]) -> SequentialPlan:
        """The plan of grounded subgoals; raises CompileError for one that cannot ground."""
        instances = []
        for index, subgoal in enumerate(subgoals):
            grounding = self.ground(subgoal)
            if grounding.action is None:
                raise CompileError(f"step {index} {subgoal}: {grounding.error}")
            instances.append(grounding.action)
        return SequentialPlan(instances)

    def subgoal_of(self, instance: ActionInstance) -> Subgoal:
        """The subgoal an action instance of this problem stands for."""
        skills = next(s for s, a in self.actions.items() if a.name == instance.action.name)
        x, t, r = (p.object() for p in instance.actual_parameters)
        relation = r.name.removeprefix("rel_").removeprefix("power_")
        return Subgoal(skills, self.names[x.name], relation, self.names[t.name])


def is_a(kind: Type | None, wanted: Type) -> bool:
    """Whether the type `kind` is `wanted` or below it."""
    while kind is not None and kind != wanted:
        kind = kind.father
    return kind is not None


def _relation_key(subgoal: Subgoal) -> str:
    if "switch" in subgoal.actions:
        return f"power_{subgoal.relation}"
    return subgoal.relation


def pddl_name(name: str) -> str:
    """A PDDL-safe name: lower case letters, digits and underscores, starting with a letter."""
    clean = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")
    return clean if clean[:1].isalpha() else f"o_{clean}"


def compile_recipe(recipe: Recipe, kitchen: Kitchen, affordances: AffordanceLookup | None = None,
                   extra_items: Iterable[str] = (), extra_places: Iterable[str] = (),
                   granted_when: Mapping[str, frozenset[tuple[str, str]]] | None = None) -> CompiledProblem:
    """The planning problem of `recipe` in `kitchen` (`build_world` says what the rest
    are). Raises UnsupportedMotionError for a motion no skill covers, CompileError when
    the recipe leaves nothing to achieve."""
    if not recipe.subgraph.units:
        raise CompileError(f"recipe {recipe.name!r} has no steps left")
    for index, unit in enumerate(recipe.subgraph.units):
        unit_skills(unit, f"{recipe.name}, unit {index + 1}")
    world = build_world(recipe.reading, kitchen, affordances, extra_items, extra_places, granted_when)
    return compile_world(world)


def compile_world(world: World) -> CompiledProblem:
    v = make_vocabulary()
    problem = RecipeProblem(pddl_name(world.name) or "recipe")
    for fluent in (v.at, v.lies, v.placed, v.sealed, v.on_work_surface, v.exists, v.has,
                   v.powered, v.closed, v.item, v.product, v.heat_source, v.work_surface,
                   v.cookware, v.tableware,
                   *v.equipped.values(), *v.affords.values()):
        problem.add_fluent(fluent, default_initial_value=False)
    problem.add_objects([*v.relations.values(), *v.states.values()])
    reserved = {f.name for f in problem.fluents} | {action_name(s) for s in SKILL_SETS}
    objects, names = _objects(world, v, reserved | {t.name for t in problem.user_types} | TYPE_NAMES)
    problem.add_objects(objects.values())
    facts = _facts(world, objects)
    actions = {skills: make_action(skills, v, facts) for skills in SKILL_SETS}
    problem.add_actions(actions.values())
    _initial_state(problem, world, v, objects)
    _goals(problem, world, v, objects)
    return CompiledProblem(world, problem, v, objects, actions, names)


def _facts(world: World, objects: dict[str, Object]) -> Facts:
    products = {objects[p]: tuple(objects[c] for c in sorted(cs) if c in objects)
                for p, cs in sorted(world.products.items())}
    granted = tuple((objects[x], affordance, state) for x, pairs in sorted(world.granted_when.items())
                    for affordance, state in sorted(pairs))
    machines = tuple(objects[name] for name, kind in sorted(world.kinds.items()) if kind == APPLIANCE)
    return Facts(products, tuple(objects[name] for name in sorted(world.heat_sources)), granted, machines)


def _objects(world: World, v: Vocabulary, reserved: set[str]) -> tuple[dict[str, Object], dict[str, str]]:
    """One object per thing, named apart from every fluent, action, type and constant."""
    objects: dict[str, Object] = {}
    names: dict[str, str] = {}
    for name in sorted(world.kinds):
        base = pddl_name(name)
        unique = base
        suffix = 2
        while unique in names or unique in reserved or unique.startswith(("rel_", "state_")):
            unique, suffix = f"{base}_{suffix}", suffix + 1
        objects[name] = Object(unique, _type_of(world.kinds[name], v))
        names[unique] = name
    return objects, names


def _type_of(kind: str, v: Vocabulary):
    return {ITEM: v.food, CONTAINER: v.vessel, APPLIANCE: v.machine, TOOL: v.utensil}[kind]


def _initial_state(problem: Problem, world: World, v: Vocabulary, objects: dict[str, Object]) -> None:
    for name, kind in world.kinds.items():
        obj = objects[name]
        if name not in world.products:
            problem.set_initial_value(v.exists(obj), True)
        if kind == ITEM:
            problem.set_initial_value(v.item(obj), True)
            allowed = world.affordances.get(name)
            for affordance, fluent in v.affords.items():
                if allowed is None or affordance in allowed:
                    problem.set_initial_value(fluent(obj), True)
    for name, (relation, place) in world.locations.items():
        obj, where = objects[name], objects[place]
        problem.set_initial_value(v.at(obj, where), True)
        problem.set_initial_value(v.lies(obj, v.relations[relation]), True)
        problem.set_initial_value(v.placed(obj), True)
        problem.set_initial_value(v.sealed(obj), place in world.closed)
        problem.set_initial_value(v.on_work_surface(obj), place in world.work_surfaces)
    for name, state in world.states:
        if name in objects:
            problem.set_initial_value(v.has(objects[name], v.states[state]), True)
    for product in world.products:
        problem.set_initial_value(v.product(objects[product]), True)
    for flag, names in ((v.powered, world.powered), (v.closed, world.closed),
                        (v.heat_source, world.heat_sources), (v.work_surface, world.work_surfaces),
                        (v.cookware, _vessels(world, is_cookware)),
                        (v.tableware, _vessels(world, is_tableware))):
        for name in names:
            problem.set_initial_value(flag(objects[name]), True)
    for skills in world.tools.values():
        for skill in skills:
            if skill in v.equipped:
                problem.set_initial_value(v.equipped[skill](), True)


def _vessels(world: World, named: Callable[[str], bool]) -> set[str]:
    return {name for name, kind in world.kinds.items() if kind == CONTAINER and named(name)}


def _goals(problem: Problem, world: World, v: Vocabulary, objects: dict[str, Object]) -> None:
    if not world.goal_locations and not world.goal_states:
        raise CompileError(f"recipe {world.name!r} leaves nothing to achieve")
    for name, (relation, place) in sorted(world.goal_locations.items()):
        problem.add_goal(v.at(objects[name], objects[place]))
        problem.add_goal(v.lies(objects[name], v.relations[relation]))
        problem.add_goal(v.exists(objects[name]))
    for name, state in sorted(world.goal_states):
        problem.add_goal(v.has(objects[name], v.states[state]))
