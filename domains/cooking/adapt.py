"""Fit a recipe to the ingredients at hand: leave out what is missing."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from domains.foon.model import FunctionalUnit, ObjectNode, State
from domains.foon.reading import Place
from domains.foon.rules import unit_subgoals
from domains.kinds import classify
from domains.motions import unit_skills
from domains.recipe import Recipe


def omit_ingredients(recipe: Recipe, names: Iterable[str]) -> Recipe:
    """The recipe without `names`: the units that act on one of them go, and they leave
    every other unit's objects and contents. Vanilla left out of a brownie, the brownie
    is still made. Nor is a thing left out a place: what the recipe lays on it lies where it
    would have lain (the ham meant for the turkey goes on the bread the turkey was on)."""
    gone = set(names)
    if not gone:
        return recipe
    lies: dict[str, Place] = {}  # where each left-out thing would lie by now
    kinds = classify(recipe.subgraph)
    units = []
    for unit in recipe.subgraph.units:
        skills = unit_skills(unit)
        acted_on = {s.object for s in unit_subgoals(unit, skills, kinds)} if skills else set()
        if acted_on and acted_on <= gone:
            continue
        _track(unit, gone, lies)
        units.append(_without(unit, gone, _resolved(lies, gone)))
    return replace(recipe, subgraph=replace(recipe.subgraph, units=tuple(units)))




def _track(unit: FunctionalUnit, gone: set[str], lies: dict[str, Place]) -> None:
    """Where the left-out things would lie once `unit` has been done."""
    for node in (*unit.inputs, *unit.outputs):
        if node.label in gone and node.location is not None:
            lies[node.label] = node.location


def _resolved(lies: dict[str, Place], gone: set[str]) -> dict[str, Place]:
    """Each left-out thing -> the place it would lie in that is no left-out thing itself
    (the turkey on the cheddar on the bread, both left out: the bread)."""
    resolved: dict[str, Place] = {}
    for label, place in lies.items():
        seen = {label}
        while place[1] in gone and place[1] in lies and place[1] not in seen:
            seen.add(place[1])
            place = lies[place[1]]
        if place[1] not in gone:
            resolved[label] = place
    return resolved


def _without(unit: FunctionalUnit, gone: set[str], instead: dict[str, Place]) -> FunctionalUnit:
    return replace(unit, inputs=_nodes_without(unit.inputs, gone, instead),
                   outputs=_nodes_without(unit.outputs, gone, instead))


def _nodes_without(nodes: tuple[ObjectNode, ...], gone: set[str],
                   instead: dict[str, Place]) -> tuple[ObjectNode, ...]:
    return tuple(replace(node, states=tuple(s for s in (_state_without(s, gone, instead)
                                                        for s in node.states) if s is not None))
                 for node in nodes if node.label not in gone)


def _state_without(state: State, gone: set[str], instead: dict[str, Place]) -> State | None:
    """The state with no left-out thing in it: gone from a contents list; as a place, the
    place it stood in for (None, the state dropped, where it lay nowhere)."""
    if state.relative in gone and state.name in ("in", "on"):
        if state.relative not in instead:
            return None
        relation, place = instead[state.relative]
        return replace(state, name=relation, relative=place)
    if not state.contents:
        return state
    return replace(state, contents=tuple(c for c in state.contents if c not in gone))
