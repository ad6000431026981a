"""From a recipe's functional units to its ordered subgoal sequence.

Each functional unit becomes one subgoal per object it acts on: (the skills of its motion,
the object, the relation and the place the object ends in). Which object a unit acts on is
decided in this order, which follows how FOON annotates a motion:

1. a switch turns an appliance on or off: the appliance whose power state changes;
2. an open or close acts on the container whose lid state changes;
3. a unit that makes something new (an output label no input has, say "batter") acts on
   that product;
4. otherwise on the ingredients it moves (FOON's flag 1), each to its output place;
5. otherwise on the vessel it moves (a pan onto the stove);
6. otherwise on the ingredients whose states change where they lie.
"""

from __future__ import annotations

from dataclasses import dataclass

from domains.core import Subgoal
from domains.foon.model import FunctionalUnit, ObjectNode, Subgraph
from domains.skills import skills_for

# States that say whether an appliance is switched on; "on" with no [x] is power, not place.
POWER_ON = frozenset({"on", "preheated", "turned on", "lit"})
POWER_OFF = frozenset({"off", "off (ready)", "turned off"})
LID_OPEN = frozenset({"open", "opened", "uncovered", "unwrapped", "unsealed"})
LID_CLOSED = frozenset({"closed", "covered", "wrapped", "sealed"})
HEAT_SOURCE_WORDS = ("stove", "oven", "microwave", "toaster", "grill", "griddle", "burner",
                     "cooker", "fryer", "waffle", "stovetop", "hot plate", "kettle", "broiler")
APPLIANCE_WORDS = (*HEAT_SOURCE_WORDS, "blender", "mixer", "processor")
TABLE = "table"  # where something lies that FOON never places


# Words that make a label a vessel even when it lies somewhere (a pan on the stove);
# anything else that is held is food, even when it holds food (bread with mayonnaise).
VESSEL_WORDS = frozenset(
    "bowl pan pot tray plate cup jar board dish skillet glass mug bottle can bag box carton "
    "container packet package shaker sheet wok saucepan colander strainer jug pitcher ramekin "
    "mold mould tin basket lid foil paper wrap spoon ladle cooker blender processor oven stove "
    "microwave toaster grill griddle sink tub kettle measuring hand surface table counter "
    "rack steamer sieve casserole platter tumbler cutter mat bin".split())


@dataclass(frozen=True)
class ObjectRoles:
    """How each label of one subgraph behaves: what holds things, what is held."""

    containers: frozenset[str]
    held: frozenset[str]

    def is_vessel(self, label: str) -> bool:
        return label in self.containers and not self.is_item(label)

    def is_item(self, label: str) -> bool:
        """An ingredient or product: something that lies in or on a place at some point
        and is not named as a vessel."""
        return label in self.held and not VESSEL_WORDS & set(label.split())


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


def is_appliance_label(label: str) -> bool:
    return any(word in label for word in APPLIANCE_WORDS)


def _all_nodes(subgraph: Subgraph):
    for unit in subgraph.units:
        yield from unit.inputs
        yield from unit.outputs


def derive_subgoals(subgraph: Subgraph) -> list[Subgoal]:
    """The recipe's gold subgoal sequence. Raises UnsupportedMotionError for a motion that
    no skill covers, naming the recipe.

    Where a unit finds an ingredient somewhere the earlier subgoals did not put it (an
    annotation that skipped a move), a pick-and-place to that place comes first, so the
    sequence reaches every state the subgraph shows. The project's own recipes need none.
    """
    return [subgoal for subgoal, _ in derive_annotated_subgoals(subgraph)]


def derive_annotated_subgoals(subgraph: Subgraph) -> list[tuple[Subgoal, bool]]:
    """Like `derive_subgoals`, each subgoal paired with whether it fills a skipped move."""
    roles = object_roles(subgraph)
    where = initial_places(subgraph, roles)
    subgoals: list[tuple[Subgoal, bool]] = []
    for index, unit in enumerate(subgraph.units):
        skills = skills_for(unit.motion, f"{subgraph.name}, unit {index + 1}")
        for node in unit.inputs:
            if roles.is_item(node.label) and node.location is not None \
                    and where.get(node.label, node.location) != node.location:
                relation, place = node.location
                subgoals.append((Subgoal(("pick-and-place",), node.label, relation, place), True))
                where[node.label] = node.location
        for subgoal in unit_subgoals(unit, skills, roles):
            subgoals.append((subgoal, False))
            if subgoal.relation in ("in", "on"):
                where[subgoal.object] = (subgoal.relation, subgoal.target)
    return subgoals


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


def unit_subgoals(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    if "switch" in skills:
        return _setting_subgoal(unit, skills, POWER_ON, POWER_OFF, ("on", "off"))
    if "open" in skills:
        return _setting_subgoal(unit, skills, LID_OPEN, LID_CLOSED, ("open", "closed"))
    for chooser in (_products, _moved_items, _changed_items):
        nodes = chooser(unit, roles)
        if nodes:
            return [_place_subgoal(skills, node, unit) for node in nodes]
    poured = _poured_contents(unit, skills, roles)
    if poured:
        return poured
    return [_place_subgoal(skills, node, unit) for node in _moved_vessels(unit, roles)]


def _poured_contents(unit: FunctionalUnit, skills: tuple[str, ...], roles: ObjectRoles) -> list[Subgoal]:
    """A vessel tipped out (FOON flags the bowl, not what is in it): each item it held goes
    to the output that now holds it."""
    if not {"pour", "scoop", "sprinkle"} & set(skills):
        return []
    for vessel in (node for node in unit.inputs if node.moves and node.contents):
        for holder in unit.outputs:
            moved = [c for c in vessel.contents if c in holder.contents and holder.label != vessel.label]
            if moved:
                return [Subgoal(skills, item, "in", holder.label) for item in moved]
    return []


def _setting_subgoal(unit: FunctionalUnit, skills: tuple[str, ...], on: frozenset[str],
                     off: frozenset[str], relations: tuple[str, str]) -> list[Subgoal]:
    """A switch or a lid: the object whose setting differs between input and output."""
    inputs = {node.label: node for node in unit.inputs}
    candidates = sorted(unit.outputs,
                        key=lambda node: (not is_appliance_label(node.label), not node.moves))
    for node in candidates:
        names = set(node.state_names()) - _relational(node)
        before = set(inputs[node.label].state_names()) if node.label in inputs else set()
        for states, relation in ((on, relations[0]), (off, relations[1])):
            if names & states and not before & states:
                return [Subgoal(skills, node.label, relation, node.label)]
    # Annotated without a visible change: the moving object, towards the setting named.
    node = candidates[0] if candidates else unit.inputs[0]
    relation = relations[1] if set(node.state_names()) & off else relations[0]
    return [Subgoal(skills, node.label, relation, node.label)]


def _relational(node: ObjectNode) -> set[str]:
    return {s.name for s in node.states if s.relative or s.contents}


def _products(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    inputs = {node.label for node in unit.inputs}
    return [node for node in unit.outputs
            if node.label not in inputs and not roles.is_vessel(node.label)]


def _moved_items(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    moved = {node.label for node in unit.inputs if node.moves and roles.is_item(node.label)}
    return _outputs_for(unit, moved)


def _moved_vessels(unit: FunctionalUnit, roles: ObjectRoles) -> list[ObjectNode]:
    moved = {node.label for node in unit.inputs if node.moves}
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
