"""One instance per physical container: the salt shaker and the pepper shaker are two.

FOON names both "shaker". A package label that first holds items which never share it
names several containers; only pure packages split (labels nothing is ever put into), so a
later mention of the label is never ambiguous.
"""

from __future__ import annotations

from collections.abc import Mapping

from domains.cooking.kitchen import Kitchen
from domains.foon.reading import Reading
from domains.kinds import CONTAINER

# (label, item it first holds) -> "shaker#1", ...; (label, None) names the first instance.
Instances = dict[tuple[str, str | None], str]


def container_instances(reading: Reading, kitchen: Kitchen) -> Instances:
    """The instances of every label that names several containers."""
    subgraph, kinds, starts = reading.subgraph, reading.kinds, reading.initial_places
    filled = {s.relative for unit in subgraph.units for node in unit.outputs
              for s in node.states if s.relative and starts.get(node.label, (None, None))[1] != s.relative}
    groups: dict[str, list[set[str]]] = {}
    for item, (_, where) in starts.items():
        if not kinds.is_item(item) or where in kitchen or where in filled:
            continue
        together = _first_contents(reading, where, item) | {item}
        parts = groups.setdefault(where, [])
        for part in [p for p in parts if p & together]:
            parts.remove(part)
            together |= part
        parts.append(together)
    instances: Instances = {}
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


def _first_contents(reading: Reading, container: str, item: str) -> set[str]:
    for unit in reading.subgraph.units:
        for node in unit.inputs:
            if node.label == container and item in node.contents:
                return set(node.contents)
    return set()


def split_instances(kinds: dict[str, str], instances: Mapping[tuple[str, str | None], str]) -> dict[str, str]:
    """`kinds` with each split label replaced by its instances."""
    split = dict(kinds)
    for (label, _), name in instances.items():
        split.pop(label, None)
        split[name] = CONTAINER
    return split
