"""The paper's proposer: object encoder, GRU-gated external-memory decoder, pointer heads.

Object encoder: self-attention over [ingredient embeddings ‖ recipe embedding] (frozen text
vectors projected to the hidden width); e_tgt is the output at the recipe token.
Decoder (ours): h_t = MHA(q_t, M_{t-1}, M_{t-1}), m_t = GRU(q_t, h_t), M_t = [m_0..m_t],
where q_t = e_tgt + the embedding of the subgoal chosen at t-1 (the feedback) and m_0 is
learned. The GRU gate decides how much of the attended memory the new entry keeps. The
paper's GRU reads e_tgt; ours reads the step's query, e_tgt plus the feedback, so the gate
knows what was just done (`gate_reads_query`; at the shipped budget, before object
records: 96.05% on unseen ingredients and 27.0% on unseen recipes, against 95.88% and
22.6% with e_tgt).
Heads from m_t: actions (multi-label), object and target (pointers over the candidates'
frozen embeddings, so unseen names can be chosen), relation and stop.

Two additions beyond the paper, both for unseen substitutes: an input ingredient's pointer
key also carries its object-encoder output (its role in this recipe, by elimination among
the others), and training disguises ingredient embeddings (swapped with another
ingredient's, jittered), so the model learns to find a role's ingredient when its name is
unfamiliar. On the unseen-ingredient split after one epoch: 58% without them, 65% with the
jitter and linear keys alone, 88% with both. A third: the query carries a learned
embedding of the step index (`step_positions`; 94% after one epoch), as the transformer
baseline's does; the Mem baseline has it too, so the two differ only in the gate and what
it reads. A fourth, ours alone among Table I's rows: object records (`object_records`,
see MemoryProposer), a gated record per input ingredient that the object pointer reads
(at the shipped budget: 97.18% on unseen ingredients and 85.1% of whole plans exact,
against 96.05% and 77.5% without).

Every decoder shares one step interface: `start(ctx) -> state`, `step(ctx, state, query)
-> (m_t, state)`, `logits(ctx, state, m_t)`, and `record(state, object, subgoal)` once a
subgoal is chosen (which only a decoder with object records uses), with states as tuples
of batch-first tensors, so greedy and beam search work for the baselines too.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Callable

import torch
import torch.nn.functional as F
from torch import nn

from learned.batch import IGNORE, Inputs, Targets

State = tuple[torch.Tensor, ...]
RECORDS = 2  # where a decoder that keeps object records holds them in its state


@dataclass(frozen=True)
class ModelConfig:
    kind: str = "ours"
    text_dim: int = 384
    hidden: int = 512
    heads: int = 4
    encoder_layers: int = 2
    ff: int = 1024
    dropout: float = 0.1
    skills: int = 10
    relations: int = 5
    max_steps: int = 128
    name_noise: float = 0.5    # training only: noise norm relative to an ingredient embedding's norm
    name_swap: float = 0.2     # training only: chance an ingredient's embedding is another's
    step_positions: bool = True  # the memory decoders' queries carry the step's index
    gate_reads_query: bool = True  # ours: the GRU reads the step's query, not e_tgt alone
    object_records: bool = False  # ours: a GRU-gated record per input ingredient, read by the object pointer

    def to_dict(self) -> dict:
        return asdict(self)


# what the models of configs written before these fields existed had
_LEGACY = {"step_positions": False, "gate_reads_query": False, "object_records": False}


def config_from_dict(stored: dict) -> ModelConfig:
    """A stored config; a field it predates takes the value its model was trained with."""
    return ModelConfig(**{**_LEGACY, **stored})


@dataclass
class Context:
    """The encoder's output for a batch; every field is batch-first so beams can index it."""

    e_tgt: torch.Tensor          # (B, H)
    tokens: torch.Tensor         # (B, L, H) encoder outputs
    token_pad: torch.Tensor      # (B, L) True where padding
    candidates: torch.Tensor     # (B, C, D) frozen embeddings
    candidate_mask: torch.Tensor  # (B, C) True where choosable
    object_keys: torch.Tensor    # (B, C, H)
    target_keys: torch.Tensor    # (B, C, H)
    lookup: "Lookup | None" = None  # decoding only

    def select(self, index: torch.Tensor) -> "Context":
        return Context(*(None if getattr(self, f) is None else getattr(self, f)[index]
                         for f in self.__dataclass_fields__))


