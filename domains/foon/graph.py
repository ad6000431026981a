"""The state graph of FOON: object-state nodes and motion nodes in one networkx DiGraph, and
what a recipe's graph says of its ingredients and its finished dish.

An object-state node is keyed by its label and the set of its states, so the same object in
the same states is one node however many recipes mention it; that sharing is what lets a
universal FOON chain one recipe's output into another recipe's input.
"""

from __future__ import annotations

from collections.abc import Iterable

import networkx as nx

from domains.errors import CompileError
from domains.foon.model import FunctionalUnit, ObjectNode, State, Subgraph
from domains.kinds import classify

StateKey = tuple[str, str | None, tuple[str, ...]]
ObjectKey = tuple[str, str, frozenset[StateKey]]
MotionKey = tuple[str, str, frozenset[ObjectKey], frozenset[ObjectKey]]


# ----------------------------------------------------------------------------- the dish


def ingredients(subgraph: Subgraph) -> list[str]:
    """Raw ingredients in first-appearance order, as an object or inside a `contains`
    list (an ingredient may only ever be named there): food that no unit produced."""
    kinds = classify(subgraph)
    seen: list[str] = []
    for unit in subgraph.units:
        for node in unit.inputs + unit.outputs:
            for label in (node.label, *node.contents):
                if kinds.is_food(label) and label not in kinds.produced and label not in seen:
                    seen.append(label)
    return seen


def goal_nodes(subgraph: Subgraph) -> list[ObjectNode]:
    """The finished dish's object-state nodes.

    FOON-111's 2023 files mark the dish with a fourth number on its O line (`goal_mark`):
    the marked outputs of the last unit that has any are the goal, less what is not food
    (0073 also marks its drinking glass). Files without marks fall back to the last
    unit's food outputs, and to all of its outputs if that leaves none.
    """
    if not subgraph.units:
        raise CompileError(f"recipe {subgraph.name!r} has no steps")
    kinds = classify(subgraph)
    for unit in reversed(subgraph.units):
        marked = [n for n in unit.outputs if n.goal_mark is not None]
        food = [n for n in marked if kinds.is_food(n.label)]
        if food or marked:
            return food or marked
    last = subgraph.units[-1].outputs
    return [n for n in last if kinds.is_food(n.label)] or list(last)


def end_product(subgraph: Subgraph) -> str:
    """The label of the finished dish (the last goal node)."""
    return goal_nodes(subgraph)[-1].label


# ----------------------------------------------------------------------------- the graph


def _state_key(state: State) -> StateKey:
    return state.name, state.relative, tuple(sorted(state.contents))


def object_key(node: ObjectNode) -> ObjectKey:
    """Label and the set of states: the identity of an object-state node."""
    return "object", node.label, frozenset(_state_key(s) for s in node.states)


def motion_key(unit: FunctionalUnit) -> MotionKey:
    """A motion node is one functional unit; identical units (same motion, same input and
    output object-states) are one node."""
    return ("motion", unit.motion_name, frozenset(object_key(n) for n in unit.inputs),
            frozenset(object_key(n) for n in unit.outputs))


def _add_node(graph: nx.DiGraph, key: tuple, recipe: str, **attrs: object) -> None:
    if key not in graph:
        graph.add_node(key, recipes=set(), **attrs)
    graph.nodes[key]["recipes"].add(recipe)


def _add_object(graph: nx.DiGraph, node: ObjectNode, recipe: str) -> ObjectKey:
    key = object_key(node)
    _add_node(graph, key, recipe, kind="object", label=node.label, states=key[2])
    return key


def add_subgraph(graph: nx.DiGraph, subgraph: Subgraph) -> None:
    """Merge one recipe into `graph`: inputs -> motion -> outputs for every unit."""
    for unit in subgraph.units:
        motion = motion_key(unit)
        _add_node(graph, motion, subgraph.name, kind="motion", label=unit.motion_name,
                  states=frozenset())
        for node in unit.inputs:
            graph.add_edge(_add_object(graph, node, subgraph.name), motion)
        for node in unit.outputs:
            graph.add_edge(motion, _add_object(graph, node, subgraph.name))


def build_graph(subgraphs: Iterable[Subgraph]) -> nx.DiGraph:
    """A universal FOON of the given recipes; node attributes `kind` ("object" or
    "motion"), `label`, `states` and `recipes` (names of the recipes that use the node)."""
    graph = nx.DiGraph()
    for subgraph in subgraphs:
        add_subgraph(graph, subgraph)
    return graph
