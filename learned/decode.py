"""Decoding subgoal sequences from a trained proposer: greedy and beam search.

Choices that cannot be right are masked: objects and targets outside the candidates (the
input ingredients, the fixed products and kitchen objects), action sets never seen in
training, and stopping before the first subgoal. (A target may equal the object: a switch
subgoal reads (switch, stove, on, stove).)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import torch
import torch.nn.functional as F

from domains.core import MAX_INGREDIENTS, Subgoal
from domains.errors import InvalidInputError
from learned.batch import Inputs, make_inputs
from learned.checkpoint import DEFAULT_CHECKPOINT, Checkpoint, load_checkpoint
from learned.embedding_cache import EmbeddingCache
from learned.fast_decode import FastContext, FastDecoder
from learned.model import Proposal, StepLogits


@dataclass(frozen=True)
class Candidate:
    subgoals: tuple[Subgoal, ...]
    score: float  # total log-probability


def check_request(recipe_name: object, ingredients: object, beams: object = 1,
                  max_steps: object = 60) -> None:
    """InvalidInputError, naming the input, for anything the proposer cannot take."""
    if not isinstance(recipe_name, str) or not recipe_name.strip():
        raise InvalidInputError(f"recipe name must be a non-blank string, got {recipe_name!r}")
    if isinstance(ingredients, (str, bytes)) or not isinstance(ingredients, Sequence):
        raise InvalidInputError(f"ingredients must be a list of names, got {ingredients!r}")
    if not ingredients:
        raise InvalidInputError("ingredients: the list is empty")
    if len(ingredients) > MAX_INGREDIENTS:
        raise InvalidInputError(f"ingredients: {len(ingredients)} given, at most {MAX_INGREDIENTS}")
    for item in ingredients:
        if not isinstance(item, str):
            raise InvalidInputError(f"ingredient {item!r} is not a string")
        if not item.strip():
            raise InvalidInputError(f"ingredient {item!r} is blank")
    seen = [i for n, i in enumerate(ingredients) if i in ingredients[:n]]
    if seen:
        raise InvalidInputError(f"ingredient {seen[0]!r} is given twice")
    for name, value in (("beams", beams), ("max_steps", max_steps)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise InvalidInputError(f"{name} must be a positive integer, got {value!r}")


@dataclass
class _Scores:
    """Log-probabilities of every choice at one step, for a batch of hypotheses."""

    actions: torch.Tensor    # (B, A) over the action-set vocabulary
    objects: torch.Tensor    # (B, C)
    relations: torch.Tensor  # (B, R)
    targets: torch.Tensor    # (B, C)
    stop: torch.Tensor       # (B,) log p(stop)
    go: torch.Tensor         # (B,) log p(continue)


class Proposer:
    """A trained model with its vocabularies and embeddings; `propose` is the public call."""

    def __init__(self, ckpt: Checkpoint, cache: EmbeddingCache | None = None) -> None:
        self.model: Proposal = ckpt.model.eval()
        self.vocab = ckpt.vocab
        self.encoder_name = ckpt.encoder
        self.meta = ckpt.meta
        self.cache = cache or EmbeddingCache(ckpt.encoder)
        for name, vec in ckpt.embeddings.items():
            self.cache.vectors.setdefault(name, vec)
        sets = torch.zeros(len(self.vocab.action_sets), len(self.vocab.skills))
        index = {s: i for i, s in enumerate(self.vocab.skills)}
        for a, actions in enumerate(self.vocab.action_sets):
            for skill in actions:
                sets[a, index[skill]] = 1.0
        self.action_sets = sets
        self.outside_sets = (1 - sets).T.contiguous()  # (skills, sets): 1 where a skill is not in the set
        with torch.inference_mode():  # the tables every request shares (learned/fast_decode.py)
            self.fast = FastDecoder.from_model(self.model, self.cache.embed(list(self.vocab.fixed)))

    def inputs(self, recipes: Sequence[str], ingredients: Sequence[Sequence[str]]) -> Inputs:
        return make_inputs(recipes, ingredients, self.vocab, self.cache.embed)

    def _scores(self, logits: StepLogits, t: int) -> _Scores:
        # log p(set) = sum over its skills of log sigmoid(a) and over the others of
        # log sigmoid(-a), which is log sigmoid(a) - a
        actions = F.logsigmoid(logits.actions).sum(-1, keepdim=True) - logits.actions @ self.outside_sets
        stop = F.logsigmoid(logits.stop)
        go = stop - logits.stop
        if t == 0:
            stop, go = torch.full_like(stop, float("-inf")), torch.zeros_like(go)
        return _Scores(actions, F.log_softmax(logits.objects, -1), F.log_softmax(logits.relations, -1),
                       F.log_softmax(logits.targets, -1), stop, go)

    def _feed(self, ctx: FastContext, a: torch.Tensor, o: torch.Tensor, r: torch.Tensor,
              g: torch.Tensor) -> torch.Tensor:
        return self.fast.feedback(ctx, self.action_sets[a], o, r, g)

    def _subgoal(self, names: list[str], a: int, o: int, r: int, g: int) -> Subgoal:
        return Subgoal(self.vocab.action_sets[a], names[o], self.vocab.relations[r], names[g])

    @torch.inference_mode()
    def greedy(self, inputs: Inputs, max_steps: int = 60) -> list[Candidate]:
        """The most likely choice at every step (stop when stopping beats going on), for a
        whole batch at once."""
        fast = self.fast
        ctx = fast.context(inputs)
        state, prev = fast.start(ctx), None
        batch = ctx.e_tgt.shape[0]
        plans: list[list[Subgoal]] = [[] for _ in range(batch)]
        scores, live = [0.0] * batch, [True] * batch
        for t in range(max_steps):
            m, state = fast.step(ctx, state, prev, t)
            s = self._scores(fast.logits(ctx, state, m), t)
            (ta, a), (to, o), (tr, r), (tg, g) = (x.max(-1) for x in
                                                  (s.actions, s.objects, s.relations, s.targets))
            # read back once a step and decide in Python: each small tensor operation costs
            # microseconds here, far more than its arithmetic
            odds = torch.stack([s.stop, s.go, ta + to + tr + tg], 1).tolist()
            choices = torch.stack([a, o, r, g], 1).tolist()
            for b, (stop, go, chosen) in enumerate(odds):
                if not live[b]:
                    continue
                if stop > go:
                    scores[b], live[b] = scores[b] + stop, False
                else:
                    scores[b] += go + chosen
                    plans[b].append(self._subgoal(inputs.names[b], *choices[b]))
            if not any(live):
                break
            prev = self._feed(ctx, a, o, r, g)
            state = fast.record(state, o, prev)
        return [Candidate(tuple(p), sc) for p, sc in zip(plans, scores, strict=True)]

    @torch.inference_mode()
    def beam(self, inputs: Inputs, beams: int, max_steps: int = 60) -> list[Candidate]:
        """Beam search over whole subgoals for one request (inputs of batch size 1)."""
        fast = self.fast
        root = fast.context(inputs)
        names = inputs.names[0]
        ctx, state, prev = root, fast.start(root), None
        scores = torch.zeros(1)
        plans: list[tuple[tuple[int, int, int, int], ...]] = [()]
        done: list[Candidate] = []
        for t in range(max_steps):
            m, state = fast.step(ctx, state, prev, t)
            s = self._scores(fast.logits(ctx, state, m), t)
            for b in range(len(plans)):
                if torch.isfinite(s.stop[b]):
                    done.append(Candidate(self._decode(names, plans[b]), float(scores[b] + s.stop[b])))
            k = beams
            ta, ia = s.actions.topk(min(k, s.actions.shape[1]), -1)
            to, io = s.objects.topk(min(k, int(ctx.plain.candidate_mask[0].sum())), -1)
            tr, ir = s.relations.topk(min(k, s.relations.shape[1]), -1)
            tg, ig = s.targets.topk(min(k, int(ctx.plain.candidate_mask[0].sum())), -1)
            total = (scores + s.go)[:, None, None, None, None] + ta[:, :, None, None, None] \
                + to[:, None, :, None, None] + tr[:, None, None, :, None] + tg[:, None, None, None, :]
            flat = total.reshape(-1)
            best = flat.topk(min(k, int(torch.isfinite(flat).sum())))
            done.sort(key=lambda c: -c.score)
            if not best.values.numel() or (len(done) >= k and done[k - 1].score >= best.values[0]):
                break
            shape = total.shape
            picks = _unravel(best.indices, shape)
            rows = picks[:, 0]
            a, o = ia[rows, picks[:, 1]], io[rows, picks[:, 2]]
            r, g = ir[rows, picks[:, 3]], ig[rows, picks[:, 4]]
            plans = [plans[int(p)] + ((int(a[i]), int(o[i]), int(r[i]), int(g[i])),)
                     for i, p in enumerate(rows)]
            scores = best.values
            ctx = root.repeat(len(plans))
            state = state.select(rows)
            prev = self._feed(ctx, a, o, r, g)
            state = fast.record(state, o, prev)
        else:
            done.extend(Candidate(self._decode(names, p), float(sc))
                        for p, sc in zip(plans, scores, strict=True))
        done.sort(key=lambda c: -c.score)
        return done[:beams]

    def _decode(self, names: list[str], plan: tuple[tuple[int, int, int, int], ...]) -> tuple[Subgoal, ...]:
        return tuple(self._subgoal(names, *choice) for choice in plan)

    def propose(self, recipe_name: str, ingredients: Sequence[str], beams: int = 1,
                max_steps: int = 60) -> list[Candidate]:
        """Up to `beams` candidate plans, best first, each with its log-probability;
        beams=1 is greedy decoding. Raises InvalidInputError for a bad request."""
        check_request(recipe_name, ingredients, beams, max_steps)
        return self.candidates(recipe_name, ingredients, beams, max_steps)

    def candidates(self, recipe_name: str, ingredients: Sequence[str], beams: int = 1,
                   max_steps: int = 60) -> list[Candidate]:
        """`propose` for a request its caller has checked (`check_request`)."""
        inputs = self.inputs([recipe_name], [list(ingredients)])
        return self.greedy(inputs, max_steps) if beams == 1 else self.beam(inputs, beams, max_steps)


def _unravel(flat: torch.Tensor, shape: Sequence[int]) -> torch.Tensor:
    """(n, len(shape)) coordinates of the flat indices `flat` into a tensor of `shape`.
    torch.unravel_index does the same, but its first call imports sympy (0.7 s of a cold
    `hybridplan plan`)."""
    coords = []
    for size in reversed(shape):
        coords.append(flat % size)
        flat = flat // size
    return torch.stack(coords[::-1], 1)


def load_proposer(path: Path | None = None) -> Proposer:
    """The shipped checkpoint (data/models/ours.pt) or the one at `path`."""
    return Proposer(load_checkpoint(Path(path) if path is not None else DEFAULT_CHECKPOINT))
