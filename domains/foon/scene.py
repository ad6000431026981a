"""The kitchen as a recipe's subgoals so far leave it: what the derivation simulates to add
the steps FOON leaves unsaid (`domains.foon.implicit`) and to skip the ones it says twice."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from domains.core import Subgoal
from domains.foon.reading import Place, Reading
from domains.kinds import LID_CLOSED, TABLE, is_heat_source_label, says_off
from domains.skills import MOVING_SKILLS


@dataclass
class Scene:
    """The kitchen as the subgoals so far leave it, as much of it as the derivation needs
    to add what FOON leaves unsaid: where things lie, which appliances are on, which
    containers are closed. It mirrors how the planning world reads the subgraph."""

    where: dict[str, Place]
    appliances: frozenset[str]
    heat_sources: frozenset[str]
    powered: set[str]
    closed: set[str]
    components: Mapping[str, frozenset[str]]  # each product with what it is made of
    unplaced: frozenset[str] = frozenset()    # what FOON never places: it lies on the table
    made: set[str] = field(default_factory=set)

    def apply(self, subgoal: Subgoal) -> None:
        if subgoal.object in self.components:
            self.made.add(subgoal.object)
        if "switch" in subgoal.actions:
            (self.powered.add if subgoal.relation == "on" else self.powered.discard)(subgoal.object)
        elif "open" in subgoal.actions:
            (self.closed.add if subgoal.relation == "closed" else self.closed.discard)(subgoal.object)
        elif subgoal.relation in ("in", "on"):
            self.where[subgoal.object] = (subgoal.relation, subgoal.target)

    def already(self, subgoal: Subgoal) -> bool:
        """A step that would change nothing is no step: a switch to the setting the
        appliance already has (FOON turns the stove on again for the second pan), a lid to
        the setting it has, or a move
        of a thing to where it already lies (FOON flags the salad greens again as they stay
        in the bowl)."""
        if "switch" in subgoal.actions:
            return subgoal.object in self.appliances \
                and (subgoal.object in self.powered) == (subgoal.relation == "on")
        if "open" in subgoal.actions:
            return (subgoal.object in self.closed) == (subgoal.relation == "closed")
        lies = self.where.get(subgoal.object) \
            or (("on", TABLE) if subgoal.object in self.unplaced else None)
        return set(subgoal.actions) <= MOVING_SKILLS and lies == (subgoal.relation, subgoal.target)


def initial_scene(reading: Reading) -> Scene:
    """Things where the reading's initial places put them; an appliance is on unless its
    first node says off, a container closed where its first node says so."""
    kinds, first = reading.kinds, reading.first_nodes
    appliances = frozenset(label for label in first if kinds.is_appliance(label))
    powered = {label for label in appliances if not says_off(first[label])}
    closed = {label for label, node in first.items() if label not in appliances
              and not kinds.is_item(label) and set(node.state_names()) & LID_CLOSED}
    heat_sources = frozenset(label for label in appliances if is_heat_source_label(label))
    unplaced = frozenset(label for label in first if label not in reading.initial_places
                         and label not in reading.components
                         and (kinds.is_item(label) or kinds.is_equipment(label)))
    return Scene(dict(reading.initial_places), appliances, heat_sources, powered, closed,
                 reading.components, unplaced)
