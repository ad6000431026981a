"""Fit a recipe to the ingredients at hand: leave out what is missing."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from domains.foon.model import FunctionalUnit, ObjectNode, State
from domains.foon.rules import unit_subgoals
from domains.kinds import classify
from domains.motions import unit_skills
from domains.recipe import Recipe


def omit_ingredients(recipe: Recipe, names: Iterable[str]) -> Recipe:
    """The recipe without `names`: the units that act on one of them go, and they leave
    every other unit's objects and contents. Vanilla left out of a brownie, the brownie
    is still made."""
    gone = set(names)
    if not gone:
        return recipe
    kinds = classify(recipe.subgraph)
    units = []
    for unit in recipe.subgraph.units:
        skills = unit_skills(unit)
        acted_on = {s.object for s in unit_subgoals(unit, skills, kinds)} if skills else set()
        if acted_on and acted_on <= gone:
            continue
        units.append(_without(unit, gone))
    return replace(recipe, subgraph=replace(recipe.subgraph, units=tuple(units)))


def _without(unit: FunctionalUnit, gone: set[str]) -> FunctionalUnit:
    return replace(unit, inputs=_nodes_without(unit.inputs, gone),
                   outputs=_nodes_without(unit.outputs, gone))


def _nodes_without(nodes: tuple[ObjectNode, ...], gone: set[str]) -> tuple[ObjectNode, ...]:
    return tuple(replace(node, states=tuple(_state_without(s, gone) for s in node.states))
                 for node in nodes if node.label not in gone)


def _state_without(state: State, gone: set[str]) -> State:
    if not state.contents:
        return state
    return replace(state, contents=tuple(c for c in state.contents if c not in gone))
