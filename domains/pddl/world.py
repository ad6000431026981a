"""The symbolic world of one recipe in one kitchen, read off the recipe's reading.

This is the planner-independent half of compilation: which physical things exist (one
instance per physical container, `domains.pddl.instances`), what each thing is
(`domains.kinds`), where everything starts, which appliances are on and which containers
closed, and what the finished dish is (`domains.pddl.goal`). It is built from the recipe
graph and the kitchen alone, never from the gold subgoal sequence, so that "the gold plan
validates" is a check, not a consequence. `domains.pddl.compile` turns it into a
unified-planning problem.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

from domains.cooking.kitchen import Kitchen
from domains.foon.model import FunctionalUnit, ObjectNode
from domains.foon.reading import Place, Reading
from domains.foon.rules import unit_subgoals
from domains.kinds import (
    APPLIANCE,
    CONTAINER,
    ITEM,
    LID_CLOSED,
    TABLE,
    TOOL,
    is_heat_source,
    is_work_surface,
    label_of,
    says_off,
    tool_skills,
)
from domains.motions import unit_skills
from domains.pddl.goal import (
    canonical_states,
    dish_labels,
    dish_place,
    goal,
    merged_later,
)
from domains.pddl.instances import container_instances, split_instances
from domains.skills import MOVING_SKILLS


@dataclass(frozen=True)
class World:
    """Everything the compiler needs, as plain data. Names are instance names."""

    name: str
    kinds: Mapping[str, str]                    # thing -> item | container | tool | appliance
    products: Mapping[str, frozenset[str]]      # product -> its components
    locations: Mapping[str, Place]              # where each thing starts
    states: frozenset[tuple[str, str]]          # (thing, canonical state) true at the start
    powered: frozenset[str]                     # appliances switched on at the start
    closed: frozenset[str]                      # containers closed at the start
    heat_sources: frozenset[str]
    work_surfaces: frozenset[str]
    tools: Mapping[str, frozenset[str]]         # tool -> skills it serves
    affordances: Mapping[str, frozenset[str]]   # item -> affordances (absent: unrestricted)
    goal_locations: Mapping[str, Place]
    goal_states: frozenset[tuple[str, str]]
    aliases: Mapping[str, str] = field(default_factory=dict)  # label -> first instance
    # item -> (affordance, state): what its recipe grants it once in that state (a lemon sliced
    # is sprinkled); `hybridplan.pipeline` reads them off a recipe file's own steps
    granted_when: Mapping[str, frozenset[tuple[str, str]]] = field(default_factory=dict)

    def resolve(self, label: str) -> str | None:
        """The instance a label names, or None when the world has no such thing."""
        if label in self.kinds:
            return label
        return self.aliases.get(label)


AffordanceLookup = Callable[[str], frozenset[str] | None]


def build_world(reading: Reading, kitchen: Kitchen,
                affordances: AffordanceLookup | None = None,
                extra_items: Iterable[str] = (), extra_places: Iterable[str] = (),
                granted_when: Mapping[str, frozenset[tuple[str, str]]] | None = None) -> World:
    """The world of a recipe's `reading` in `kitchen`. `affordances(name)` gives an
    ingredient's affordances (None: unknown, unrestricted), `granted_when` those it has in a
    state only (World.granted_when); `extra_items` are ingredients
    at hand that the recipe does not name (they start on the table and must end in the
    finished dish); `extra_places` are kitchen objects to include though the recipe does
    not use them (a proposal may)."""
    extra_places = set(extra_places)
    subgraph, recipe_kinds = reading.subgraph, reading.kinds
    instances = container_instances(reading, kitchen)
    products = _products(reading)
    kinds = {label: recipe_kinds.world_kind(label, kitchen, products) for label in reading.first_nodes}
    for item in extra_items:
        kinds.setdefault(item, ITEM)

    def place(label: str, owner: str) -> str:
        return instances.get((label, owner), instances.get((label, None), label))

    locations: dict[str, Place] = {}
    for label, (relation, where) in reading.initial_places.items():
        if label not in products:
            kinds.setdefault(label, ITEM if recipe_kinds.is_item(label) else CONTAINER)
            locations[place(label, label) if kinds[label] != ITEM else label] = (
                relation, place(where, label))
    kinds = split_instances(kinds, instances)
    places = _place_labels(reading)
    for label in places:
        kinds.setdefault(place(label, label), _place_kind(label, kitchen))
    # The kitchen's tools (a cut needs a knife even where FOON names none) and whatever
    # else the caller may name; other kitchen objects stay out to keep the problem small.
    for obj in kitchen.objects:
        if obj.kind == TOOL or obj.name in extra_places:
            kinds.setdefault(obj.name, obj.kind)
    kinds.setdefault(TABLE, CONTAINER)
    heat_sources = frozenset(n for n in kinds if is_heat_source(n, kitchen))
    _place_unplaced(locations, kinds, products)

    goal_locations, goal_states = goal(reading.last_nodes, products, kinds, place,
                                       merged_later(subgraph), dish_labels(subgraph))
    ends = dish_place(subgraph, goal_locations, place)
    if ends is not None:
        goal_locations.update({item: ends for item in extra_items})
    for _, target in goal_locations.values():
        kinds.setdefault(target, CONTAINER)
    first = reading.first_nodes
    appliances = {n for n, k in kinds.items() if k == APPLIANCE}
    named = set(first) | places
    return World(
        name=subgraph.name,
        kinds=kinds,
        products={p: frozenset(c) for p, c in products.items()},
        locations=locations,
        states=frozenset((label, s) for label, node in first.items() if label not in products
                         for s in canonical_states(node)),
        powered=frozenset(a for a in appliances if _starts_on(label_of(a), first, named)),
        closed=frozenset(place(label, label) for label, node in first.items()
                         if kinds.get(place(label, label)) == CONTAINER
                         and set(node.state_names()) & LID_CLOSED),
        heat_sources=heat_sources,
        work_surfaces=frozenset(n for n in kinds if is_work_surface(n, kitchen))
        | {place(where, label) for label, where in _cut_places(reading)},
        tools={n: tool_skills(n) for n in kinds if tool_skills(n)},
        affordances=_affordance_table(kinds, products, affordances),
        granted_when={x: pairs for x, pairs in (granted_when or {}).items()
                      if kinds.get(x) == ITEM and x not in products},
        goal_locations=goal_locations,
        goal_states=goal_states,
        aliases={label: inst for (label, owner), inst in instances.items() if owner is None},
    )


def _products(reading: Reading) -> dict[str, set[str]]:
    """Things first seen as an output, with the items their unit made them of (the
    reading's components). An item an earlier product already took in is no component of
    a later one: FOON lists the mayonnaise among the salad's contents though it went into
    the dressing, and it stays behind where the dressing was made. A product whose every
    component went into earlier ones is made of those products (it never comes from
    nothing)."""
    components = reading.components
    products: dict[str, set[str]] = {}
    taken: dict[str, str] = {}  # component -> the earlier product it went into
    for unit in reading.subgraph.units:
        made = [n.label for n in unit.outputs if n.label in components and n.label not in products]
        for label in made:
            products[label] = {c for c in components[label] if c not in taken} \
                or {taken[c] for c in components[label]} - {label} or set(components[label])
        for label in made:
            taken.update({c: label for c in products[label] if c not in taken})
    return products


def _cut_places(reading: Reading) -> list[tuple[str, str]]:
    """Where the recipe itself cuts counts as a work surface: FOON cuts on plates and in
    bowls too. The units are read by their own rules (what each acts on and where it
    leaves it), and a thing is cut where it lies: a thing ground or grated out of its
    holder (a cut that also moves it) where it lay; a thing the recipe has placed, where
    the unit leaves it (a cook puts it there first); a thing never placed, on the table.
    The project's recipes cut on boards only, so this adds nothing there."""
    where = dict(reading.initial_places)
    cuts = []
    for unit, skills in _unit_skills(reading):
        for subgoal in unit_subgoals(unit, skills, reading.kinds, where):
            if "cut" in subgoal.actions:
                lay = where.get(subgoal.object)
                moves = bool(MOVING_SKILLS & set(subgoal.actions))
                at = (lay or ("on", TABLE))[1] if moves or lay is None else subgoal.target
                cuts.append((subgoal.object, at))
            if subgoal.relation in ("in", "on"):
                where[subgoal.object] = (subgoal.relation, subgoal.target)
    return cuts


def _unit_skills(reading: Reading) -> list[tuple[FunctionalUnit, tuple[str, ...]]]:
    """Each unit with its motion's skills; UnsupportedMotionError names the recipe and unit."""
    return [(unit, unit_skills(unit, f"{reading.name}, unit {index + 1}"))
            for index, unit in enumerate(reading.subgraph.units)]


def _place_kind(label: str, kitchen: Kitchen) -> str:
    """What a label FOON names only as a place is: what the kitchen says it is (the stove
    things are put on is the kitchen's appliance), else a container; a tool is no place."""
    if label in kitchen and kitchen.get(label).kind != TOOL:
        return kitchen.get(label).kind
    return CONTAINER


def _starts_on(appliance: str, first: Mapping[str, ObjectNode], named: set[str]) -> bool:
    """An appliance starts on unless its first node says off. FOON heats on a stove it names
    only as a place and never switches on, so such a stove is on. One the recipe never names
    (a kitchen object only a proposal brings in) is off, as a kitchen's idle toaster is: a
    plan that switches it off has changed nothing a cook would see."""
    if appliance in first:
        return not says_off(first[appliance])
    return appliance in named


def _place_labels(reading: Reading) -> set[str]:
    """Every label named as a place, `[x]`, anywhere in the subgraph."""
    return {state.relative for unit in reading.subgraph.units
            for node in (*unit.inputs, *unit.outputs)
            for state in node.states if state.relative and state.name in ("in", "on")}


def _place_unplaced(locations: dict[str, Place], kinds: Mapping[str, str],
                    products: Mapping[str, set[str]]) -> None:
    """FOON leaves some places unsaid: what it never places starts on the table (a vessel
    it heats in too: the cook puts it on the heat source first, an implicit step of the
    gold sequence)."""
    for name, kind in kinds.items():
        if name not in locations and name not in products and name != TABLE \
                and kind in (ITEM, CONTAINER):
            locations[name] = ("on", TABLE)


def _affordance_table(kinds: Mapping[str, str], products: Mapping[str, set[str]],
                      lookup: AffordanceLookup | None) -> dict[str, frozenset[str]]:
    if lookup is None:
        return {}
    table = {}
    for name, kind in kinds.items():
        if kind == ITEM and name not in products:
            found = lookup(name)
            if found is not None:
                table[name] = found
    return table
