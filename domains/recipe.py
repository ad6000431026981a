"""A recipe: a FOON subgraph with the facts the planner and the proposer need from it."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from domains.core import Subgoal
from domains.foon.model import Subgraph
from domains.foon.reading import Reading, read

TRAIN = "train"
UNSEEN = "unseen"


@dataclass(frozen=True)
class Recipe:
    """`split` is "train" (may be trained on) or "unseen" (reserved for evaluation)."""

    name: str
    subgraph: Subgraph
    split: str = TRAIN
    category: str = ""

    @cached_property
    def reading(self) -> Reading:
        """The subgraph read once (places resolved, kinds, products, initial places): what
        the gold subgoals and the planning world are both built from."""
        return read(self.subgraph)

    @cached_property
    def subgoals(self) -> tuple[Subgoal, ...]:
        """The gold subgoal sequence derived from the subgraph."""
        from domains.foon.subgoals import derive_subgoals

        return tuple(derive_subgoals(self.reading))

    @cached_property
    def ingredients(self) -> tuple[str, ...]:
        """Raw ingredients, in the order the recipe first names them."""
        from domains.foon.graph import ingredients

        return tuple(ingredients(self.subgraph))
