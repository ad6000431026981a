"""From a recipe's functional units to its ordered subgoal sequence.

Each functional unit becomes one subgoal per object it acts on: (the skills of its motion,
the object, the relation and the place the object ends in). FOON annotates what a person
does, so these rules also normalise what a robot must do differently (see
`unit_subgoals`). Which object a unit acts on is decided in this order:

1. a switch turns an appliance on or off: the appliance whose power state changes; a
   switch FOON puts on a pan works the heat source under it;
2. an open or close acts on the container whose lid state changes (a setting the output
   no longer names has become the other one);
3. a unit that makes something new (an output label no input has, say "batter") acts on
   that product;
4. otherwise on the ingredients it moves (FOON's flag 1), each to its output place;
5. otherwise on the ingredients whose states change where they lie;
6. otherwise on moving ingredients that an output holds, each into that holder;
7. otherwise a container it tips out acts on what the container holds;
8. otherwise a unit whose one change is an appliance's power is a switch;
9. otherwise heating or stirring a vessel acts on what lies in it;
10. otherwise on the vessel it moves: placed where the unit leaves it; a package that is
    cut is opened; a vessel under a skill for food (foil cut, a tray greased) is only
    placed, where the unit moves it.

The sequence then gets the steps a cook takes without annotating them (`_implicit_steps`):
an ingredient is first moved where a unit finds it, a closed container opened before
anything is poured out of it, a vessel put on a heat source and the source switched on
before heating; a switch to the setting an appliance already has is no step.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import partial

from domains.core import Subgoal
from domains.foon.model import FunctionalUnit, ObjectNode, Subgraph
from domains.foon.places import resolve_places
from domains.skills import skills_for

# States that say whether an appliance is switched on; "on" with no [x] is power, not place.
POWER_ON = frozenset({"on", "preheated", "turned on", "lit"})
POWER_OFF = frozenset({"off", "off (ready)", "turned off"})
LID_OPEN = frozenset({"open", "opened", "uncovered", "unwrapped", "unsealed"})
LID_CLOSED = frozenset({"closed", "covered", "wrapped", "sealed"})
HEAT_SOURCE_WORDS = ("stove", "oven", "microwave", "toaster", "grill", "griddle", "burner",
                     "cooker", "fryer", "waffle", "stovetop", "hot plate", "kettle", "broiler")
APPLIANCE_WORDS = (*HEAT_SOURCE_WORDS, "blender", "mixer", "processor")
TOOL_WORDS = frozenset("knife cleaver grater peeler zester slicer scissors grinder spoon ladle "
                       "scoop whisk fork spatula masher chopsticks tongs brush".split())
TABLE = "table"  # where something lies that FOON never places
MOVING_SKILLS = frozenset({"pick-and-place", "pour", "scoop", "sprinkle", "spread"})


# Words that make a label a vessel even when it lies somewhere (a pan on the stove);
# anything else that is held is food, even when it holds food (bread with mayonnaise).
VESSEL_WORDS = frozenset(
    "bowl pan pot tray plate cup jar board dish skillet glass mug bottle can bag box carton "
    "container packet package shaker sheet wok saucepan colander strainer jug pitcher ramekin "
    "mold mould tin basket lid foil paper wrap spoon ladle cooker blender processor oven stove "
    "microwave toaster grill griddle sink tub kettle measuring hand surface table counter "
    "rack steamer sieve casserole platter tumbler cutter mat bin squeezer juicer".split())


@dataclass(frozen=True)
class ObjectRoles:
    """How each label of one subgraph behaves: what holds things, what is held."""

    containers: frozenset[str]
    held: frozenset[str]

    def is_vessel(self, label: str) -> bool:
        return label in self.containers and not self.is_item(label)

    def is_equipment(self, label: str) -> bool:
        """A vessel or a surface (a pan, a sheet of foil): something that holds things or
        lies somewhere and is neither food nor a tool."""
        return (label in self.containers or label in self.held) and not self.is_item(label) \
            and not is_tool_label(label)

    def is_item(self, label: str) -> bool:
        """An ingredient or product: something that lies in or on a place at some point
        and is not named as a vessel or a tool (a grater set over a bowl is still a
        tool)."""
        return label in self.held and not VESSEL_WORDS & set(label.split()) \
            and not is_tool_label(label)


def object_roles(subgraph: Subgraph) -> ObjectRoles:
    containers: set[str] = set()
    held: set[str] = set()
    for node in _all_nodes(subgraph):
        contents = node.contents
        if contents:
            containers.add(node.label)
            held.update(contents)
        if node.location is not None:
            held.add(node.label)
    # A container that sits on something (pan on stove) is still a container.
    return ObjectRoles(frozenset(containers), frozenset(held))


# Last words that make a label a part of the appliance it is named after (a blender lid, a
# food processor bowl): a lid or a vessel, never the machine itself.
PART_WORDS = frozenset("lid cover cup bowl jar pan pot rack tray plate door blade basket dish "
                       "sheet".split())


def is_appliance_label(label: str) -> bool:
    """An appliance's name: ends with an appliance word ("hot plate", "toaster oven"), or
    holds one that no part word follows ("blender lid" is a lid, "waffle iron" a machine)."""
    if any(label == word or label.endswith(" " + word) for word in APPLIANCE_WORDS):
        return True
    return any(_holds_word(label, word) for word in APPLIANCE_WORDS) and label.split()[-1] not in PART_WORDS


def _holds_word(label: str, word: str) -> bool:
    """`word` is whole words of `label` ("grill" is in "grill pan", not "grilled shrimp")."""
    return f" {word} " in f" {label} "


def is_tool_label(label: str) -> bool:
    """A utensil the robot holds while it works and never sets down as a step: a grater
    placed over a bowl, a spoon dipped in oil."""
    return bool(TOOL_WORDS & set(label.split())) and not is_appliance_label(label)


def _all_nodes(subgraph: Subgraph):
    for unit in subgraph.units:
        yield from unit.inputs
        yield from unit.outputs


def derive_subgoals(subgraph: Subgraph) -> list[Subgoal]:
    """The recipe's gold subgoal sequence: each unit's subgoals, with the implicit steps
    a cook takes unannotated before them (see the module's docstring), so that the
    sequence reaches every state the subgraph shows. The project's own recipes need no
    implicit step. Raises UnsupportedMotionError for a motion that no skill covers,
    naming the recipe."""
    return [subgoal for subgoal, _ in derive_annotated_subgoals(subgraph)]


def derive_annotated_subgoals(subgraph: Subgraph) -> list[tuple[Subgoal, bool]]:
    """Like `derive_subgoals`, each subgoal paired with whether it is implicit: a step
    FOON leaves unsaid that the robot must still take (see `_implicit_steps`)."""
    subgraph = resolve_places(subgraph, object_roles(subgraph).is_vessel)
    roles = object_roles(subgraph)
    scene = initial_scene(subgraph, roles)
    subgoals: list[tuple[Subgoal, bool]] = []

    def add(subgoal: Subgoal, implicit: bool) -> None:
        subgoals.append((subgoal, implicit))
        scene.apply(subgoal)

    for index, unit in enumerate(subgraph.units):
        skills = skills_for(unit.motion, f"{subgraph.name}, unit {index + 1}")
        for subgoal in _misplaced_inputs(unit, roles, scene):
            add(subgoal, True)
        for subgoal in unit_subgoals(unit, skills, roles, scene.where):
            if scene.already(subgoal):
                continue
            for implicit in _implicit_steps(subgoal, unit, roles, scene):
                add(implicit, True)
            add(subgoal, False)
    return subgoals


@dataclass
class Scene:
    """The kitchen as the subgoals so far leave it, as much of it as the derivation needs
    to add what FOON leaves unsaid: where things lie, which appliances are on, which
    containers are closed. It mirrors how the planning world reads the subgraph."""

    where: dict[str, tuple[str, str]]
    appliances: frozenset[str]
    heat_sources: frozenset[str]
    powered: set[str]
    closed: set[str]
    components: Mapping[str, frozenset[str]]  # each product with what it is made of
    made: set[str] = field(default_factory=set)

    def apply(self, subgoal: Subgoal) -> None:
        if subgoal.object in self.components:
            self.made.add(subgoal.object)
        if "switch" in subgoal.actions:
            (self.powered.add if subgoal.relation == "on" else self.powered.discard)(subgoal.object)
        elif "open" in subgoal.actions:
            (self.closed.add if subgoal.relation == "closed" else self.closed.discard)(subgoal.object)
        elif subgoal.relation in ("in", "on"):
            self.where[subgoal.object] = (subgoal.relation, subgoal.target)

    def already(self, subgoal: Subgoal) -> bool:
        """A switch to the setting the appliance already has (FOON turns the stove on again
        for the second pan): no step."""
        return "switch" in subgoal.actions and subgoal.object in self.appliances \
            and (subgoal.object in self.powered) == (subgoal.relation == "on")


def initial_scene(subgraph: Subgraph, roles: ObjectRoles) -> Scene:
    """Things where `initial_places` puts them; an appliance is on unless its first node
    says off, a container closed where its first node says so."""
    first: dict[str, ObjectNode] = {}
    for node in _all_nodes(subgraph):
        first.setdefault(node.label, node)
    switched = {node.label for node in _all_nodes(subgraph) if _settings(node) & (POWER_ON | POWER_OFF)}
    appliances = frozenset(label for label in first if label in switched
                           or (is_appliance_label(label) and not roles.is_item(label)))
    powered = {label for label in appliances if not _settings(first[label]) & POWER_OFF}
    closed = {label for label, node in first.items() if label not in appliances
              and not roles.is_item(label) and set(node.state_names()) & LID_CLOSED}
    heat_sources = frozenset(label for label in appliances if _is_heat_source(label))
    return Scene(initial_places(subgraph, roles), appliances, heat_sources, powered, closed,
                 product_components(subgraph, roles))


def product_components(subgraph: Subgraph, roles: ObjectRoles) -> dict[str, frozenset[str]]:
    """Things first seen as an output, each with the items its unit made it of: those
    that lay, before the unit, where the product lies after it; all the unit's items
    when the annotation places none there. The planning world reads products the same
    way (`domains.pddl.world`), so a component gathered here is one the world demands."""
    seen: set[str] = set()
    products: dict[str, frozenset[str]] = {}
    for unit in subgraph.units:
        seen |= {node.label for node in unit.inputs}
        for node in unit.outputs:
            if node.label not in seen and not roles.is_vessel(node.label):
                products[node.label] = frozenset(_components(unit, node, roles) - {node.label})
        seen |= {node.label for node in unit.outputs}
    return products


def _components(unit: FunctionalUnit, product: ObjectNode, roles: ObjectRoles) -> set[str]:
    where = product.location[1] if product.location else None
    inside = {n.label for n in unit.inputs if roles.is_item(n.label) and n.location
              and n.location[1] == where}
    for holder in unit.inputs:
        if holder.label == where:
            inside |= set(holder.contents)
    # Else what the unit works: food it moves that no annotation ever places (the egg
    # cracked over the dough), or all its items.
    unplaced = {n.label for n in unit.inputs if n.moves and n.label not in roles.held
                and n.label not in roles.containers and not is_tool_label(n.label)
                and not is_appliance_label(n.label)}
    return inside or unplaced or {n.label for n in unit.inputs if roles.is_item(n.label)}


def _misplaced_inputs(unit: FunctionalUnit, roles: ObjectRoles, scene: Scene) -> list[Subgoal]:
    """An ingredient a unit finds somewhere the sequence did not put it (an annotation
    that skipped a move) is first picked and placed there."""
    moves = []
    for node in unit.inputs:
        if roles.is_item(node.label) and node.location is not None \
                and scene.where.get(node.label, node.location) != node.location:
            moves.append(Subgoal(("pick-and-place",), node.label, *node.location))
            scene.where[node.label] = node.location
    return moves


def _implicit_steps(subgoal: Subgoal, unit: FunctionalUnit, roles: ObjectRoles,
                    scene: Scene) -> list[Subgoal]:
    """What a cook does before `subgoal` without FOON annotating it: gathers a product's
    components where it is made, puts a thing where it is cut, opens the closed container
    something is poured out of, puts the vessel to be heated on a heat source and
    switches the source on."""
    return [*_gathered(subgoal, scene), *_to_the_board(subgoal, scene),
            *_opened(subgoal, scene), *_heated(subgoal, unit, roles, scene)]


def _opened(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    if not {"pour", "scoop", "sprinkle"} & set(subgoal.actions) or "switch" in subgoal.actions:
        return []
    container = scene.where.get(subgoal.object, ("", ""))[1]
    return [Subgoal(("open",), container, "open", container)] if container in scene.closed else []


def _heated(subgoal: Subgoal, unit: FunctionalUnit, roles: ObjectRoles, scene: Scene) -> list[Subgoal]:
    return _heat_on(subgoal.target, unit, roles, scene) if "heat" in subgoal.actions else []


def _to_the_board(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    """A thing is cut where the unit leaves it ("tear the lettuce apart onto the board"):
    it is put there first, since a knife works only what lies on a work surface."""
    if "cut" not in subgoal.actions or MOVING_SKILLS & set(subgoal.actions) \
            or subgoal.object in scene.components and subgoal.object not in scene.made \
            or subgoal.object not in scene.where \
            or scene.where[subgoal.object] == (subgoal.relation, subgoal.target):
        return []
    return [Subgoal(("pick-and-place",), subgoal.object, subgoal.relation, subgoal.target)]


def _gathered(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    """A product mixed, cut or cooked where it lies is made of what lies there: a
    component the unit's holder lists but the sequence left elsewhere (FOON skipped the
    pour) is first put there. A component already made into another product cannot be
    taken out of it, and a product not made yet cannot be moved: those stay."""
    if subgoal.object not in scene.components or subgoal.object in scene.made \
            or MOVING_SKILLS & set(subgoal.actions):
        return []
    consumed = {c for product in scene.made for c in scene.components[product]}
    movable = [c for c in sorted(scene.components[subgoal.object]) if c != subgoal.target
               and c not in consumed and (c not in scene.components or c in scene.made)]
    return [Subgoal(("pick-and-place",), c, subgoal.relation, subgoal.target) for c in movable
            if scene.where.get(c, ("", ""))[1] != subgoal.target]


def _heat_on(vessel: str, unit: FunctionalUnit, roles: ObjectRoles, scene: Scene) -> list[Subgoal]:
    """A vessel to heat on a heat source that is on: itself (bread in the toaster), the
    one it lies on, else the one the unit names, as an object or as where something lies
    ("the pan on the stove"), or, naming none, the recipe's first; it is first put
    there."""
    steps = []
    source = vessel if vessel in scene.appliances else scene.where.get(vessel, ("", ""))[1]
    if not _is_heat_source(source):
        nodes = (*unit.inputs, *unit.outputs)
        named = [n.label for n in nodes] + [n.location[1] for n in nodes if n.location]
        sources = [label for label in named if _is_heat_source(label)] \
            or sorted(scene.appliances & scene.heat_sources)
        if not sources or roles.is_item(vessel):
            return []
        source = sources[0]
        steps.append(Subgoal(("pick-and-place",), vessel, _relation_to(source), source))
    if source in scene.appliances and source not in scene.powered:
        steps.append(Subgoal(("switch",), source, "on", source))
    return steps


def _is_heat_source(label: str) -> bool:
    return is_appliance_label(label) and any(word in label for word in HEAT_SOURCE_WORDS)


def _relation_to(source: str) -> str:
    """Things go into an oven, a microwave or a toaster and onto a stove or a grill."""
    return "in" if any(word in source for word in ("oven", "microwave", "toaster", "fryer")) else "on"


def initial_places(subgraph: Subgraph, roles: ObjectRoles) -> dict[str, tuple[str, str]]:
    """Where each thing lies before the first unit acts on it: its first input node's
    place, or, for a thing first seen inside a container's contents, that container."""
    where: dict[str, tuple[str, str]] = {}
    seen: set[str] = set()
    for unit in subgraph.units:
        for node in unit.inputs:
            if node.label not in seen and node.location is not None:
                where.setdefault(node.label, node.location)
        for node in unit.inputs:
            for content in node.contents:
                if content not in seen:
                    where.setdefault(content, ("in", node.label))
        seen |= {node.label for node in (*unit.inputs, *unit.outputs)}
    return where


