"""The rules that turn one functional unit into subgoals: which objects a unit acts on, and
where each ends up.

FOON annotates what a person does; a robot acts on one object at a time, so a unit becomes
one subgoal per object it acts on: (the skills of its motion, the object, the relation,
the place the object ends in). The rules are tried in order and the first that applies
decides (`RULES`); each states one fact about what a motion does in a kitchen:

1. a switch turns an appliance on or off: the appliance whose power state changes; a
   switch FOON puts on a pan works the heat source under it;
2. an open or close acts on the container whose lid state changes (a setting the output
   no longer names has become the other one); wrapping food is no step;
3. a pour that names a new mixture pours the moving ingredients in, then mixes the
   mixture where its parts lie;
4. a move that names a product holding what it moves (the patty laid on the bun is a
   hamburger) moves the ingredient, then places the product into being;
5. a unit that makes something new (an output label no input has, say "batter") acts on
   that product;
6. otherwise on the ingredients it moves (FOON's flag 1), each to its output place; where
   none of them changes place and an unflagged one does, on that one;
7. otherwise on the ingredients whose states change where they lie;
8. otherwise on moving ingredients that an output holds, each into that holder;
9. otherwise a container it tips out acts on what the container holds;
10. otherwise a unit whose one change is an appliance's power is a switch;
11. otherwise heating or stirring a vessel acts on what lies in it;
12. otherwise on the vessel it moves: placed where the unit leaves it; a package that is
    cut is opened; a vessel under a skill for food (foil cut, a tray greased) is only
    placed, where the unit moves it.

Every rule has one signature (`Rule`): the unit, its skills, the recipe's kinds and where
the sequence so far has put things; it returns the unit's subgoals, or None when it does
not apply.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

from domains.core import Subgoal
from domains.foon.model import FunctionalUnit, ObjectNode
from domains.foon.reading import Place, place_of, unit_components
from domains.kinds import (
    LID_CLOSED,
    LID_OPEN,
    POWER_OFF,
    POWER_ON,
    Kinds,
    is_appliance_label,
    is_tool_label,
    setting_names,
)
from domains.skills import MOVING_SKILLS

Rule = Callable[[FunctionalUnit, tuple[str, ...], Kinds, Mapping[str, Place]], "list[Subgoal] | None"]


def unit_subgoals(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                  where: Mapping[str, Place] | None = None) -> list[Subgoal]:
    """The subgoals of one unit by the first rule that applies; `where` (what the
    sequence so far has put where) lets a unit that works a vessel act on what lies in it."""
    for rule in RULES:
        subgoals = rule(unit, skills, kinds, where or {})
        if subgoals is not None:
            return subgoals
    return []


def switched_appliance(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                       where: Mapping[str, Place]) -> list[Subgoal] | None:
    if "switch" not in skills:
        return None
    return [_under_heat(subgoal, unit) for subgoal in
            _setting_subgoal(unit, skills, POWER_ON, POWER_OFF, ("on", "off"))]


def opened_container(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                     where: Mapping[str, Place]) -> list[Subgoal] | None:
    """An open or close of a container. Food that is wrapped or unwrapped (butter out of
    its paper, bread in foil) has no lid the robot works: the wrapping is no step."""
    if "open" not in skills:
        return None
    lids = replace(unit, outputs=tuple(n for n in unit.outputs if not kinds.is_item(n.label)))
    if not lids.outputs:
        return []
    return _setting_subgoal(lids, skills, LID_OPEN, LID_CLOSED, ("open", "closed"))


def poured_mixture(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                   where: Mapping[str, Place]) -> list[Subgoal] | None:
    """A pour that names a new mixture (the cocktail once the tomato juice is in the
    glass; the soup once the flour is poured in and whisked): the moving ingredients go
    in, then the mixture is mixed where its components lie. A mixture comes into being
    only where its parts are worked together; pouring moves one thing."""
    if not set(skills) & MOVING_SKILLS or not set(skills) <= MOVING_SKILLS | {"mix"}:
        return None
    mixtures = [node for node in _products(unit, kinds)
                if len(unit_components(unit, node, kinds) - {node.label}) > 1]
    if not mixtures:
        return None
    moved = [_place_subgoal(skills, node, unit) for node in _moved_items(unit, kinds)] \
        or items_into_holders(unit, skills, kinds, where) or []
    mixed = [Subgoal(("mix",), node.label, *place_of(node, unit)) for node in mixtures]
    # What goes onto the mixture itself (feta on the salad) goes once it is made.
    onto = [s for s in moved if s.target in {node.label for node in mixtures}]
    return [s for s in moved if s not in onto] + mixed + onto


def placed_into_product(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                        where: Mapping[str, Place]) -> list[Subgoal] | None:
    """A move that names a product holding what it moves (the patty laid on the bun is a
    hamburger): the moving ingredient goes where the unit puts it, then the product is
    placed into being."""
    if not set(skills) <= MOVING_SKILLS:
        return None
    products = _products(unit, kinds)
    moved = [node for node in _moved_items(unit, kinds) if node.location is not None
             and any(node.label in p.contents for p in products)]
    if not moved:
        return None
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


def items_into_holders(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                       where: Mapping[str, Place]) -> list[Subgoal] | None:
    """Moving items the outputs name only inside a holder's contents: each goes into that
    holder (another than the one it came from, where there are two)."""
    subgoals = []
    for node in unit.inputs:
        if not node.moves or not kinds.is_item(node.label):
            continue
        holders = [o.label for o in unit.outputs if node.label in o.contents]
        source = node.location[1] if node.location else None
        holder = next((h for h in holders if h != source), holders[0] if holders else None)
        if holder is not None:
            subgoals.append(Subgoal(skills, node.label, "in", holder))
    return subgoals or None


def poured_contents(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                    where: Mapping[str, Place]) -> list[Subgoal] | None:
    """A vessel tipped out (FOON flags the bowl, not what is in it) acts on what it holds:
    each item goes to the output that now holds it; what left it for no output goes into
    the unit's other vessel (water drained into the sink). A pour between two vessels of
    one name is none the world can tell apart from staying put: no step."""
    if not {"pour", "scoop", "sprinkle"} & set(skills):
        return None
    for vessel in (node for node in unit.inputs if node.moves and node.contents):
        items = [c for c in vessel.contents if kinds.is_item(c)]
        for chooser in (_into_other_holder, _drained):
            placed = chooser(vessel, items, unit)
            if placed:
                return [Subgoal(skills, item, "in", holder) for item, holder in placed]
    return None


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


def power_changed(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                  where: Mapping[str, Place]) -> list[Subgoal] | None:
    """A unit whose one change is an appliance's power ("heat the grill" from off to on)
    is a switch, whatever the motion."""
    changed = _changed_setting(unit, POWER_ON, POWER_OFF, ("on", "off"))
    if changed is None or not is_appliance_label(changed[0]):
        return None
    label, relation = changed
    return [Subgoal(("switch",), label, relation, label)]


def vessel_contents(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                    where: Mapping[str, Place]) -> list[Subgoal] | None:
    """Heating or stirring a vessel where it stands ("simmer the saucepan", "stir the pot"
    with only the spoon flagged) acts on each item it holds, less those the sequence has
    put elsewhere (FOON names one pan "pan" and "cooking pan"): working them would move
    them."""
    if not set(skills) <= {"heat", "mix"}:
        return None
    holders = [n for n in unit.inputs if n.contents and kinds.is_vessel(n.label)]
    # A tool that holds food (salt on the spoon) is stirred into the one vessel there.
    tools = [n for n in holders if is_tool_label(n.label)]
    vessels = [n for n in holders if not is_tool_label(n.label)]
    if tools and len(vessels) == 1 and _new_place(vessels[0], unit) is None:
        return [Subgoal(skills, c, "in", vessels[0].label) for tool in tools for c in tool.contents
                if kinds.is_item(c)] or None
    moving = [n for n in holders if n.moves]
    chosen = moving[0] if moving else (holders[0] if len(holders) == 1 else None)
    if chosen is None or _new_place(chosen, unit) is not None:
        return None
    return [Subgoal(skills, c, "in", chosen.label) for c in chosen.contents
            if kinds.is_item(c) and where.get(c, ("in", chosen.label))[1] == chosen.label] or None


def moved_vessels(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                  where: Mapping[str, Place]) -> list[Subgoal] | None:
    """The vessels a motion moves when it acts on nothing else. Placed, each goes where
    the unit leaves it. A vessel under a skill meant for food is prepared, not worked:
    cutting a package that holds food opens it; cutting foil to size, greasing a tray or
    preheating a pan leaves the vessel where the unit says, a pick-and-place where that
    is a new place and no step otherwise. Tools are never placed: they lie nowhere."""
    subgoals = []
    for node in _outputs_for(unit, {n.label for n in unit.inputs if n.moves}):
        before = next(n for n in unit.inputs if n.label == node.label)
        if not kinds.is_equipment(node.label):
            continue
        if "pick-and-place" in skills:
            subgoals.append(_place_subgoal(skills, node, unit))
        elif "cut" in skills and before.contents:
            subgoals.append(Subgoal(("open",), node.label, "open", node.label))
        elif (place := _new_place(before, unit)) is not None:
            subgoals.append(Subgoal(("pick-and-place",), node.label, *place))
    return subgoals or None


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
    relation = relations[1] if setting_names(node) & off else relations[0]
    return [Subgoal(skills, node.label, relation, node.label)]


def _setting_candidates(unit: FunctionalUnit) -> list[ObjectNode]:
    return sorted(unit.outputs, key=lambda node: (not is_appliance_label(node.label), not node.moves))


def _changed_setting(unit: FunctionalUnit, on: frozenset[str], off: frozenset[str],
                     relations: tuple[str, str]) -> tuple[str, str] | None:
    """The label whose setting the unit changes, and the setting it ends in. A setting
    that the output no longer names has become the other one (the pot that was "covered"
    is open once the lid is off), as FOON rarely writes "uncovered"."""
    inputs = {node.label: node for node in unit.inputs}
    for node in _setting_candidates(unit):
        after = setting_names(node)
        before = setting_names(inputs[node.label]) if node.label in inputs else set()
        for states, relation in ((on, relations[0]), (off, relations[1])):
            if after & states and not before & states:
                return node.label, relation
        for states, relation in ((on, relations[1]), (off, relations[0])):
            if before & states and not after & states:
                return node.label, relation
    return None


def new_product(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                where: Mapping[str, Place]) -> list[Subgoal] | None:
    return [_place_subgoal(skills, node, unit) for node in _products(unit, kinds)] or None


def moved_items(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                where: Mapping[str, Place]) -> list[Subgoal] | None:
    return [_place_subgoal(skills, node, unit) for node in _moved_items(unit, kinds)] or None


def changed_items(unit: FunctionalUnit, skills: tuple[str, ...], kinds: Kinds,
                  where: Mapping[str, Place]) -> list[Subgoal] | None:
    return [_place_subgoal(skills, node, unit) for node in _changed_items(unit, kinds)] or None


def _products(unit: FunctionalUnit, kinds: Kinds) -> list[ObjectNode]:
    """Outputs no input names, less vessels and appliances (an oven that a unit names
    only once it is off was there all along)."""
    inputs = {node.label for node in unit.inputs}
    return [node for node in unit.outputs if node.label not in inputs
            and not kinds.is_vessel(node.label) and not is_appliance_label(node.label)]


def _moved_items(unit: FunctionalUnit, kinds: Kinds) -> list[ObjectNode]:
    """The ingredients FOON flags as moving; but where none of them changes place and an
    unflagged one does (the pancake flagged, the sugar sprinkled onto it), that one."""
    moved = {node.label for node in unit.inputs if node.moves and kinds.is_item(node.label)}
    relocated = {node.label for node in unit.inputs if kinds.is_item(node.label)
                 and _new_place(node, unit) is not None}
    if moved and not moved & relocated and relocated:
        return _outputs_for(unit, relocated)
    return _outputs_for(unit, moved)


def _changed_items(unit: FunctionalUnit, kinds: Kinds) -> list[ObjectNode]:
    before = {node.label: node for node in unit.inputs}
    return _outputs_for(unit, {node.label for node in unit.outputs
                               if kinds.is_item(node.label) and node.label in before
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


# In the order of the module's docstring.
RULES: tuple[Rule, ...] = (
    switched_appliance,   # 1
    opened_container,     # 2
    poured_mixture,       # 3
    placed_into_product,  # 4
    new_product,          # 5
    moved_items,          # 6
    changed_items,        # 7
    items_into_holders,   # 8
    poured_contents,      # 9
    power_changed,        # 10
    vessel_contents,      # 11
    moved_vessels,        # 12
)
