"""The symbolic world of one recipe in one kitchen, read off the recipe's FOON subgraph.

This is the planner-independent half of compilation: which physical things exist (one
instance per physical container, so the salt shaker and the pepper shaker are two), what
each thing is (ingredient or product, container, tool, appliance), where everything starts,
which appliances are on and which containers closed, and what the finished dish is.
`domains.pddl.compile` turns it into a unified-planning problem.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

from domains.cooking.kitchen import APPLIANCE, CONTAINER, TOOL, Kitchen
from domains.foon.graph import goal_nodes
from domains.foon.model import ObjectNode, Subgraph
from domains.foon.places import resolve_places
from domains.foon.subgoals import (HEAT_SOURCE_WORDS, LID_CLOSED, PART_WORDS, POWER_OFF,
                                   POWER_ON, TABLE, ObjectRoles, derive_subgoals, initial_places,
                                   is_appliance_label, object_roles, product_components)

ITEM = "item"

# The physical states the skills produce, and FOON's many words for each.
CANONICAL_STATES: dict[str, str] = {}
for _canonical, _words in {
    "cut": "chopped sliced diced minced grated peeled halved cubed quartered cut shredded "
           "julienned crushed torn cored zested trimmed",
    "cooked": "cooked fried boiled baked toasted melted roasted grilled steamed scrambled "
              "simmered sauteed sautéed browned caramelized poached",
    "mixed": "mixed beaten whipped whisked blended stirred combined folded kneaded mashed",
}.items():
    for _word in _words.split():
        CANONICAL_STATES[_word] = _canonical
SKILL_STATES = {"cut": "cut", "heat": "cooked", "mix": "mixed"}

TOOL_SKILLS: dict[str, tuple[str, ...]] = {
    "knife": ("cut", "spread"), "cleaver": ("cut",), "grater": ("cut",), "peeler": ("cut",),
    "zester": ("cut",), "slicer": ("cut",), "scissors": ("cut",), "grinder": ("cut",),
    "spoon": ("scoop", "mix"), "ladle": ("scoop",), "scoop": ("scoop",),
    "whisk": ("mix",), "fork": ("mix",), "spatula": ("mix", "spread"), "masher": ("mix",),
    "mixer": ("mix",), "blender": ("mix",), "chopsticks": ("mix",), "tongs": ("mix",),
    "brush": ("spread",),
}
WORK_SURFACE_WORDS = ("board",)

Place = tuple[str, str]  # (relation, place name)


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

    def resolve(self, label: str) -> str | None:
        """The instance a label names, or None when the world has no such thing."""
        if label in self.kinds:
            return label
        return self.aliases.get(label)


AffordanceLookup = Callable[[str], frozenset[str] | None]


def build_world(subgraph: Subgraph, kitchen: Kitchen,
                affordances: AffordanceLookup | None = None,
                extra_items: Iterable[str] = (), extra_places: Iterable[str] = ()) -> World:
    """The world of `subgraph` in `kitchen`. `affordances(name)` gives an ingredient's
    affordances (None: unknown, unrestricted); `extra_items` are ingredients at hand that
    the recipe does not name (they start on the table and must end in the finished dish);
    `extra_places` are kitchen objects
    to include though the recipe does not use them (a proposal may)."""
    extra_places = set(extra_places)
    subgraph = resolve_places(subgraph, object_roles(subgraph).is_vessel)
    roles = object_roles(subgraph)
    first, last = _first_and_last_nodes(subgraph)
    subgoals = derive_subgoals(subgraph)
    instances = _container_instances(subgraph, roles, kitchen)
    products = _products(subgraph, roles)
    kinds = _kinds(subgraph, first, roles, kitchen, products)
    for item in extra_items:
        kinds.setdefault(item, ITEM)

    def place(label: str, owner: str) -> str:
        return instances.get((label, owner), instances.get((label, None), label))

    locations: dict[str, Place] = {}
    for label, (relation, where) in initial_places(subgraph, roles).items():
        if label not in products:
            kinds.setdefault(label, ITEM if roles.is_item(label) else CONTAINER)
            locations[place(label, label) if kinds[label] != ITEM else label] = (
                relation, place(where, label))
    kinds = _split_instances(kinds, instances)
    for label in _place_labels(subgraph):
        kinds.setdefault(place(label, label), _place_kind(label, kitchen))
    # The kitchen's tools (a cut needs a knife even where FOON names none) and whatever
    # else the caller may name; other kitchen objects stay out to keep the problem small.
    for obj in kitchen.objects:
        if obj.kind == TOOL or obj.name in extra_places:
            kinds.setdefault(obj.name, obj.kind)
    kinds.setdefault(TABLE, CONTAINER)
    heat_sources = frozenset(n for n in kinds if _is_heat_source(n, kitchen))
    _place_unplaced(locations, kinds, products, subgoals, heat_sources)

    goal_locations, goal_states = _goal(last, products, kinds, place,
                                        _merged_later(subgraph), _dish(subgraph))
    dish_place = _dish_place(subgraph, goal_locations, place)
    if dish_place is not None:
        goal_locations.update({item: dish_place for item in extra_items})
    for _, target in goal_locations.values():
        kinds.setdefault(target, CONTAINER)
    appliances = {n for n, k in kinds.items() if k == APPLIANCE}
    return World(
        name=subgraph.name,
        kinds=kinds,
        products={p: frozenset(c) for p, c in products.items()},
        locations=locations,
        states=frozenset((label, s) for label, node in first.items() if label not in products
                         for s in canonical_states(node)),
        powered=frozenset(a for a in appliances if not _powered_off(first.get(_label_of(a)))),
        closed=frozenset(place(label, label) for label, node in first.items()
                         if kinds.get(place(label, label)) == CONTAINER
                         and set(node.state_names()) & LID_CLOSED),
        heat_sources=heat_sources,
        work_surfaces=frozenset(n for n in kinds if _is_work_surface(n, kitchen))
        | _cut_places(subgraph, roles, subgoals, place),
        tools={n: frozenset(_tool_skills(n)) for n in kinds if _tool_skills(n)},
        affordances=_affordance_table(kinds, products, affordances),
        goal_locations=goal_locations,
        goal_states=goal_states,
        aliases={label: inst for (label, owner), inst in instances.items() if owner is None},
    )


def canonical_states(node: ObjectNode) -> set[str]:
    return {CANONICAL_STATES[s.name] for s in node.states
            if s.name in CANONICAL_STATES and not s.relative}


def _label_of(instance: str) -> str:
    return instance.split("#", 1)[0]


def _first_and_last_nodes(subgraph: Subgraph) -> tuple[dict[str, ObjectNode], dict[str, ObjectNode]]:
    first: dict[str, ObjectNode] = {}
    last: dict[str, ObjectNode] = {}
    for unit in subgraph.units:
        for node in (*unit.inputs, *unit.outputs):
            first.setdefault(node.label, node)
        for node in unit.outputs:
            last[node.label] = node
    return first, last


def _cut_places(subgraph: Subgraph, roles: ObjectRoles, subgoals, place) -> set[str]:
    """Where the recipe itself cuts counts as a work surface: FOON cuts on plates and in
    bowls too. The project's recipes cut on boards only, so this adds nothing there."""
    where = dict(initial_places(subgraph, roles))
    surfaces = set()
    for subgoal in subgoals:
        if "cut" in subgoal.actions:
            # What FOON never places lies on the table (see _place_unplaced): cut there.
            surfaces.add(place(where.get(subgoal.object, ("on", TABLE))[1], subgoal.object))
        if subgoal.relation in ("in", "on"):
            where[subgoal.object] = (subgoal.relation, subgoal.target)
    return surfaces


