"""The finished dish as a goal: where each item ends and in which states, read off the
recipe's last nodes; and FOON's many words for the three states the skills produce."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Set

from domains.foon.graph import goal_nodes
from domains.foon.model import ObjectNode, Subgraph
from domains.foon.reading import Place
from domains.kinds import ITEM

# The physical states the skills produce, and FOON's many words for each.
CANONICAL_STATES: dict[str, str] = {
    word: canonical for canonical, words in {
        "cut": "chopped sliced diced minced grated peeled halved cubed quartered cut shredded "
               "julienned crushed torn cored zested trimmed",
        "cooked": "cooked fried boiled baked toasted melted roasted grilled steamed scrambled "
                  "simmered sauteed sautéed browned caramelized poached",
        "mixed": "mixed beaten whipped whisked blended stirred combined folded kneaded mashed",
    }.items() for word in words.split()}


def canonical_states(node: ObjectNode) -> set[str]:
    return {CANONICAL_STATES[s.name] for s in node.states
            if s.name in CANONICAL_STATES and not s.relative}


def merged_later(subgraph: Subgraph) -> set[str]:
    """Items whose last own node no longer says where the recipe leaves them: a unit
    after it shows them among the contents of another holder (the cilantro left in a
    bowl, then poured with the bowl's contents into the pot), or shows the place that node
    left them in holding other things and not them (the water drained from the pot), or
    a unit moves them and names them in no output (the salt stirred in, the pot now
    holding "saltwater"). Water boiled in a pot that a later unit lists among the pot's contents
    stays where its node left it."""
    last: dict[str, tuple[int, str | None]] = {}
    moved: set[str] = set()
    for index, unit in enumerate(subgraph.units):
        named = {label for node in unit.outputs for label in (node.label, *node.contents)}
        moved |= {node.label for node in unit.inputs if node.moves and node.label not in named}
        for node in unit.outputs:
            last[node.label] = (index, node.location[1] if node.location else None)
            moved.discard(node.label)
        for node in (*unit.inputs, *unit.outputs):
            if not node.contents:
                continue
            for label, (at, where) in last.items():
                if at < index and label != node.label and \
                        (label in node.contents) != (node.label == where):
                    moved.add(label)
    return moved


def dish_labels(subgraph: Subgraph) -> set[str]:
    """The finished dish's labels (`graph.goal_nodes`), which stay in the goal whatever
    else the recipe did with them."""
    return {node.label for node in goal_nodes(subgraph)}


def dish_place(subgraph: Subgraph, goal_locations: Mapping[str, Place],
                place: Callable[[str, str], str]) -> Place | None:
    """Where the finished dish ends: the goal place of its last node that has one, else
    where that node says it lies."""
    nodes = goal_nodes(subgraph)
    for node in reversed(nodes):
        if node.label in goal_locations:
            return goal_locations[node.label]
    where = nodes[-1].location
    return (where[0], place(where[1], nodes[-1].label)) if where else None


def goal(last: Mapping[str, ObjectNode], products: Mapping[str, set[str]],
          kinds: Mapping[str, str], place: Callable[[str, str], str],
          merged: Set[str] = frozenset(), dish: Set[str] = frozenset()
          ) -> tuple[dict[str, Place], frozenset[tuple[str, str]]]:
    """The finished dish: every item that did not go into a product, nor leave its last
    own node's place for good (`merged_later`), where the recipe leaves it and in the
    states it leaves it in."""
    consumed = set().union(*products.values()) if products else set()
    consumed = (consumed | merged) - dish
    locations: dict[str, Place] = {}
    states: set[tuple[str, str]] = set()
    for label, node in last.items():
        if kinds.get(label) != ITEM or label in consumed:
            continue
        if node.location is not None:
            locations[label] = (node.location[0], place(node.location[1], label))
        if label not in products:  # a product's states are what making it gave it
            states |= {(label, s) for s in canonical_states(node)}
    return locations, frozenset(states)

