"""What training optimises, beside the model (learned/model.py): the name disguise applied
to a batch's inputs, and the loss of every head against the gold subgoals."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch
import torch.nn.functional as F

from learned.batch import IGNORE, Inputs, Targets

if TYPE_CHECKING:
    from learned.model import StepLogits


def disguise_names(inputs: Inputs, swap: float, noise: float) -> Inputs:
    """Training-time name augmentation in embedding space, the same for an ingredient
    wherever it appears (encoder input, pointer key, feedback).

    With chance `swap` an ingredient's vector becomes another ingredient's from elsewhere
    in the batch, so the model must find a role's ingredient by elimination (the one that
    none of the recipe's other roles claims), which is what an unseen substitute needs;
    then every vector is moved by noise of `noise` times its norm, so no role hangs on one
    exact vector.
    """
    ing, mask = inputs.ingredients, inputs.ingredient_mask
    flat = ing[mask]
    if swap > 0 and len(flat) > 1:
        others = flat[torch.randint(len(flat), (len(flat),))]
        chosen = torch.rand(len(flat), 1) < swap
        flat = torch.where(chosen, others, flat)
    if noise > 0:
        jitter = torch.randn_like(flat)
        direction = jitter / jitter.norm(dim=-1, keepdim=True).clamp(min=1e-6)
        flat = flat + direction * flat.norm(dim=-1, keepdim=True) * noise
    disguised = ing.masked_scatter(mask.unsqueeze(-1), flat)
    n = ing.shape[1]
    candidates = torch.cat([disguised, inputs.candidates[:, n:]], dim=1)
    return Inputs(disguised, mask, inputs.recipe, candidates, inputs.candidate_mask, inputs.names,
                  inputs.defined)


def _pick(logits: torch.Tensor, gold: torch.Tensor) -> torch.Tensor:
    """NLL of the gold choice; masked choices stay impossible but finite for the gradient."""
    logits = logits[:, :gold.shape[1]]
    logits = logits.masked_fill(torch.isinf(logits), -1e4)
    return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), gold.reshape(-1), ignore_index=IGNORE)


def losses(lg: StepLogits, t: Targets) -> tuple[torch.Tensor, dict[str, float]]:
    mask = t.step_mask
    n = mask.sum().clamp(min=1)
    steps = mask.shape[1]
    actions = F.binary_cross_entropy_with_logits(lg.actions[:, :steps], t.actions, reduction="none").sum(-1)
    actions = (actions * mask).sum() / n
    objects, targets = _pick(lg.objects, t.objects), _pick(lg.targets, t.targets)
    relations = _pick(lg.relations, t.relations)
    stop = (F.binary_cross_entropy_with_logits(lg.stop, t.stop, reduction="none") * t.stop_mask).sum()
    stop = stop / t.stop_mask.sum().clamp(min=1)
    total = actions + objects + relations + targets + stop
    parts = {"actions": actions.item(), "object": objects.item(), "relation": relations.item(),
             "target": targets.item(), "stop": stop.item()}
    return total, parts
