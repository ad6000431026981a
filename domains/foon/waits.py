"""Waits: units whose motion only lets time pass (the dough ferments, the brittle sits).

A robot does nothing in such a unit, so the reading drops it; what came out of it is what
went in, later: a label the wait introduces ("pizza dough" out of "dough") names the food
that went in, in every later unit, and a finished dish the wait marked is marked on that
food's last node before it. Each wait is listed, so that a report can say which steps
became waits.
"""

from __future__ import annotations

from dataclasses import replace

from domains.foon.model import FunctionalUnit, ObjectNode, State, Subgraph
from domains.kinds import Kinds, classify
from domains.motions import read_motion


def drop_waits(subgraph: Subgraph) -> tuple[Subgraph, tuple[str, ...]]:
    """The subgraph without its wait units, and a line for each wait."""
    kinds = classify(subgraph)
    units: list[FunctionalUnit] = []
    renamed: dict[str, str] = {}
    waits: list[str] = []
    for index, unit in enumerate(subgraph.units):
        unit = _renamed_unit(unit, renamed)
        reading = read_motion(unit.motion)
        if reading is None or not reading.wait:
            units.append(unit)
            continue
        became = _became(unit, kinds)
        renamed.update(became)
        waits.append(f"unit {index + 1}: {unit.motion_name!r} is a wait, no robot step"
                     + "".join(f"; {new!r} is {old!r} later" for new, old in became.items()))
        marked = [n for n in unit.outputs if n.goal_mark is not None]
        if marked:
            units = _marked(units, [became.get(n.label, n.label) for n in marked],
                            marked[0].goal_mark)
    if not waits:
        return subgraph, ()
    return replace(subgraph, units=tuple(units)), tuple(waits)


def _became(unit: FunctionalUnit, kinds: Kinds) -> dict[str, str]:
    """Each label the wait introduces -> the one food that went in (the moving one, where
    there are several)."""
    inputs = {node.label for node in unit.inputs}
    food = [node for node in unit.inputs if kinds.is_item(node.label)]
    food = [node for node in food if node.moves] or food
    new = [node.label for node in unit.outputs if node.label not in inputs
           and kinds.is_item(node.label)]
    if len(food) != 1:
        return {}
    return {label: food[0].label for label in new}


def _marked(units: list[FunctionalUnit], labels: list[str], mark: int | None) -> list[FunctionalUnit]:
    """`units` with the dish mark on the last output node of each of `labels`."""
    for label in labels:
        for index in range(len(units) - 1, -1, -1):
            outputs = units[index].outputs
            at = next((i for i in range(len(outputs) - 1, -1, -1) if outputs[i].label == label), None)
            if at is not None:
                nodes = list(outputs)
                nodes[at] = replace(nodes[at], goal_mark=mark)
                units[index] = replace(units[index], outputs=tuple(nodes))
                break
    return units


def _renamed_unit(unit: FunctionalUnit, renamed: dict[str, str]) -> FunctionalUnit:
    if not renamed:
        return unit
    return replace(unit, inputs=tuple(_renamed_node(n, renamed) for n in unit.inputs),
                   outputs=tuple(_renamed_node(n, renamed) for n in unit.outputs))


def _renamed_node(node: ObjectNode, renamed: dict[str, str]) -> ObjectNode:
    return replace(node, label=renamed.get(node.label, node.label),
                   states=tuple(_renamed_state(s, renamed) for s in node.states))


def _renamed_state(state: State, renamed: dict[str, str]) -> State:
    return replace(state, relative=renamed.get(state.relative, state.relative) if state.relative else None,
                   contents=tuple(renamed.get(c, c) for c in state.contents))