def _place_kind(label: str, kitchen: Kitchen) -> str:
    """What a label FOON names only as a place is: what the kitchen says it is (the stove
    things are put on is the kitchen's appliance), else a container; a tool is no place."""
    if label in kitchen and kitchen.get(label).kind != TOOL:
        return kitchen.get(label).kind
    return CONTAINER


def _place_labels(subgraph: Subgraph) -> set[str]:
    """Every label named as a place, `[x]`, anywhere in the subgraph."""
    return {state.relative for unit in subgraph.units for node in (*unit.inputs, *unit.outputs)
            for state in node.states if state.relative and state.name in ("in", "on")}


def _place_unplaced(locations: dict[str, Place], kinds: Mapping[str, str],
                    products: Mapping[str, set[str]], subgoals, heat_sources: frozenset[str]) -> None:
    """FOON leaves some places unsaid. A vessel the recipe heats in without ever placing
    it starts on a heat source (the first the recipe names); anything else unplaced starts
    on the table."""
    placed = {s.object for s in subgoals if s.relation in ("in", "on")}
    source = min(heat_sources, default=None)
    for subgoal in subgoals:
        vessel = subgoal.target
        if "heat" in subgoal.actions and vessel not in heat_sources and vessel not in locations \
                and vessel not in placed and source is not None:
            locations[vessel] = ("on", source)
    for name, kind in kinds.items():
        if name not in locations and name not in products and name != TABLE \
                and kind in (ITEM, CONTAINER):
            locations[name] = ("on", TABLE)