@dataclass
class Lookup:
    """Per-candidate tables that decoding would otherwise recompute at every step, since a
    step reads them for one choice per row. A decoding step is bound by reading weights, not
    by arithmetic, so a (C, H) table read beats an (H, H) weight read:
    - the feedback embedding of each candidate as object and as target (a linear map
      commutes with choosing a row);
    - the pointer keys pulled through the heads' query projections:
      (W z + b) . k = z . (k W) + b . k."""

    feed_object: torch.Tensor    # (B, C, H)
    feed_target: torch.Tensor    # (B, C, H)
    object_query: torch.Tensor   # (B, C, H)
    object_bias: torch.Tensor    # (B, C)
    target_query: torch.Tensor   # (B, C, H)
    target_bias: torch.Tensor    # (B, C)

    def __getitem__(self, index: torch.Tensor) -> "Lookup":
        return Lookup(*(getattr(self, f)[index] for f in self.__dataclass_fields__))


@dataclass
class StepLogits:
    actions: torch.Tensor   # (B, S)
    objects: torch.Tensor   # (B, C), masked to -inf
    relations: torch.Tensor  # (B, R)
    targets: torch.Tensor   # (B, C), masked to -inf
    stop: torch.Tensor      # (B,)


class ObjectEncoder(nn.Module):
    """Self-attention over the ingredients and the recipe name; no positions, so the
    ingredient order carries nothing."""

    def __init__(self, c: ModelConfig) -> None:
        super().__init__()
        self.project = nn.Sequential(nn.Linear(c.text_dim, c.hidden), nn.LayerNorm(c.hidden))
        self.kind = nn.Embedding(2, c.hidden)  # 0 ingredient, 1 recipe
        layer = nn.TransformerEncoderLayer(c.hidden, c.heads, c.ff, c.dropout, activation="gelu",
                                           batch_first=True, norm_first=True)
        self.layers = nn.TransformerEncoder(layer, c.encoder_layers, enable_nested_tensor=False)
        self.norm = nn.LayerNorm(c.hidden)

    def forward(self, inputs: Inputs) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        recipe = self.project(inputs.recipe).unsqueeze(1) + self.kind.weight[1]
        ingredients = self.project(inputs.ingredients) + self.kind.weight[0]
        tokens = torch.cat([recipe, ingredients], dim=1)
        pad = torch.cat([torch.zeros_like(inputs.ingredient_mask[:, :1]), ~inputs.ingredient_mask], dim=1)
        out = self.norm(self.layers(tokens, src_key_padding_mask=pad))
        return out[:, 0], out, pad


class IncrementalAttention(nn.Module):
    """Multi-head attention of one query over a memory that grows one entry a step; keys and
    values are projected once per entry and kept in the state (the decoder's K/V cache)."""

    def __init__(self, hidden: int, heads: int) -> None:
        super().__init__()
        self.heads, self.width = heads, hidden // heads
        self.q, self.k, self.v = (nn.Linear(hidden, hidden) for _ in range(3))
        self.out = nn.Linear(hidden, hidden)

    def _split(self, x: torch.Tensor) -> torch.Tensor:
        return x.view(x.shape[0], 1, self.heads, self.width).transpose(1, 2)  # (B, h, 1, w)

    def append(self, state: State, entry: torch.Tensor) -> State:
        keys, values = state
        return (torch.cat([keys, self._split(self.k(entry))], 2),
                torch.cat([values, self._split(self.v(entry))], 2))

    def empty(self, batch: int, like: torch.Tensor) -> State:
        shape = (batch, self.heads, 0, self.width)
        return like.new_zeros(shape), like.new_zeros(shape)

    def forward(self, query: torch.Tensor, state: State) -> torch.Tensor:
        keys, values = state
        q = self._split(self.q(query))
        attended = F.scaled_dot_product_attention(q, keys, values)  # (B, h, 1, w)
        return self.out(attended.transpose(1, 2).reshape(query.shape[0], -1))


