"""One reading of a recipe's subgraph, made once and handed on.

Both the derivation of the gold subgoals and the planning world start from the same facts:
the subgraph without its waits (`domains.foon.waits`), with its place names resolved
(`places.resolve_places`), what each label is (`domains.kinds`), what each product is made
of, and where everything lies before the first unit touches it. `read` computes them once;
`Recipe.reading` keeps it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from domains.foon.model import FunctionalUnit, ObjectNode, Subgraph
from domains.foon.places import resolve_places
from domains.foon.waits import drop_waits
from domains.kinds import TABLE, Kinds, classify, is_appliance_label, is_tool_label

Place = tuple[str, str]  # (relation, place name)


@dataclass(frozen=True)
class Reading:
    """A subgraph as the planner reads it. `subgraph` has its places resolved."""

    subgraph: Subgraph
    kinds: Kinds
    components: Mapping[str, frozenset[str]]  # each product -> the items it is made of
    initial_places: Mapping[str, Place]       # where each thing lies before it is acted on
    first_nodes: Mapping[str, ObjectNode]     # each label's first node
    last_nodes: Mapping[str, ObjectNode]      # each label's last output node
    waits: tuple[str, ...] = ()               # the units read as waits (`domains.foon.waits`)

    @property
    def name(self) -> str:
        return self.subgraph.name


def read(subgraph: Subgraph) -> Reading:
    """The reading of `subgraph`: its waits dropped, places resolved by the vessels the
    text shows, then everything else of the resolved subgraph."""
    subgraph, waits = drop_waits(subgraph)
    resolved = resolve_places(subgraph, classify(subgraph).is_vessel)
    kinds = classify(resolved)
    first: dict[str, ObjectNode] = {}
    last: dict[str, ObjectNode] = {}
    for unit in resolved.units:
        for node in (*unit.inputs, *unit.outputs):
            first.setdefault(node.label, node)
        for node in unit.outputs:
            last[node.label] = node
    return Reading(resolved, kinds, product_components(resolved, kinds),
                   initial_places(resolved), first, last, waits)


def initial_places(subgraph: Subgraph) -> dict[str, Place]:
    """Where each thing lies before the first unit acts on it: its first input node's
    place, or, for a thing first seen inside a container's contents, that container."""
    where: dict[str, Place] = {}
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


def product_components(subgraph: Subgraph, kinds: Kinds) -> dict[str, frozenset[str]]:
    """Things first seen as an output, each with the items its unit made it of: those
    that lay, before the unit, where the product lies after it; all the unit's items
    when the annotation places none there."""
    seen: set[str] = set()
    products: dict[str, frozenset[str]] = {}
    for unit in subgraph.units:
        seen |= {node.label for node in unit.inputs}
        for node in unit.outputs:
            if node.label not in seen and not kinds.is_vessel(node.label):
                products[node.label] = frozenset(unit_components(unit, node, kinds) - {node.label})
        seen |= {node.label for node in unit.outputs}
    return products


def unit_components(unit: FunctionalUnit, product: ObjectNode, kinds: Kinds) -> set[str]:
    """What `unit` makes `product` of: the items that lay where the product lies after it;
    else food it moves that no annotation ever places (the egg cracked over the dough);
    else all its items."""
    where = product.location[1] if product.location else None
    inside = {n.label for n in unit.inputs if kinds.is_item(n.label) and n.location
              and n.location[1] == where}
    for holder in unit.inputs:
        if holder.label == where:
            inside |= set(holder.contents)
    unplaced = {n.label for n in unit.inputs if n.moves and n.label not in kinds.held
                and n.label not in kinds.holders and not is_tool_label(n.label)
                and not is_appliance_label(n.label)}
    return inside or unplaced or {n.label for n in unit.inputs if kinds.is_item(n.label)}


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