def _products(subgraph: Subgraph, roles: ObjectRoles) -> dict[str, set[str]]:
    """Things first seen as an output, with the items their unit made them of
    (`subgoals.product_components`, which the subgoals gather). An item an earlier
    product already took in is no component of a later one: FOON lists the mayonnaise
    among the salad's contents though it went into the dressing, and it stays behind
    where the dressing was made. A product whose every component went into earlier ones
    is made of those products (it never comes from nothing)."""
    components = product_components(subgraph, roles)
    products: dict[str, set[str]] = {}
    taken: dict[str, str] = {}  # component -> the earlier product it went into
    for unit in subgraph.units:
        made = [n.label for n in unit.outputs if n.label in components and n.label not in products]
        for label in made:
            products[label] = {c for c in components[label] if c not in taken} \
                or {taken[c] for c in components[label]} - {label} or set(components[label])
        for label in made:
            taken.update({c: label for c in products[label] if c not in taken})
    return products


def _kinds(subgraph: Subgraph, first: Mapping[str, ObjectNode], roles: ObjectRoles,
           kitchen: Kitchen, products: Mapping[str, set[str]]) -> dict[str, str]:
    switched = {node.label for unit in subgraph.units for node in (*unit.inputs, *unit.outputs)
                if _has_power_state(node)}
    kinds: dict[str, str] = {}
    for label, node in first.items():
        if label in kitchen:
            kinds[label] = kitchen.get(label).kind
        elif label in switched:
            kinds[label] = APPLIANCE
        elif label in products or roles.is_item(label):
            kinds[label] = ITEM
        elif roles.is_vessel(label) and not _holding_heat_source(label, roles):
            kinds[label] = CONTAINER
        elif is_appliance_label(label):
            kinds[label] = APPLIANCE
        elif _tool_skills(label):
            kinds[label] = TOOL
        else:
            kinds[label] = CONTAINER  # a surface FOON names only as a place
    return kinds


def _container_instances(subgraph: Subgraph, roles: ObjectRoles,
                         kitchen: Kitchen) -> dict[tuple[str, str | None], str]:
    """Give each physical package its own instance: a package label that first holds items
    which never share it (salt in one shaker, pepper in another) names several containers.
    Only pure packages split, labels nothing is ever put into, so a later mention of the
    label is never ambiguous. Keys are (label, item it first holds) -> "shaker#1", ...;
    (label, None) names the first instance."""
    starts = initial_places(subgraph, roles)
    filled = {s.relative for unit in subgraph.units for node in unit.outputs
              for s in node.states if s.relative and starts.get(node.label, (None, None))[1] != s.relative}
    groups: dict[str, list[set[str]]] = {}
    for item, (_, where) in starts.items():
        if not roles.is_item(item) or where in kitchen or where in filled:
            continue
        together = _first_contents(subgraph, where, item) | {item}
        parts = groups.setdefault(where, [])
        for part in [p for p in parts if p & together]:
            parts.remove(part)
            together |= part
        parts.append(together)
    instances: dict[tuple[str, str | None], str] = {}
    for label, parts in groups.items():
        if len(parts) < 2:
            continue
        for index, part in enumerate(sorted(parts, key=sorted), start=1):
            name = f"{label}#{index}"
            for item in part:
                instances[(label, item)] = name
            if index == 1:
                instances[(label, None)] = name
    return instances


def _first_contents(subgraph: Subgraph, container: str, item: str) -> set[str]:
    for unit in subgraph.units:
        for node in unit.inputs:
            if node.label == container and item in node.contents:
                return set(node.contents)
    return set()


def _split_instances(kinds: dict[str, str], instances: Mapping[tuple[str, str | None], str]) -> dict[str, str]:
    split = dict(kinds)
    for (label, _), name in instances.items():
        split.pop(label, None)
        split[name] = CONTAINER
    return split


