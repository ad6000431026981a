"""Match free-text names to the knowledge base in the text encoder's space."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import torch

from learned.embedding_cache import EmbeddingCache
from learned.encoders import NAME_ENCODER, TextEncoder

# Below this cosine similarity a recipe title resembles nothing we know.
MIN_RECIPE_SIMILARITY = 0.45
RESOLVER_ENCODER = NAME_ENCODER


@dataclass(frozen=True)
class Match:
    name: str
    similarity: float

    def to_dict(self) -> dict:
        return {"name": self.name, "similarity": round(self.similarity, 3)}


@dataclass(frozen=True)
class Resolution:
    """How a request's names were matched to the knowledge base; empty when every name
    was known and every recipe ingredient at hand."""

    recipe: Match | None = None  # the nearest known recipe, when the name is not one
    stand_ins: dict[str, str] = field(default_factory=dict)  # given ingredient -> the recipe's it replaces
    omitted: tuple[str, ...] = ()  # recipe ingredients not at hand, left out
    typed_by: dict[str, Match] = field(default_factory=dict)  # name outside the catalogue -> nearest entry
    # given ingredient kept as an extra -> why it is no stand-in for the left-out one it resembles
    not_stand_ins: dict[str, str] = field(default_factory=dict)
    # given ingredients the recipe has no role for: no step uses them, and the plan is made
    # without them (an egg is not put on the banana pudding's bananas)
    unused: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        """The report's `resolved` object: only the kinds of matching that happened."""
        data: dict = {}
        if self.recipe is not None:
            data["recipe"] = self.recipe.to_dict()
        if self.stand_ins:
            data["stand_ins"] = dict(self.stand_ins)
        if self.omitted:
            data["omitted"] = list(self.omitted)
        if self.typed_by:
            data["typed_by"] = {name: match.to_dict() for name, match in self.typed_by.items()}
        if self.not_stand_ins:
            data["not_stand_ins"] = dict(self.not_stand_ins)
        if self.unused:
            data["unused"] = list(self.unused)
        return data


class NameResolver:
    """Nearest names by cosine similarity of mean-pooled MiniLM embeddings (mean pooling
    is what the model was trained for, so it ranks names better than the CLS token).
    By default the catalogue's and the titles' vectors come shipped with the model and a
    new name's are cached on disk (`learned.embedding_cache`), so MiniLM starts only for a
    name never seen on this machine; a given `encoder` is used as it is, cached in memory."""

    def __init__(self, encoder: TextEncoder | None = None) -> None:
        if encoder is None:
            self.cache = EmbeddingCache(RESOLVER_ENCODER)
        else:
            self.cache = EmbeddingCache(encoder.name, root=None, factory=lambda _: encoder, shipped=None)
        self._vectors: dict[str, torch.Tensor] = {}  # phrase -> unit vector, normalised once

    def similarities(self, phrases: Sequence[str], choices: Sequence[str]) -> torch.Tensor:
        return self._unit(phrases) @ self._unit(choices).T

    def _unit(self, phrases: Sequence[str]) -> torch.Tensor:
        """Unit vectors of `phrases`."""
        new = list(dict.fromkeys(p for p in phrases if p not in self._vectors))
        if new:
            encoded = torch.nn.functional.normalize(self.cache.embed(new), dim=-1)
            self._vectors.update(zip(new, encoded, strict=True))
        return torch.stack([self._vectors[p] for p in phrases])

    def nearest(self, phrase: str, choices: Sequence[str]) -> Match:
        scores = self.similarities([phrase], choices)[0]
        best = int(scores.argmax())
        return Match(choices[best], float(scores[best]))

    def pair(self, given: Sequence[str], slots: Sequence[str]) -> dict[str, Match]:
        """Greedily pair each given name with a distinct slot, most similar pairs first."""
        if not given or not slots:
            return {}
        scores = self.similarities(given, slots)
        pairs = sorted(((float(scores[i, j]), i, j) for i in range(len(given)) for j in range(len(slots))),
                       reverse=True)
        used_given: set[int] = set()
        used_slots: set[int] = set()
        result = {}
        for score, i, j in pairs:
            if i in used_given or j in used_slots:
                continue
            used_given.add(i)
            used_slots.add(j)
            result[given[i]] = Match(slots[j], score)
        return result
