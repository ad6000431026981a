"""FOON's records: object nodes with states, functional units, subgraphs.

A functional unit is input object nodes, one motion, output object nodes. Equality ignores
node IDs and timestamps' spelling only where noted, so that both text variants compare.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class State:
    """One state of an object: `name`, optionally a relative object `[x]` (a container such
    as "mixing bowl") or the ingredients it contains `{a,b}`."""

    name: str
    relative: str | None = None
    contents: tuple[str, ...] = ()
    state_id: int | None = field(default=None, compare=False)


@dataclass(frozen=True)
class ObjectNode:
    """An object in some states; `moves` is FOON's flag 1 (the object the motion moves)."""

    label: str
    states: tuple[State, ...] = ()
    moves: bool = False
    node_id: int | None = field(default=None, compare=False)
    # FOON-111's 2023 annotation adds a fourth number to the O line of the recipe's
    # finished dish (a dish-category code); it marks the goal node. Not compared.
    goal_mark: int | None = field(default=None, compare=False)

    def state(self, name: str) -> State | None:
        return next((s for s in self.states if s.name == name), None)

    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    @property
    def location(self) -> tuple[str, str] | None:
        """(relation, place) from an `in [x]` or `on [x]` state, if any."""
        for s in self.states:
            if s.name in ("in", "on") and s.relative:
                return s.name, s.relative
        return None

    @property
    def contents(self) -> tuple[str, ...]:
        s = self.state("contains")
        return s.contents if s else ()


@dataclass(frozen=True)
class FunctionalUnit:
    """Inputs -> motion -> outputs. `times` holds the two timestamps as written
    ("1:10", "1:11"), ("Assumed",) for `<Assumed>`, or () when there were none."""

    inputs: tuple[ObjectNode, ...]
    motion: str
    outputs: tuple[ObjectNode, ...]
    times: tuple[str, ...] = ()
    motion_id: int | None = field(default=None, compare=False)

    @property
    def motion_name(self) -> str:
        """The motion without FOON's trailing `*` and surrounding blanks."""
        return self.motion.replace("*", "").strip()


@dataclass(frozen=True)
class Subgraph:
    """One recipe's functional units, in order."""

    name: str
    units: tuple[FunctionalUnit, ...]
    comments: tuple[str, ...] = field(default=(), compare=False)
    # What the reader repaired to read the file ("path:line: what"); see domains.foon.format.
    warnings: tuple[str, ...] = field(default=(), compare=False)

    def labels(self) -> set[str]:
        """Every name the subgraph uses: object labels, `[x]` places and `{...}` contents."""
        labels: set[str] = set()
        for unit in self.units:
            for node in (*unit.inputs, *unit.outputs):
                labels.add(node.label)
                for state in node.states:
                    labels.update(state.contents)
                    if state.relative:
                        labels.add(state.relative)
        return labels