def unit_subgoals(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles,
                  where: Mapping[str, tuple[str, str]] | None = None) -> list[Subgoal]:
    """The subgoals of one unit; `where` (what the sequence so far has put where) lets a
    unit that works a vessel act on what lies in it."""
    if "switch" in skills:
        return [_under_heat(subgoal, unit) for subgoal in
                _setting_subgoal(unit, skills, POWER_ON, POWER_OFF, ("on", "off"))]
    if "open" in skills:
        return _lid_subgoal(unit, skills, roles)
    for rule in (_poured_mixtures, _placed_into_product):
        subgoals = rule(unit, skills, roles)
        if subgoals:
            return subgoals
    for chooser in (_products, _moved_items, _changed_items):
        nodes = chooser(unit, roles)
        if nodes:
            return [_place_subgoal(skills, node, unit) for node in nodes]
    for rule in (_items_into_holders, _poured_contents, _power_changed,
                 partial(_vessel_contents, where=where or {}), _moved_vessels):
        subgoals = rule(unit, skills, roles)
        if subgoals:
            return subgoals
    return []


def _poured_mixtures(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """A pour that names a new mixture (the cocktail once the tomato juice is in the
    glass; the soup once the flour is poured in and whisked): the moving ingredients go
    in, then the mixture is mixed where its components lie. A mixture comes into being
    only where its parts are worked together; pouring moves one thing."""
    if not set(skills) & MOVING_SKILLS or not set(skills) <= MOVING_SKILLS | {"mix"}:
        return []
    mixtures = [node for node in _products(unit, roles)
                if len(_components(unit, node, roles) - {node.label}) > 1]
    if not mixtures:
        return []
    moved = [_place_subgoal(skills, node, unit) for node in _moved_items(unit, roles)] \
        or _items_into_holders(unit, skills, roles)
    mixed = [Subgoal(("mix",), node.label, *place_of(node, unit)) for node in mixtures]
    # What goes onto the mixture itself (feta on the salad) goes once it is made.
    onto = [s for s in moved if s.target in {node.label for node in mixtures}]
    return [s for s in moved if s not in onto] + mixed + onto


def _placed_into_product(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """A move that names a product holding what it moves (the patty laid on the bun is a
    hamburger): the moving ingredient goes where the unit puts it, then the product is
    placed into being."""
    if not set(skills) <= MOVING_SKILLS:
        return []
    products = _products(unit, roles)
    moved = [node for node in _moved_items(unit, roles) if node.location is not None
             and any(node.label in p.contents for p in products)]
    if not moved:
        return []
    return [_place_subgoal(skills, node, unit) for node in (*moved, *products)]


def _under_heat(subgoal: Subgoal, unit: FunctionalUnit) -> Subgoal:
    """A switch FOON puts on a pan ("preheat the pan", "turn on the pan") works the heat
    source under it: the appliance the pan lies on in the unit, else the one the unit
    names."""
    if is_appliance_label(subgoal.object):
        return subgoal
    nodes = (*unit.inputs, *unit.outputs)
    places = [n.location[1] for n in nodes if n.label == subgoal.object and n.location]
    sources = [p for p in places if is_appliance_label(p)] \
        + [n.label for n in nodes if is_appliance_label(n.label)]
    if not sources:
        return subgoal
    return Subgoal(subgoal.actions, sources[0], subgoal.relation, sources[0])


def _items_into_holders(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """Moving items the outputs name only inside a holder's contents: each goes into that
    holder (another than the one it came from, where there are two)."""
    subgoals = []
    for node in unit.inputs:
        if not node.moves or not roles.is_item(node.label):
            continue
        holders = [o.label for o in unit.outputs if node.label in o.contents]
        source = node.location[1] if node.location else None
        holder = next((h for h in holders if h != source), holders[0] if holders else None)
        if holder is not None:
            subgoals.append(Subgoal(skills, node.label, "in", holder))
    return subgoals


def _poured_contents(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """A vessel tipped out (FOON flags the bowl, not what is in it) acts on what it holds:
    each item goes to the output that now holds it; what left it for no output goes into
    the unit's other vessel (water drained into the sink); a same-named output that holds
    all it held and more is another vessel of that name (milk poured from a bowl into a
    bowl)."""
    if not {"pour", "scoop", "sprinkle"} & set(skills):
        return []
    for vessel in (node for node in unit.inputs if node.moves and node.contents):
        items = [c for c in vessel.contents if roles.is_item(c)]
        for chooser in (_into_other_holder, _drained, _into_namesake):
            placed = chooser(vessel, items, unit)
            if placed:
                return [Subgoal(skills, item, "in", holder) for item, holder in placed]
    return []


def _into_other_holder(vessel: ObjectNode, items: list[str], unit: FunctionalUnit) -> list[tuple[str, str]]:
    for holder in unit.outputs:
        moved = [c for c in items if c in holder.contents and holder.label != vessel.label]
        if moved:
            return [(c, holder.label) for c in moved]
    return []


def _drained(vessel: ObjectNode, items: list[str], unit: FunctionalUnit) -> list[tuple[str, str]]:
    after = next((o for o in unit.outputs if o.label == vessel.label), None)
    sinks = [n.label for n in unit.inputs if not n.moves and n.label != vessel.label
             and not n.contents and n.location is None]
    if after is None or not sinks:
        return []
    return [(c, sinks[0]) for c in items if c not in after.contents]


def _into_namesake(vessel: ObjectNode, items: list[str], unit: FunctionalUnit) -> list[tuple[str, str]]:
    for holder in unit.outputs:
        if holder.label == vessel.label and set(vessel.contents) < set(holder.contents):
            return [(c, holder.label) for c in items]
    return []


def _power_changed(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """A unit whose one change is an appliance's power ("heat the grill" from off to on)
    is a switch, whatever the motion."""
    changed = _changed_setting(unit, POWER_ON, POWER_OFF, ("on", "off"))
    if changed is None or not is_appliance_label(changed[0]):
        return []
    label, relation = changed
    return [Subgoal(("switch",), label, relation, label)]


def _vessel_contents(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles,
                     where: Mapping[str, tuple[str, str]]) -> list[Subgoal]:
    """Heating or stirring a vessel where it stands ("simmer the saucepan", "stir the pot"
    with only the spoon flagged) acts on each item it holds, less those the sequence has
    put elsewhere (FOON names one pan "pan" and "cooking pan"): working them would move
    them."""
    if not set(skills) <= {"heat", "mix"}:
        return []
    holders = [n for n in unit.inputs if n.contents and roles.is_vessel(n.label)]
    # A tool that holds food (salt on the spoon) is stirred into the one vessel there.
    tools = [n for n in holders if is_tool_label(n.label)]
    vessels = [n for n in holders if not is_tool_label(n.label)]
    if tools and len(vessels) == 1 and _new_place(vessels[0], unit) is None:
        return [Subgoal(skills, c, "in", vessels[0].label) for tool in tools for c in tool.contents
                if roles.is_item(c)]
    moving = [n for n in holders if n.moves]
    chosen = moving[0] if moving else (holders[0] if len(holders) == 1 else None)
    if chosen is None or _new_place(chosen, unit) is not None:
        return []
    return [Subgoal(skills, c, "in", chosen.label) for c in chosen.contents
            if roles.is_item(c) and where.get(c, ("in", chosen.label))[1] == chosen.label]


def _moved_vessels(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """The vessels a motion moves when it acts on nothing else. Placed, each goes where
    the unit leaves it. A vessel under a skill meant for food is prepared, not worked:
    cutting a package that holds food opens it; cutting foil to size, greasing a tray or
    preheating a pan leaves the vessel where the unit says, a pick-and-place where that
    is a new place and no step otherwise. Tools are never placed: they lie nowhere."""
    subgoals = []
    for node in _outputs_for(unit, {n.label for n in unit.inputs if n.moves}):
        before = next(n for n in unit.inputs if n.label == node.label)
        if not roles.is_equipment(node.label):
            continue
        if "pick-and-place" in skills:
            subgoals.append(_place_subgoal(skills, node, unit))
        elif "cut" in skills and before.contents:
            subgoals.append(Subgoal(("open",), node.label, "open", node.label))
        elif (place := _new_place(before, unit)) is not None:
            subgoals.append(Subgoal(("pick-and-place",), node.label, *place))
    return subgoals


def _new_place(before: ObjectNode, unit: FunctionalUnit) -> tuple[str, str] | None:
    """Where the unit leaves an input that it moves to a place it did not lie, if it does."""
    after = next((o for o in unit.outputs if o.label == before.label), None)
    if after is None or after.location is None or after.location == before.location:
        return None
    return after.location


def _setting_subgoal(unit: FunctionalUnit, skills: tuple[str, ...], on: frozenset[str],
                     off: frozenset[str], relations: tuple[str, str]) -> list[Subgoal]:
    """A switch or a lid: the object whose setting differs between input and output."""
    changed = _changed_setting(unit, on, off, relations)
    if changed is not None:
        return [Subgoal(skills, changed[0], changed[1], changed[0])]
    # Annotated without a visible change: the moving object, towards the setting named.
    candidates = _setting_candidates(unit)
    node = candidates[0] if candidates else unit.inputs[0]
    relation = relations[1] if _settings(node) & off else relations[0]
    return [Subgoal(skills, node.label, relation, node.label)]


def _lid_subgoal(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """An open or close of a container. Food that is wrapped or unwrapped (butter out of
    its paper, bread in foil) has no lid the robot works: the wrapping is no step."""
    lids = replace(unit, outputs=tuple(n for n in unit.outputs if not roles.is_item(n.label)))
    if not lids.outputs:
        return []
    return _setting_subgoal(lids, skills, LID_OPEN, LID_CLOSED, ("open", "closed"))


def _setting_candidates(unit: FunctionalUnit) -> list[ObjectNode]:
    return sorted(unit.outputs, key=lambda node: (not is_appliance_label(node.label), not node.moves))


def _changed_setting(unit: FunctionalUnit, on: frozenset[str], off: frozenset[str],
                     relations: tuple[str, str]) -> tuple[str, str] | None:
    """The label whose setting the unit changes, and the setting it ends in. A setting
    that the output no longer names has become the other one (the pot that was "covered"
    is open once the lid is off), as FOON rarely writes "uncovered"."""
    inputs = {node.label: node for node in unit.inputs}
    for node in _setting_candidates(unit):
        after = _settings(node)
        before = _settings(inputs[node.label]) if node.label in inputs else set()
        for states, relation in ((on, relations[0]), (off, relations[1])):
            if after & states and not before & states:
                return node.label, relation
        for states, relation in ((on, relations[1]), (off, relations[0])):
            if before & states and not after & states:
                return node.label, relation
    return None


def _settings(node: ObjectNode) -> set[str]:
    """The state names that can be a power or lid setting: all but a place (`on [x]` is
    where a thing lies, `on` alone is power) and contents; `covered [lid]` counts."""
    return {s.name for s in node.states
            if not s.contents and not (s.relative and s.name in ("in", "on"))}


def _products(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    """Outputs no input names, less vessels and appliances (an oven that a unit names
    only once it is off was there all along)."""
    inputs = {node.label for node in unit.inputs}
    return [node for node in unit.outputs if node.label not in inputs
            and not roles.is_vessel(node.label) and not is_appliance_label(node.label)]


def _moved_items(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    """The ingredients FOON flags as moving; but where none of them changes place and an
    unflagged one does (the pancake flagged, the sugar sprinkled onto it), that one."""
    moved = {node.label for node in unit.inputs if node.moves and roles.is_item(node.label)}
    relocated = {node.label for node in unit.inputs if roles.is_item(node.label)
                 and _new_place(node, unit) is not None}
    if moved and not moved & relocated and relocated:
        return _outputs_for(unit, relocated)
    return _outputs_for(unit, moved)


def _changed_items(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    before = {node.label: node for node in unit.inputs}
    return _outputs_for(unit, {node.label for node in unit.outputs
                               if roles.is_item(node.label) and node.label in before
                               and set(node.states) != set(before[node.label].states)})


def _outputs_for(unit: FunctionalUnit, labels: set[str]) -> list[ObjectNode]:
    seen: set[str] = set()
    nodes = []
    for node in unit.outputs:
        if node.label in labels and node.label not in seen:
            seen.add(node.label)
            nodes.append(node)
    return nodes


def _place_subgoal(skills: tuple[str, ...], node: ObjectNode, unit: FunctionalUnit) -> Subgoal:
    relation, place = place_of(node, unit)
    return Subgoal(skills, node.label, relation, place)


def place_of(node: ObjectNode, unit: FunctionalUnit) -> tuple[str, str]:
    """Where an output node lies: its own `in`/`on` state, else an output that holds it
    (`contains {x}`, `with [x]`, `under [x]`), else where it lay before the unit."""
    if node.location is not None:
        return node.location
    for other in unit.outputs:
        if node.label in other.contents:
            return "in", other.label
        for state in other.states:
            if state.name in ("with", "under") and state.relative == node.label:
                return "on", other.label
    for before in unit.inputs:
        if before.label == node.label and before.location is not None:
            return before.location
    return "on", TABLE
