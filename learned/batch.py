"""Turning samples into tensors: embeddings of the names, candidate sets, step targets.

The object and target of a subgoal are pointers into a per-sample candidate list: the
sample's own ingredients first, then the names its recipe defines (a FOON recipe's
products and places, "tortilla wrap"; none for a plain request), then the fixed candidates
(kitchen objects, products, packages) that are not already among them. Keeping the frozen
embeddings as the candidates' keys is what lets the model choose a name it never trained on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch

from domains.core import Subgoal
from learned.dataset import Sample, Vocab

IGNORE = -100
Embed = Callable[[Sequence[str]], torch.Tensor]


@dataclass
class Inputs:
    """What the encoder sees: (B, N, D) ingredient embeddings with mask, (B, D) recipe
    embeddings, and (B, C, D) candidate embeddings with mask (C = N + E + fixed, E the
    most names a row's recipe defines, `defined`)."""

    ingredients: torch.Tensor
    ingredient_mask: torch.Tensor
    recipe: torch.Tensor
    candidates: torch.Tensor
    candidate_mask: torch.Tensor
    names: list[list[str]]
    defined: int = 0

    @property
    def own(self) -> int:
        """How many candidates each request brings (N + E); the fixed ones follow."""
        return self.ingredients.shape[1] + self.defined

    def to_dtype(self, dtype: torch.dtype) -> Inputs:
        return Inputs(self.ingredients.to(dtype), self.ingredient_mask, self.recipe.to(dtype),
                      self.candidates.to(dtype), self.candidate_mask, self.names, self.defined)


@dataclass
class Targets:
    """Step targets, (B, T) for subgoal steps and (B, T + 1) for stop; T + 1 decode steps."""

    actions: torch.Tensor      # (B, T, S) float multi-hot
    objects: torch.Tensor      # (B, T) long candidate index or IGNORE
    relations: torch.Tensor    # (B, T) long or IGNORE
    targets: torch.Tensor      # (B, T) long candidate index or IGNORE
    step_mask: torch.Tensor    # (B, T) bool: a real subgoal
    stop: torch.Tensor         # (B, T + 1) float: 1 at the step after the last subgoal
    stop_mask: torch.Tensor    # (B, T + 1) bool


def make_inputs(recipes: Sequence[str], ingredients: Sequence[Sequence[str]], vocab: Vocab,
                embed: Embed, defined: Sequence[Sequence[str]] | None = None) -> Inputs:
    """`defined`: per row, the names its recipe defines; those among the row's ingredients
    or the fixed candidates are left out, as they are choosable already."""
    batch = len(recipes)
    n = max(len(i) for i in ingredients)
    fixed = list(vocab.fixed)
    known = set(fixed)
    extra = [[d for d in dict.fromkeys(row) if d not in known and d not in set(items)]
             for row, items in zip(defined or [()] * batch, ingredients, strict=True)]
    e = max((len(x) for x in extra), default=0)
    fixed_emb = embed(fixed)
    dim = fixed_emb.shape[-1]
    ing = torch.zeros(batch, n, dim)
    ing_mask = torch.zeros(batch, n, dtype=torch.bool)
    own_extra = torch.zeros(batch, e, dim)
    cand_mask = torch.zeros(batch, n + e + len(fixed), dtype=torch.bool)
    names: list[list[str]] = []
    for b, (items, more) in enumerate(zip(ingredients, extra, strict=True)):
        items = list(items)
        ing[b, :len(items)] = embed(items)
        ing_mask[b, :len(items)] = True
        cand_mask[b, :len(items)] = True
        if more:
            own_extra[b, :len(more)] = embed(more)
            cand_mask[b, n:n + len(more)] = True
        own = set(items)
        cand_mask[b, n + e:] = torch.tensor([f not in own for f in fixed], dtype=torch.bool)
        names.append(items + [""] * (n - len(items)) + more + [""] * (e - len(more)) + fixed)
    candidates = torch.cat([ing, own_extra, fixed_emb.unsqueeze(0).expand(batch, -1, -1)], dim=1)
    return Inputs(ing, ing_mask, embed(list(recipes)), candidates, cand_mask, names, e)


def _index(names: list[str], mask: torch.Tensor, name: str) -> int:
    for i, candidate in enumerate(names):
        if candidate == name and bool(mask[i]):
            return i
    return IGNORE


def make_targets(subgoals: Sequence[Sequence[Subgoal]], inputs: Inputs, vocab: Vocab) -> Targets:
    batch, steps = len(subgoals), max(len(s) for s in subgoals)
    skill = {s: i for i, s in enumerate(vocab.skills)}
    relation = {r: i for i, r in enumerate(vocab.relations)}
    t = Targets(torch.zeros(batch, steps, len(vocab.skills)),
                torch.full((batch, steps), IGNORE), torch.full((batch, steps), IGNORE),
                torch.full((batch, steps), IGNORE), torch.zeros(batch, steps, dtype=torch.bool),
                torch.zeros(batch, steps + 1), torch.zeros(batch, steps + 1, dtype=torch.bool))
    for b, plan in enumerate(subgoals):
        for k, sg in enumerate(plan):
            for a in sg.actions:
                t.actions[b, k, skill[a]] = 1.0
            t.objects[b, k] = _index(inputs.names[b], inputs.candidate_mask[b], sg.object)
            t.targets[b, k] = _index(inputs.names[b], inputs.candidate_mask[b], sg.target)
            t.relations[b, k] = relation.get(sg.relation, IGNORE)
            t.step_mask[b, k] = True
        t.stop[b, len(plan)] = 1.0
        t.stop_mask[b, :len(plan) + 1] = True
    return t


def collate(samples: Sequence[Sample], vocab: Vocab, embed: Embed) -> tuple[Inputs, Targets]:
    inputs = make_inputs([s.recipe for s in samples], [s.ingredients for s in samples], vocab, embed,
                         [s.defined for s in samples])
    return inputs, make_targets([s.subgoals for s in samples], inputs, vocab)
