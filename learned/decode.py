"""Decoding subgoal sequences from a trained proposer: greedy and beam search.

Choices that cannot be right are masked: objects and targets outside the candidates (the
input ingredients, the fixed products and kitchen objects), action sets never seen in
training, and stopping before the first subgoal. (A target may equal the object: a switch
subgoal reads (switch, stove, on, stove).)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import torch
import torch.nn.functional as F

from domains.core import MAX_INGREDIENTS, Subgoal
from domains.errors import InvalidInputError
from learned.batch import Inputs, make_inputs
from learned.checkpoint import DEFAULT_CHECKPOINT, Checkpoint, load_checkpoint
from learned.compiled_decode import CompiledSteps, best_extensions, compile_decoder
from learned.embedding_cache import EmbeddingCache
from learned.encoders import NAME_ENCODER
from learned.fast_decode import FastContext, FastDecoder
from learned.known_recipes import KnownRecipes
from learned.line_memory import LineMemory, Step, compose, unlike_titles
from learned.model import Proposal, StepLogits


@dataclass(frozen=True)
class Candidate:
    subgoals: tuple[Subgoal, ...]
    score: float  # total log-probability
    recalled: tuple[str, ...] = ()  # the objects whose lines the line memory gave, sorted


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


def check_defined(defined: object) -> None:
    """InvalidInputError, naming it, for a list of defined names that is not one."""
    if isinstance(defined, (str, bytes)) or not isinstance(defined, Sequence):
        raise InvalidInputError(f"defined names must be a list of names, got {defined!r}")
    for item in defined:
        if not isinstance(item, str) or not item.strip():
            raise InvalidInputError(f"defined name {item!r} is not a non-blank string")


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

    def __init__(self, ckpt: Checkpoint, cache: EmbeddingCache | None = None, compiled: bool = True) -> None:
        """`compiled=False` decodes on the eager fast path: a process that proposes once
        spends less on it than on scripting and warming the graph (docs/performance.md)."""
        self.model: Proposal = ckpt.model.eval()
        self.vocab = ckpt.vocab
        self.encoder_name = ckpt.encoder
        self.meta = ckpt.meta
        # what it trained on; None for a checkpoint from before the record: names as given
        self.known = KnownRecipes.from_dict(ckpt.meta["recipes"]) if "recipes" in ckpt.meta else None
        # what its training did to each object, for titles unlike all it knows; None: decoder only
        self.memory = LineMemory.from_dict(ckpt.meta["lines"]) if "lines" in ckpt.meta else None
        self.cache = cache or EmbeddingCache(ckpt.encoder)
        # the memory's names and titles compare mean-pooled, as the name resolver's do (a
        # given cache serves both)
        self.names = cache or EmbeddingCache(NAME_ENCODER)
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
            # ours' step as one compiled graph (learned/compiled_decode.py); None: eager tables
            self.compiled = compile_decoder(self.fast, sets, self.outside_sets) if compiled else None

    def inputs(self, recipes: Sequence[str], ingredients: Sequence[Sequence[str]],
               defined: Sequence[Sequence[str]] | None = None) -> Inputs:
        """`defined`: per request, the names its recipe defines (products, places), choosable
        beside the ingredients and the fixed candidates. A recipe the model did not train
        on is asked as the nearest authored one (`planned_as`)."""
        return make_inputs(self.planned_as(recipes), ingredients, self.vocab, self.cache.embed, defined)

    def planned_as(self, recipes: Sequence[str]) -> list[str]:
        """The recipe each request is asked as: itself where the model trained on it, else
        the authored training recipe whose name embeds nearest (learned/known_recipes.py)."""
        return list(recipes) if self.known is None else self.known.planned_as(recipes, self.cache.embed)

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
        whole batch at once: on the compiled graph where the model has one."""
        if self.compiled is None:
            return self.greedy_eager(inputs, max_steps)
        odds, choices = self.compiled.greedy(self.fast.context(inputs), max_steps)
        plans: list[list[Subgoal]] = [[] for _ in odds]
        scores = [0.0] * len(odds)
        for b, (row_odds, row_choices) in enumerate(zip(odds, choices, strict=True)):
            for (stop, go, *chosen), choice in zip(row_odds, row_choices, strict=True):
                if stop > go:
                    scores[b] += stop
                    break
                scores[b] += go + sum(chosen)
                plans[b].append(self._subgoal(inputs.names[b], *choice))
        return [Candidate(tuple(p), sc) for p, sc in zip(plans, scores, strict=True)]

    @torch.inference_mode()
    def greedy_eager(self, inputs: Inputs, max_steps: int = 60) -> list[Candidate]:
        """`greedy` on the eager fast path (learned/fast_decode.py), a step at a time."""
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
        """Beam search over whole subgoals for one request (inputs of batch size 1), on the
        compiled graph where the model has one."""
        root = self.fast.context(inputs)
        steps = EagerSteps(self, root) if self.compiled is None else self.compiled.steps(root, max_steps)
        return self._beam(steps, inputs.names[0], int(root.plain.candidate_mask[0].sum()), beams, max_steps)

    def beam_eager(self, inputs: Inputs, beams: int, max_steps: int = 60) -> list[Candidate]:
        """`beam` on the eager fast path (learned/fast_decode.py)."""
        with torch.inference_mode():
            root = self.fast.context(inputs)
            choosable = int(root.plain.candidate_mask[0].sum())
            return self._beam(EagerSteps(self, root), inputs.names[0], choosable, beams, max_steps)

    def _beam(self, steps: EagerSteps | CompiledSteps, names: list[str], choosable: int, beams: int,
              max_steps: int) -> list[Candidate]:
        scores = torch.zeros(1)
        plans: list[tuple[tuple[int, int, int, int], ...]] = [()]
        done: list[tuple[float, tuple[tuple[int, int, int, int], ...]]] = []  # ended plans, undecoded
        for t in range(max_steps):
            sets, objects, relations, targets, stop, go = steps.scores(t)
            done.extend((ended, plan) for plan, ended in zip(plans, (scores + stop).tolist(), strict=True)
                        if math.isfinite(ended))
            best, rows, a, o, r, g = steps.extend(sets, objects, relations, targets, go, scores, beams,
                                                  choosable)
            done.sort(key=lambda c: -c[0])
            if not best.numel() or (len(done) >= beams and done[beams - 1][0] >= best[0]):
                break
            plans = [plans[p] + (tuple(choice),) for p, choice in
                     zip(rows.tolist(), torch.stack([a, o, r, g], 1).tolist(), strict=True)]
            scores = best
            steps.advance(rows, a, o, r, g)
        else:
            done.extend(zip(scores.tolist(), plans, strict=True))
        done.sort(key=lambda c: -c[0])
        return [Candidate(self._decode(names, plan), score) for score, plan in done[:beams]]

    def _decode(self, names: list[str], plan: tuple[tuple[int, int, int, int], ...]) -> tuple[Subgoal, ...]:
        return tuple(self._subgoal(names, *choice) for choice in plan)

    def propose(self, recipe_name: str, ingredients: Sequence[str], beams: int = 1,
                max_steps: int = 60, defined: Sequence[str] = ()) -> list[Candidate]:
        """Up to `beams` candidate plans, best first, each with its log-probability;
        beams=1 is greedy decoding. `defined`: names the recipe itself defines (its products
        and places, "tortilla wrap"), choosable beside the ingredients and the fixed
        candidates. Raises InvalidInputError for a bad request."""
        check_request(recipe_name, ingredients, beams, max_steps)
        check_defined(defined)
        return self.candidates(recipe_name, ingredients, beams, max_steps, defined)

    def candidates(self, recipe_name: str, ingredients: Sequence[str], beams: int = 1,
                   max_steps: int = 60, defined: Sequence[str] = ()) -> list[Candidate]:
        """`propose` for a request its caller has checked (`check_request`)."""
        inputs = self.inputs([recipe_name], [list(ingredients)], [list(defined)])
        decoded = self.greedy(inputs, max_steps) if beams == 1 else self.beam(inputs, beams, max_steps)
        recalled = self.recalled([recipe_name], [ingredients], [defined])[0]
        objects = tuple(sorted(recalled))
        return _distinct([Candidate(compose(c.subgoals, recalled), c.score, objects) for c in decoded])

    def recalled(self, recipes: Sequence[str], ingredients: Sequence[Sequence[str]],
                 defined: Sequence[Sequence[str]]) -> list[dict[str, list[Step]]]:
        """Per request, the line memory's lines for its own objects (ingredients, defined
        names) where its title is unlike every trained title; {} elsewhere, and always for a
        model without a memory (learned/line_memory.py)."""
        if self.memory is None or self.known is None:
            return [{} for _ in recipes]
        unlike = unlike_titles(recipes, self.known.trained, self.names.embed)
        memory, fixed, embed = self.memory, self.vocab.fixed, self.names.embed
        return [memory.recall(sorted({*own, *made}), {*own, *made, *fixed}, embed) if far else {}
                for far, own, made in zip(unlike, ingredients, defined, strict=True)]


