"""The recipes a proposer was trained on, and the one it is asked to plan a request as.

The frozen text encoder puts a title the model never trained on anywhere in its space, and
the decoder's answer there is poor: on the project's unseen recipes the shipped model
scored 28.4% asked by their own names and 45.2% asked by the nearest authored recipe's
name, with the same ingredients (docs/results.md, "Unseen recipes asked as the nearest
known one"). So a recipe the model did not train on is asked as the authored training
recipe whose name embeds nearest: the plan's shape comes from a recipe the model knows,
its objects from the request's own ingredients and defined names.

Authored recipes are the project's own (their samples carry no reading's defined names):
they follow the kitchen's conventions, as a user's request does. FOON and pseudo readings
teach the model too, but are written in other conventions, so none is a recipe to ask as;
a request for one of them by name is planned as given, like every name trained on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch
import torch.nn.functional as F

from learned.dataset import Sample

Embed = Callable[[list[str]], torch.Tensor]  # names -> (len(names), dim) text embeddings


@dataclass(frozen=True)
class KnownRecipes:
    """`trained`: every recipe name the training split held; `authored`: those of the
    project's own recipes, the ones an unknown recipe is asked as."""

    trained: frozenset[str]
    authored: tuple[str, ...]

    def to_dict(self) -> dict:
        return {"trained": sorted(self.trained), "authored": list(self.authored)}

    @classmethod
    def from_dict(cls, d: dict) -> KnownRecipes:
        return cls(frozenset(d["trained"]), tuple(d["authored"]))

    def planned_as(self, recipes: Sequence[str], embed: Embed) -> list[str]:
        """Per recipe: itself where the model trained on it (or nothing is authored), else
        the authored recipe whose embedded name is nearest (cosine similarity)."""
        unknown = sorted({r for r in recipes if r not in self.trained})
        if not unknown or not self.authored:
            return list(recipes)
        vectors = F.normalize(embed([*unknown, *self.authored]), dim=-1)
        similarity = vectors[:len(unknown)] @ vectors[len(unknown):].T
        best = similarity.argmax(-1).tolist()
        nearest = {name: self.authored[i] for name, i in zip(unknown, best, strict=True)}
        return [nearest.get(r, r) for r in recipes]


def known_recipes(train: Sequence[Sample], init: KnownRecipes | None = None) -> KnownRecipes:
    """What a model trained on `train` knows, with what its initial weights knew (`init`,
    for a fine-tuned model: the recipes it was first trained on stay known)."""
    trained = {s.recipe for s in train}
    authored = {s.recipe for s in train if not s.defined}
    if init is not None:
        trained |= init.trained
        authored |= set(init.authored)
    return KnownRecipes(frozenset(trained), tuple(sorted(authored)))
