"""Place names that stand for a holder the recipe names otherwise.

FOON's annotators sometimes write where a thing lies by another word than its holder's
label: the green beans lie "on [sheet]" while the "aluminium foil" contains them; the eggs
lie "in [pan]" while the "cooking pan" holds them. Taken at its word, such a place is a
second object, so the beans placed on the sheet are never in the foil that is heated.

A place that is no object of the recipe stands for the vessel that holds what lies there
in the same units, the one that does so most often (ties: the first met). A place no
vessel ever accounts for stays as it is: the kitchen may have it (a stove, a counter).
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


def resolve_places(subgraph: Subgraph, is_vessel: Callable[[str], bool]) -> Subgraph:
    """The subgraph with every aliased place (`place_aliases`) written as its vessel."""
    aliases = place_aliases(subgraph, is_vessel)
    if not aliases:
        return subgraph
    return replace(subgraph, units=tuple(_unit(unit, aliases) for unit in subgraph.units))


def _unit(unit: FunctionalUnit, aliases: dict[str, str]) -> FunctionalUnit:
    return replace(unit, inputs=tuple(_node(n, aliases) for n in unit.inputs),
                   outputs=tuple(_node(n, aliases) for n in unit.outputs))


def _node(node: ObjectNode, aliases: dict[str, str]) -> ObjectNode:
    return replace(node, states=tuple(_state(s, aliases) for s in node.states))


def _state(state: State, aliases: dict[str, str]) -> State:
    if state.relative in aliases:
        return replace(state, relative=aliases[state.relative])
    return state