class Heads(nn.Module):
    """Actions, object, relation, target and stop from the decoder's output m_t."""

    def __init__(self, c: ModelConfig) -> None:
        super().__init__()
        self.norm = nn.LayerNorm(c.hidden)
        self.actions = nn.Linear(c.hidden, c.skills)
        self.relations = nn.Linear(c.hidden, c.relations)
        self.stop = nn.Linear(c.hidden, 1)
        self.object_query = nn.Linear(c.hidden, c.hidden)
        self.target_query = nn.Linear(c.hidden, c.hidden)
        self.scale = 1.0 / math.sqrt(c.hidden)

    def forward(self, m: torch.Tensor, ctx: Context, record_logits: torch.Tensor | None = None) -> StepLogits:
        """m is (B, H) for one step or (B, T, H) for all steps at once; `record_logits`, shaped
        like the object logits, is what the decoder adds to them (its object records)."""
        z = self.norm(m)
        mask = ctx.candidate_mask if m.dim() == 2 else ctx.candidate_mask.unsqueeze(1)

        def point(query: nn.Linear, keys: torch.Tensor) -> torch.Tensor:
            scores = torch.einsum("b...h,bch->b...c", query(z), keys)
            return (scores * self.scale).masked_fill(~mask, float("-inf"))

        def point_up(table: torch.Tensor, bias: torch.Tensor) -> torch.Tensor:
            scores = torch.einsum("bh,bch->bc", z, table) + bias
            return (scores * self.scale).masked_fill(~mask, float("-inf"))

        if ctx.lookup is not None and m.dim() == 2:
            look = ctx.lookup
            objects = point_up(look.object_query, look.object_bias)
            targets = point_up(look.target_query, look.target_bias)
        else:
            objects = point(self.object_query, ctx.object_keys)
            targets = point(self.target_query, ctx.target_keys)
        if record_logits is not None:
            objects = objects + record_logits
        return StepLogits(self.actions(z), objects, self.relations(z), targets, self.stop(z).squeeze(-1))

    def lookup(self, ctx: Context, feed_object: nn.Linear, feed_target: nn.Linear) -> Lookup:
        return Lookup(feed_object(ctx.candidates), feed_target(ctx.candidates),
                      ctx.object_keys @ self.object_query.weight, ctx.object_keys @ self.object_query.bias,
                      ctx.target_keys @ self.target_query.weight, ctx.target_keys @ self.target_query.bias)


