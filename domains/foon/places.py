"""Place names that stand for a holder the recipe names otherwise.

FOON's annotators sometimes write where a thing lies by another word than its holder's
label: the green beans lie "on [sheet]" while the "aluminium foil" contains them; the eggs
lie "in [pan]" while the "cooking pan" holds them. Taken at its word, such a place is a
second object, so the beans placed on the sheet are never in the foil that is heated.

A place that is no object of the recipe stands for the vessel that holds what lies there
in the same units, the one that does so most often (ties: the first met). A place no
vessel ever accounts for stays as it is: the kitchen may have it (a stove, a counter).

A holder's contents may name a thing by a shorter word, too: the "lentil kofta" goes "in
[glass tray]" while the tray "contains {kofta}", and the paprika is then sprinkled "on
[kofta]". Until a unit makes an object of that name (the last one makes "kofta" with
pickles), a place so named is the thing the holder's contents named.

And a holder that the unit's moving object leaves (poured, sprinkled or lifted out of it)
receives nothing in that unit: when ACT-0087's sesame seeds leave their bowl for the
salad, the salad said to lie "in [bowl]" lies where it lay before.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import replace

from domains.foon.model import FunctionalUnit, ObjectNode, State, Subgraph


def place_aliases(subgraph: Subgraph, is_vessel: Callable[[str], bool]) -> dict[str, str]:
    """Each place label that no object node has -> the vessel label it stands for.
    `is_vessel(label)` says which labels may hold things (the derivation's roles)."""
    labels = {node.label for unit in subgraph.units for node in (*unit.inputs, *unit.outputs)}
    votes: dict[str, Counter] = {}
    for unit in subgraph.units:
        for side in (unit.inputs, unit.outputs):
            for node in side:
                if node.location is None or node.location[1] in labels:
                    continue
                holders = [o.label for o in side if o.label != node.label
                           and node.label in o.contents and is_vessel(o.label)]
                if holders:
                    votes.setdefault(node.location[1], Counter())[holders[0]] += 1
    return {place: counts.most_common(1)[0][0] for place, counts in votes.items()}


def content_aliases(subgraph: Subgraph) -> dict[str, tuple[str, int]]:
    """Each word a holder's contents use, before any object has that label, for the one
    thing a unit puts in it under another label -> (that thing's label, the index of the
    first unit with an object of the word, or the number of units when none has)."""
    first_seen: dict[str, int] = {}
    for index, unit in enumerate(subgraph.units):
        for node in (*unit.inputs, *unit.outputs):
            first_seen.setdefault(node.label, index)
    never = len(subgraph.units)
    aliases: dict[str, tuple[str, int]] = {}
    for index, unit in enumerate(subgraph.units):
        for holder in unit.outputs:
            words = [w for w in holder.contents if first_seen.get(w, never) > index]
            unnamed = [n.label for n in unit.outputs if n.location is not None
                       and n.location[1] == holder.label and n.label not in holder.contents]
            if len(words) == 1 and len(unnamed) == 1:
                aliases.setdefault(words[0], (unnamed[0], first_seen.get(words[0], never)))
    return aliases


def _emptied_holders(unit: FunctionalUnit) -> set[str]:
    """The places the unit's flagged objects leave."""
    after = {node.label: node.location for node in unit.outputs}
    return {node.location[1] for node in unit.inputs if node.moves and node.location is not None
            and node.label in after and after[node.label] not in (None, node.location)}


def _is_place(state: State) -> bool:
    return state.name in ("in", "on") and bool(state.relative)


def _unit_keeping_places(unit: FunctionalUnit) -> FunctionalUnit:
    """The unit with an output said to lie in a holder the unit's moving object leaves put
    back where its input lay."""
    emptied = _emptied_holders(unit)
    before = {node.label: node for node in unit.inputs}
    outputs = []
    for node in unit.outputs:
        was = before.get(node.label)
        if (node.location is not None and node.location[1] in emptied and was is not None
                and was.location is not None and was.location != node.location):
            states = [s for s in node.states if not _is_place(s)] + [s for s in was.states if _is_place(s)]
            node = replace(node, states=tuple(states))
        outputs.append(node)
    return replace(unit, outputs=tuple(outputs))


def resolve_places(subgraph: Subgraph, is_vessel: Callable[[str], bool]) -> Subgraph:
    """The subgraph with every aliased place (`place_aliases`) written as its vessel, every
    place a holder's contents named (`content_aliases`) as the thing they named, and what a
    unit put into the holder its moving object leaves back where it lay."""
    vessels, words = place_aliases(subgraph, is_vessel), content_aliases(subgraph)
    units = []
    for index, unit in enumerate(subgraph.units):
        aliases = {**vessels, **{w: label for w, (label, seen) in words.items() if index < seen}}
        units.append(_unit_keeping_places(_unit(unit, aliases) if aliases else unit))
    return replace(subgraph, units=tuple(units))


def _unit(unit: FunctionalUnit, aliases: dict[str, str]) -> FunctionalUnit:
    return replace(unit, inputs=tuple(_node(n, aliases) for n in unit.inputs),
                   outputs=tuple(_node(n, aliases) for n in unit.outputs))


def _node(node: ObjectNode, aliases: dict[str, str]) -> ObjectNode:
    return replace(node, states=tuple(_state(s, aliases) for s in node.states))


def _state(state: State, aliases: dict[str, str]) -> State:
    if state.relative in aliases:
        return replace(state, relative=aliases[state.relative])
    return state