class EagerSteps:
    """Beam search's hypotheses on the eager fast path: `scores` runs a step of every
    hypothesis, `advance` keeps the chosen ones and feeds their subgoals back."""

    def __init__(self, proposer: Proposer, root: FastContext) -> None:
        self.proposer, self.fast, self.root = proposer, proposer.fast, root
        self.ctx, self.state = root, proposer.fast.start(root)
        self.prev: torch.Tensor | None = None

    def scores(self, t: int) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor,
                                      torch.Tensor]:
        m, self.state = self.fast.step(self.ctx, self.state, self.prev, t)
        s = self.proposer._scores(self.fast.logits(self.ctx, self.state, m), t)
        return s.actions, s.objects, s.relations, s.targets, s.stop, s.go

    @staticmethod
    def extend(*args: torch.Tensor | int) -> tuple[torch.Tensor, ...]:
        return best_extensions(*args)  # type: ignore[arg-type]

    def advance(self, rows: torch.Tensor, a: torch.Tensor, o: torch.Tensor, r: torch.Tensor,
                g: torch.Tensor) -> None:
        self.ctx = self.root.repeat(len(rows))
        self.state = self.state.select(rows)
        self.prev = self.proposer._feed(self.ctx, a, o, r, g)
        self.state = self.fast.record(self.state, o, self.prev)


def _distinct(candidates: list[Candidate]) -> list[Candidate]:
    """The first of candidates whose plans the line memory made the same."""
    seen: set[tuple[Subgoal, ...]] = set()
    kept = []
    for c in candidates:
        if c.subgoals not in seen:
            seen.add(c.subgoals)
            kept.append(c)
    return kept


def load_proposer(path: Path | None = None, compiled: bool = True) -> Proposer:
    """The shipped checkpoint (data/models/ours.pt) or the one at `path`; `compiled`, as Proposer's."""
    checkpoint = load_checkpoint(Path(path) if path is not None else DEFAULT_CHECKPOINT)
    return Proposer(checkpoint, compiled=compiled)