class Proposal(nn.Module):
    """Encoder, feedback embedding and heads shared by every decoder; subclasses define
    `start` and `step` (and may override `teacher` to run all steps at once)."""

    keeps_records = False  # whether the decoder can keep object records (`ModelConfig.object_records`)

    def __init__(self, c: ModelConfig) -> None:
        super().__init__()
        self.config = c
        self.encoder = ObjectEncoder(c)
        # Linear keys keep the text encoder's neighbourhoods, so a new name lands by its kin.
        self.object_key = nn.Linear(c.text_dim, c.hidden)
        self.target_key = nn.Linear(c.text_dim, c.hidden)
        # ... plus, for the input ingredients, what the object encoder made of them in context
        self.object_context = nn.Linear(c.hidden, c.hidden)
        self.target_context = nn.Linear(c.hidden, c.hidden)
        self.feed_actions = nn.Linear(c.skills, c.hidden)
        self.feed_relation = nn.Embedding(c.relations, c.hidden)
        self.feed_object = nn.Linear(c.text_dim, c.hidden)
        self.feed_target = nn.Linear(c.text_dim, c.hidden)
        self.begin = nn.Parameter(torch.randn(c.hidden) * 0.02)
        self.heads = Heads(c)

    def context(self, inputs: Inputs) -> Context:
        if self.training:
            inputs = _disguise_names(inputs, self.config.name_swap, self.config.name_noise)
        e_tgt, tokens, pad = self.encoder(inputs)
        ingredients = tokens[:, 1:]
        return Context(e_tgt, tokens, pad, inputs.candidates, inputs.candidate_mask,
                       _keys(self.object_key, self.object_context, inputs, ingredients),
                       _keys(self.target_key, self.target_context, inputs, ingredients))

    def feedback(self, ctx: Context, actions: torch.Tensor, objects: torch.Tensor,
                 relations: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        """The embedding of a chosen subgoal: its action set, relation, and the frozen
        embeddings of its object and target (so an unseen name feeds back sensibly)."""
        rows = torch.arange(ctx.candidates.shape[0], device=objects.device)
        objects, targets = objects.clamp(min=0), targets.clamp(min=0)
        if ctx.lookup is not None:
            chosen = ctx.lookup.feed_object[rows, objects] + ctx.lookup.feed_target[rows, targets]
        else:
            chosen = (self.feed_object(ctx.candidates[rows, objects])
                      + self.feed_target(ctx.candidates[rows, targets]))
        return self.feed_actions(actions) + self.feed_relation(relations.clamp(min=0)) + chosen

    def decoding_context(self, inputs: Inputs) -> Context:
        """The context with its per-candidate lookup tables, for step-by-step decoding."""
        ctx = self.context(inputs)
        return replace(ctx, lookup=self.heads.lookup(ctx, self.feed_object, self.feed_target))

    def query(self, ctx: Context, prev: torch.Tensor | None) -> torch.Tensor:
        start = self.begin.expand_as(ctx.e_tgt)
        return ctx.e_tgt + (start if prev is None else prev)

    def start(self, ctx: Context) -> State:
        raise NotImplementedError

    def step(self, ctx: Context, state: State, query: torch.Tensor, t: int) -> tuple[torch.Tensor, State]:
        raise NotImplementedError

    def record(self, state: State, objects: torch.Tensor, done: torch.Tensor) -> State:
        """Note that the chosen subgoals (embedded as `done`) acted on `objects` (candidate
        indices, IGNORE for none). A decoder that keeps object records holds them at
        state[RECORDS] and says how one is updated (`update_record`); others keep state."""
        if not self.config.object_records:
            return state
        records = write_records(state[RECORDS], objects, lambda old: self.update_record(old, done))
        return (*state[:RECORDS], records, *state[RECORDS + 1:])

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """An ingredient's record after the subgoal `done` acted on it (record keepers only)."""
        raise NotImplementedError

    def record_logits(self, ctx: Context, state: State, m: torch.Tensor) -> torch.Tensor | None:
        """What the decoder's object records add to the object logits at this step."""
        if not self.config.object_records:
            return None
        return read_records(self.record_read, self.heads, m, state[RECORDS], ctx)

    def logits(self, ctx: Context, state: State, m: torch.Tensor) -> StepLogits:
        return self.heads(m, ctx, self.record_logits(ctx, state, m))

    def teacher(self, ctx: Context, targets: Targets) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        """m_t for every decode step t = 0..T, feeding back the gold subgoals, and the object
        records' biases at every step (none for a decoder without records)."""
        state, outputs, biases = self.start(ctx), [], []
        for t in range(targets.stop.shape[1]):
            prev = None
            if t > 0:
                prev = self.feedback(ctx, targets.actions[:, t - 1], targets.objects[:, t - 1],
                                     targets.relations[:, t - 1], targets.targets[:, t - 1])
                state = self.record(state, targets.objects[:, t - 1], prev)
            m, state = self.step(ctx, state, self.query(ctx, prev), t)
            outputs.append(m)
            bias = self.record_logits(ctx, state, m)
            if bias is not None:
                biases.append(bias)
        return outputs, biases

    def loss(self, inputs: Inputs, targets: Targets) -> tuple[torch.Tensor, dict[str, float]]:
        ctx = self.context(inputs)
        outputs, biases = self.teacher(ctx, targets)
        bias = torch.stack(biases, dim=1) if biases else None  # (B, T + 1, C)
        return _losses(self.heads(torch.stack(outputs, dim=1), ctx, bias), targets)


def _disguise_names(inputs: Inputs, swap: float, noise: float) -> Inputs:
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
        flat = flat + jitter / jitter.norm(dim=-1, keepdim=True).clamp(min=1e-6) * flat.norm(dim=-1, keepdim=True) * noise
    disguised = ing.masked_scatter(mask.unsqueeze(-1), flat)
    n = ing.shape[1]
    candidates = torch.cat([disguised, inputs.candidates[:, n:]], dim=1)
    return Inputs(disguised, mask, inputs.recipe, candidates, inputs.candidate_mask, inputs.names)


def _keys(project: nn.Module, context: nn.Module, inputs: Inputs, encoded: torch.Tensor) -> torch.Tensor:
    """Pointer keys: the projected frozen embedding of every candidate, plus for the input
    ingredients their object-encoder output; the fixed candidates are the same in every row
    of a batch, so they are projected once, not once per sample."""
    n, batch = inputs.ingredients.shape[1], inputs.candidates.shape[0]
    fixed = project(inputs.candidates[0, n:])
    own = project(inputs.ingredients) + context(encoded)
    return torch.cat([own, fixed.unsqueeze(0).expand(batch, -1, -1)], dim=1)


def _pick(logits: torch.Tensor, gold: torch.Tensor) -> torch.Tensor:
    """NLL of the gold choice; masked choices stay impossible but finite for the gradient."""
    logits = logits[:, :gold.shape[1]]
    logits = logits.masked_fill(torch.isinf(logits), -1e4)
    return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), gold.reshape(-1), ignore_index=IGNORE)