def _merged_later(subgraph: Subgraph) -> set[str]:
    """Items whose last own node no longer says where the recipe leaves them: a unit
    after it shows them among the contents of another holder (the cilantro left in a
    bowl, then poured with the bowl's contents into the pot), or shows the place that node
    left them in holding other things and not them (the water drained from the pot), or
    a unit moves them and names them in no output (the salt stirred in, the pot now
    holding "saltwater"). Water boiled in a pot that a later unit lists among the pot's contents
    stays where its node left it."""
    last: dict[str, tuple[int, str | None]] = {}
    moved: set[str] = set()
    for index, unit in enumerate(subgraph.units):
        named = {label for node in unit.outputs for label in (node.label, *node.contents)}
        moved |= {node.label for node in unit.inputs if node.moves and node.label not in named}
        for node in unit.outputs:
            last[node.label] = (index, node.location[1] if node.location else None)
            moved.discard(node.label)
        for node in (*unit.inputs, *unit.outputs):
            if not node.contents:
                continue
            for label, (at, where) in last.items():
                if at < index and label != node.label and \
                        (label in node.contents) != (node.label == where):
                    moved.add(label)
    return moved


def _dish(subgraph: Subgraph) -> set[str]:
    """The finished dish's labels (`graph.goal_nodes`), which stay in the goal whatever
    else the recipe did with them."""
    return {node.label for node in goal_nodes(subgraph)}


def _dish_place(subgraph: Subgraph, goal_locations: Mapping[str, Place],
                place: Callable[[str, str], str]) -> Place | None:
    """Where the finished dish ends: the goal place of its last node that has one, else
    where that node says it lies."""
    nodes = goal_nodes(subgraph)
    for node in reversed(nodes):
        if node.label in goal_locations:
            return goal_locations[node.label]
    where = nodes[-1].location
    return (where[0], place(where[1], nodes[-1].label)) if where else None


def _goal(last: Mapping[str, ObjectNode], products: Mapping[str, set[str]],
          kinds: Mapping[str, str], place: Callable[[str, str], str],
          merged: set[str] = frozenset(), dish: set[str] = frozenset()
          ) -> tuple[dict[str, Place], frozenset[tuple[str, str]]]:
    """The finished dish: every item that did not go into a product, nor leave its last
    own node's place for good (`_merged_later`), where the recipe leaves it and in the
    states it leaves it in."""
    consumed = set().union(*products.values()) if products else set()
    consumed = (consumed | merged) - dish
    locations: dict[str, Place] = {}
    states: set[tuple[str, str]] = set()
    for label, node in last.items():
        if kinds.get(label) != ITEM or label in consumed:
            continue
        if node.location is not None:
            locations[label] = (node.location[0], place(node.location[1], label))
        if label not in products:  # a product's states are what making it gave it
            states |= {(label, s) for s in canonical_states(node)}
    return locations, frozenset(states)


def _holding_heat_source(label: str, roles: ObjectRoles) -> bool:
    """A heat source that holds what it heats and lies on nothing (water in a kettle) is
    an appliance, as bread in a toaster is; a Dutch oven on the stove is a pot, a grill
    spatula a utensil."""
    return label.endswith(HEAT_SOURCE_WORDS) and label not in roles.held


def _is_power(state) -> bool:
    """A power setting: not a place (`on [x]`) nor what a thing lies on (`on {dough}`)."""
    return not state.relative and not state.contents


def _has_power_state(node: ObjectNode) -> bool:
    return any(s.name in POWER_ON | POWER_OFF and _is_power(s) for s in node.states)


def _powered_off(node: ObjectNode | None) -> bool:
    return node is not None and any(s.name in POWER_OFF and _is_power(s) for s in node.states)


def _is_heat_source(name: str, kitchen: Kitchen) -> bool:
    label = _label_of(name)
    if label in kitchen:
        return kitchen.get(label).is_heat_source
    return any(word in label for word in HEAT_SOURCE_WORDS)


def _is_work_surface(name: str, kitchen: Kitchen) -> bool:
    label = _label_of(name)
    if label in kitchen:
        return kitchen.get(label).category == "board"
    return any(word in label for word in WORK_SURFACE_WORDS)


def _tool_skills(name: str) -> set[str]:
    """The skills a tool serves, by the words of its name; none for a part named after its
    machine (a blender lid, a mixer bowl)."""
    label = _label_of(name)
    if label.split()[-1] in PART_WORDS:
        return set()
    return {skill for word, skills in TOOL_SKILLS.items() if word in label.split() for skill in skills}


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