def _losses(lg: StepLogits, t: Targets) -> tuple[torch.Tensor, dict[str, float]]:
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


def step_positions(c: ModelConfig) -> nn.Embedding | None:
    """A learned embedding of the step index for a memory decoder's queries: attention over
    the memory is blind to order, and without it the decoder must tell "pour the milk"
    early from "pour the milk" late by what the memory holds alone (one epoch on the
    shipped data: 87.7% on unseen ingredients without, 94.0% with)."""
    return nn.Embedding(c.max_steps + 1, c.hidden) if c.step_positions else None


def at_step(position: nn.Embedding | None, query: torch.Tensor, t: int) -> torch.Tensor:
    if position is None:
        return query
    return query + position.weight[min(t, position.num_embeddings - 1)]


class MemoryProposer(Proposal):
    """Ours: the GRU-gated external memory, and (with `object_records`) a record per input
    ingredient.

    The paper's memory holds one entry per step, so "which ingredients are done, and how
    far along its progress line is each" must be read back out of one query vector: on
    unseen ingredients, two thirds of the failed subgoals of the model without records
    (1,326 of 1,973) chose a finished ingredient again in place of the one still waiting.
    An object record keeps that per ingredient: when a subgoal acts on input ingredient o,
    r_o = GRU(subgoal, r_o), a gate like the memory's deciding what the record keeps, and
    the object pointer reads every ingredient's record (zero: untouched). Kitchen objects
    and products keep none; the failures were about ingredients.

    State: (keys, values) of the memory; the records (B, N, H), or (B, 0) without them; the
    GRU's input gates when they read e_tgt alone (computed once per sequence), or (B, 0).
    """

    keeps_records = True

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.memory0 = nn.Parameter(torch.randn(c.hidden) * 0.02)
        self.attend = IncrementalAttention(c.hidden, c.heads)
        self.attend_norm = nn.LayerNorm(c.hidden)
        self.gru = nn.GRUCell(c.hidden, c.hidden)
        self.position = step_positions(c)
        if c.object_records:
            self.record_gru = nn.GRUCell(c.hidden, c.hidden)
            self.record_read = nn.Linear(c.hidden, c.hidden)

    def start(self, ctx: Context) -> State:
        batch = ctx.e_tgt.shape[0]
        keys, values = self.attend.append(self.attend.empty(batch, ctx.e_tgt), self.memory0.expand(batch, -1))
        gates = ctx.e_tgt.new_zeros(batch, 0) if self.config.gate_reads_query else self._gates_in(ctx.e_tgt)
        return keys, values, empty_records(ctx, self.config.object_records), gates

    def _gates_in(self, x: torch.Tensor) -> torch.Tensor:
        return F.linear(x, self.gru.weight_ih, self.gru.bias_ih)

    def _gru(self, gates_in: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        """nn.GRUCell(x, h) given x's input gates, W_ih x + b_ih (same arithmetic), so that
        gates of a fixed x (e_tgt) are computed once per sequence."""
        r_i, z_i, n_i = gates_in.chunk(3, -1)
        r_h, z_h, n_h = F.linear(h, self.gru.weight_hh, self.gru.bias_hh).chunk(3, -1)
        r, z = torch.sigmoid(r_i + r_h), torch.sigmoid(z_i + z_h)
        n = torch.tanh(n_i + r * n_h)
        return (1 - z) * n + z * h

    def step(self, ctx: Context, state: State, query: torch.Tensor, t: int) -> tuple[torch.Tensor, State]:
        keys, values, records, gates = state
        query = at_step(self.position, query, t)
        h = self.attend_norm(query + self.attend(query, (keys, values)))
        m = self._gru(gates if gates.shape[-1] else self._gates_in(query), h)
        return m, (*self.attend.append((keys, values), m), records, gates)

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        return self.record_gru(done, old)


def empty_records(ctx: Context, used: bool) -> torch.Tensor:
    """A record per input ingredient (the candidates' first columns), zero: untouched; or
    (B, 0) for a decoder that keeps none."""
    batch = ctx.e_tgt.shape[0]
    if not used:
        return ctx.e_tgt.new_zeros(batch, 0)
    return ctx.e_tgt.new_zeros(batch, ctx.tokens.shape[1] - 1, ctx.e_tgt.shape[-1])


def write_records(records: torch.Tensor, objects: torch.Tensor,
                  update: Callable[[torch.Tensor], torch.Tensor]) -> torch.Tensor:
    """The records with each row's acted-on ingredient's record r replaced by update(r);
    an object that is no input ingredient (a kitchen object, a product, IGNORE) keeps none."""
    ingredient = (objects >= 0) & (objects < records.shape[1])
    if not ingredient.any():  # a step on the stove or a product: nothing to write, no update to run
        return records
    chosen = torch.where(ingredient, objects, torch.zeros_like(objects))
    old = records[torch.arange(len(chosen), device=chosen.device), chosen]
    # a one-hot write keeps the update differentiable without in-place indexing
    write = F.one_hot(chosen, records.shape[1]).to(records.dtype) * ingredient.unsqueeze(-1)
    return records + write.unsqueeze(-1) * (update(old) - old).unsqueeze(1)


def read_records(read: nn.Linear, heads: Heads, m: torch.Tensor, records: torch.Tensor,
                 ctx: Context) -> torch.Tensor:
    """The object logits' share from the records, (B, C): zero for the fixed candidates."""
    scores = torch.einsum("bh,bnh->bn", read(heads.norm(m)), records) * heads.scale
    return F.pad(scores, (0, ctx.candidates.shape[1] - records.shape[1]))
