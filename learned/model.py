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

Every decoder shares one step interface: `start(ctx) -> state`, `step(ctx, state, prev, t)
-> (m_t, state)` given the feedback of the subgoal chosen before (a `Read`, None at t = 0),
`logits(ctx, state, m_t)`, and `record(state, object, feedback)` once a subgoal is chosen
(which only a decoder with object records uses), with states as tuples of batch-first
tensors, so greedy and beam search work for the baselines too. Decoding runs on lookup
tables that stand in for most per-step weight reads (learned/lookup.py); training on the
weights; tests hold the two to the same outputs.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Callable

import torch
import torch.nn.functional as F
from torch import nn

from learned.batch import IGNORE, Inputs, Targets
from learned.lookup import CandidateRows, Lookup, Read, SharedTables, expand_batch, read_row

State = tuple[torch.Tensor, ...]
RECORDS = 2  # where a memory decoder holds its object records in its state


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
    lookup: Lookup | None = None  # decoding only (learned/lookup.py)

    def repeat(self, rows: int) -> "Context":
        """A one-request context as `rows` rows, one per beam hypothesis: views, not copies."""
        tensors = (expand_batch(getattr(self, f), rows) for f in self.__dataclass_fields__ if f != "lookup")
        return Context(*tensors, None if self.lookup is None else self.lookup.repeat(rows))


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
    values are projected once per entry and kept in the state (the decoder's K/V cache). The
    query's projection is its decoder's reader "attend", from the lookup tables in decoding."""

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

    def forward(self, query: Read, state: State) -> torch.Tensor:
        keys, values = state
        q = self._split(query.apply("attend", self.q.weight, self.q.bias))
        attended = F.scaled_dot_product_attention(q, keys, values)  # (B, h, 1, w)
        return self.out(attended.transpose(1, 2).reshape(q.shape[0], -1))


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
        return self.read(self.norm(m), ctx, record_logits)

    def read(self, z: torch.Tensor, ctx: Context, record_logits: torch.Tensor | None = None) -> StepLogits:
        """`forward` given z = norm(m), which the object records read too."""
        mask = ctx.candidate_mask if z.dim() == 2 else ctx.candidate_mask.unsqueeze(1)

        def point(query: nn.Linear, keys: torch.Tensor) -> torch.Tensor:
            scores = torch.einsum("b...h,bch->b...c", query(z), keys)
            return (scores * self.scale).masked_fill(~mask, float("-inf"))

        if ctx.lookup is not None and z.dim() == 2:
            rows = ctx.lookup.rows
            scores = torch.baddbmm(rows.pointer_bias.flatten(1, 2), rows.pointers.flatten(1, 2), z.unsqueeze(-1))
            scores = scores.view(z.shape[0], 2, -1).masked_fill(ctx.lookup.blocked, float("-inf"))
            objects, targets = scores.unbind(1)
        else:
            objects = point(self.object_query, ctx.object_keys)
            targets = point(self.target_query, ctx.target_keys)
        if record_logits is not None:
            objects = objects + record_logits
        return StepLogits(self.actions(z), objects, self.relations(z), targets, self.stop(z).squeeze(-1))

    def pointer_rows(self, object_keys: torch.Tensor, target_keys: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The object and target keys (..., C, H) pulled through the heads' query projections,
        scaled, for decoding's tables: (..., 2, C, H) and the biases' share (..., 2, C, 1)."""
        keys = torch.stack([object_keys, target_keys], -3)
        weights = torch.stack([self.object_query.weight, self.target_query.weight])
        biases = torch.stack([self.object_query.bias, self.target_query.bias]).unsqueeze(-1)
        return keys @ weights * self.scale, keys @ biases * self.scale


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

    def context(self, inputs: Inputs, shared: SharedTables | None = None) -> Context:
        """The encoder's output and the pointer keys (the fixed candidates' from `shared`
        where given)."""
        if self.training:
            inputs = _disguise_names(inputs, self.config.name_swap, self.config.name_noise)
        e_tgt, tokens, pad = self.encoder(inputs)
        ingredients = tokens[:, 1:]
        fixed_object, fixed_target = (None, None) if shared is None else (shared.fixed_object_keys,
                                                                          shared.fixed_target_keys)
        return Context(e_tgt, tokens, pad, inputs.candidates, inputs.candidate_mask,
                       _keys(self.object_key, self.object_context, inputs, ingredients, fixed_object),
                       _keys(self.target_key, self.target_context, inputs, ingredients, fixed_target))

    def feedback(self, ctx: Context, actions: torch.Tensor, objects: torch.Tensor,
                 relations: torch.Tensor, targets: torch.Tensor) -> Read:
        """The embedding of a chosen subgoal: its action set, relation, and the frozen
        embeddings of its object and target (so an unseen name feeds back sensibly); in
        decoding, a sum of table rows that carries its readers' reads too. Every index must
        be a real choice (see `gold_feedback` for padded gold steps)."""
        rows = torch.arange(ctx.candidates.shape[0], device=objects.device)
        if ctx.lookup is not None:
            look, shared = ctx.lookup.rows, ctx.lookup.shared
            row = (look.feeds[rows, 0, objects] + look.feeds[rows, 1, targets]
                   + shared.relations[relations] + actions @ shared.skills + shared.skills_bias)
            return shared.read(row)
        chosen = self.feed_object(ctx.candidates[rows, objects]) + self.feed_target(ctx.candidates[rows, targets])
        return Read(self.feed_actions(actions) + self.feed_relation(relations) + chosen)

    def gold_feedback(self, ctx: Context, targets: Targets, t: int) -> Read:
        """The feedback of the gold subgoal at step t; a padding step (IGNORE) feeds back
        choice 0, which no real step reads."""
        return self.feedback(ctx, targets.actions[:, t], targets.objects[:, t].clamp(min=0),
                             targets.relations[:, t].clamp(min=0), targets.targets[:, t].clamp(min=0))

    def readers(self) -> dict[str, torch.Tensor]:
        """The weights of the linear maps this decoder applies to the feedback, or to its query
        (linear in the feedback), by name: decoding reads their W x from the lookup tables
        (learned/lookup.py) in place of reading W at every step. None by default."""
        return {}

    def _feeds(self, embeddings: torch.Tensor) -> torch.Tensor:
        """The feedback embeddings of candidates (..., C, D) as object and as target: (..., 2, C, H)."""
        return torch.stack([self.feed_object(embeddings), self.feed_target(embeddings)], -3)

    def shared_tables(self, fixed: torch.Tensor) -> SharedTables:
        """The lookup rows every request shares, given the fixed candidates' embeddings
        (F, D): build once per loaded model, after its weights are final."""
        readers = self.readers()
        weights = torch.cat(list(readers.values())).T.contiguous() if readers else fixed.new_zeros(self.config.hidden, 0)
        columns, at = {}, self.config.hidden
        for name, weight in readers.items():
            columns[name], at = slice(at, at + weight.shape[0]), at + weight.shape[0]
        object_keys, target_keys = self.object_key(fixed), self.target_key(fixed)
        rows = CandidateRows(*self.heads.pointer_rows(object_keys, target_keys), read_row(self._feeds(fixed), weights))
        return SharedTables(object_keys, target_keys, rows, read_row(self.feed_relation.weight, weights),
                            read_row(self.feed_actions.weight.T, weights), read_row(self.feed_actions.bias, weights),
                            read_row(self.begin, weights), None, weights, columns, self.config.hidden)

    def decoding_context(self, inputs: Inputs, shared: SharedTables | None = None) -> Context:
        """The context with its lookup tables, for step-by-step decoding; `shared` is built
        from the inputs' fixed candidates where not given."""
        n = inputs.ingredients.shape[1]
        shared = shared if shared is not None else self.shared_tables(inputs.candidates[0, n:])
        ctx = self.context(inputs, shared)
        feeds, e_tgt = _read_together(self._feeds(inputs.ingredients), ctx.e_tgt, shared.readers)
        own = CandidateRows(*self.heads.pointer_rows(ctx.object_keys[:, :n], ctx.target_keys[:, :n]), feeds)
        lookup = Lookup(own.then(shared.fixed), e_tgt, ~inputs.candidate_mask.unsqueeze(1), shared)
        return replace(ctx, lookup=lookup)

    def query(self, ctx: Context, prev: Read | None) -> torch.Tensor:
        start = self.begin.expand_as(ctx.e_tgt)
        return ctx.e_tgt + (start if prev is None else prev.vector)

    def start(self, ctx: Context) -> State:
        raise NotImplementedError

    def step(self, ctx: Context, state: State, prev: Read | None, t: int) -> tuple[torch.Tensor, State]:
        """m_t and the next state, given the feedback of the subgoal chosen at t - 1 (None at
        the first step)."""
        raise NotImplementedError

    def record(self, state: State, objects: torch.Tensor, done: Read) -> State:
        """Note that the chosen subgoals (their feedback `done`) acted on `objects` (candidate
        indices, IGNORE for none); only a decoder that keeps object records changes state."""
        return state

    def record_logits(self, ctx: Context, state: State, z: torch.Tensor) -> torch.Tensor | None:
        """What the decoder's object records add to the object logits at this step, given
        the heads' normed output z = heads.norm(m_t); None without records."""
        return None

    def logits(self, ctx: Context, state: State, m: torch.Tensor) -> StepLogits:
        z = self.heads.norm(m)
        return self.heads.read(z, ctx, self.record_logits(ctx, state, z))

    def teacher(self, ctx: Context, targets: Targets) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        """m_t for every decode step t = 0..T, feeding back the gold subgoals, and the object
        records' biases at every step (none for a decoder without records)."""
        state, outputs, biases = self.start(ctx), [], []
        for t in range(targets.stop.shape[1]):
            prev = None
            if t > 0:
                prev = self.gold_feedback(ctx, targets, t - 1)
                state = self.record(state, targets.objects[:, t - 1], prev)
            m, state = self.step(ctx, state, prev, t)
            outputs.append(m)
            bias = self.record_logits(ctx, state, self.heads.norm(m))
            if bias is not None:
                biases.append(bias)
        return outputs, biases

    def loss(self, inputs: Inputs, targets: Targets) -> tuple[torch.Tensor, dict[str, float]]:
        ctx = self.context(inputs)
        outputs, biases = self.teacher(ctx, targets)
        bias = torch.stack(biases, dim=1) if biases else None  # (B, T + 1, C)
        return _losses(self.heads(torch.stack(outputs, dim=1), ctx, bias), targets)


def _read_together(feeds: torch.Tensor, e_tgt: torch.Tensor, readers: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """read_row of the ingredients' feeds (B, 2, N, H) and of e_tgt (B, H) in one product:
    the readers' weights are the largest table, and reading them once saves a pass over it."""
    batch, roles, n, hidden = feeds.shape
    rows = read_row(torch.cat([feeds.reshape(batch, roles * n, hidden), e_tgt.unsqueeze(1)], 1), readers)
    return rows[:, :-1].reshape(batch, roles, n, -1), rows[:, -1]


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


def _keys(project: nn.Module, context: nn.Module, inputs: Inputs, encoded: torch.Tensor,
          fixed: torch.Tensor | None = None) -> torch.Tensor:
    """Pointer keys: the projected frozen embedding of every candidate, plus for the input
    ingredients their object-encoder output; the fixed candidates are the same in every row
    of a batch, so they are projected once, not once per sample (or given, once per model)."""
    n, batch = inputs.ingredients.shape[1], inputs.candidates.shape[0]
    fixed = project(inputs.candidates[0, n:]) if fixed is None else fixed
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


class MemoryDecoder(Proposal):
    """What ours and Mem share: an external memory M of one entry a step (m_0 learned),
    attended by the step's query q_t = e_tgt + the feedback (the learned start at t = 0) +
    the step's position; object records where configured. Subclasses say how the attended
    memory h_t becomes m_t.

    State: the memory's (keys, values), then the records (B, N, H), or (B, 0) without them.
    """

    keeps_records = True

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.memory0 = nn.Parameter(torch.randn(c.hidden) * 0.02)
        self.attend = IncrementalAttention(c.hidden, c.heads)
        self.attend_norm = nn.LayerNorm(c.hidden)
        self.position = step_positions(c)
        if c.object_records:
            self.record_read = nn.Linear(c.hidden, c.hidden)

    def readers(self) -> dict[str, torch.Tensor]:
        return {"attend": self.attend.q.weight}

    def record(self, state: State, objects: torch.Tensor, done: Read) -> State:
        if not self.config.object_records:
            return state
        records = write_records(state[RECORDS], objects, lambda old: self.update_record(old, done))
        return (*state[:RECORDS], records, *state[RECORDS + 1:])

    def update_record(self, old: torch.Tensor, done: Read) -> torch.Tensor:
        """An ingredient's record after the subgoal `done` acted on it."""
        raise NotImplementedError

    def record_logits(self, ctx: Context, state: State, z: torch.Tensor) -> torch.Tensor | None:
        if not self.config.object_records:
            return None
        return read_records(self.record_read, self.heads.scale, z, state[RECORDS], ctx)

    def shared_tables(self, fixed: torch.Tensor) -> SharedTables:
        shared = super().shared_tables(fixed)
        if self.position is None:
            return shared
        return replace(shared, positions=read_row(self.position.weight, shared.readers))

    def start(self, ctx: Context) -> State:
        batch = ctx.e_tgt.shape[0]
        keys, values = self.attend.append(self.attend.empty(batch, ctx.e_tgt), self.memory0.expand(batch, -1))
        return keys, values, empty_records(ctx, self.config.object_records)

    def _query(self, ctx: Context, prev: Read | None, t: int) -> Read:
        """q_t, with its reads where decoding has tables: the rows of e_tgt, of the feedback
        (or the start) and of the step's position, summed."""
        if ctx.lookup is None:
            return Read(at_step(self.position, self.query(ctx, prev), t))
        shared = ctx.lookup.shared
        row = ctx.lookup.e_tgt + (shared.begin if prev is None else prev.row)
        if shared.positions is not None:
            row = row + shared.positions[min(t, len(shared.positions) - 1)]
        return shared.read(row)

    def _attended(self, ctx: Context, state: State, prev: Read | None, t: int) -> tuple[Read, torch.Tensor]:
        """The step's query and h_t = LayerNorm(q_t + MHA(q_t, M, M))."""
        query = self._query(ctx, prev, t)
        return query, self.attend_norm(query.vector + self.attend(query, state[:2]))


class MemoryProposer(MemoryDecoder):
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

    State: the memory decoder's, then the GRU's input gates when they read e_tgt alone
    (computed once per sequence), or (B, 0).
    """

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.gru = nn.GRUCell(c.hidden, c.hidden)
        if c.object_records:
            self.record_gru = nn.GRUCell(c.hidden, c.hidden)

    def readers(self) -> dict[str, torch.Tensor]:
        readers = super().readers()
        if self.config.gate_reads_query:
            readers["gates"] = self.gru.weight_ih
        if self.config.object_records:
            readers["record"] = self.record_gru.weight_ih
        return readers

    def start(self, ctx: Context) -> State:
        batch = ctx.e_tgt.shape[0]
        if self.config.gate_reads_query:
            return (*super().start(ctx), ctx.e_tgt.new_zeros(batch, 0))
        return (*super().start(ctx), F.linear(ctx.e_tgt, self.gru.weight_ih, self.gru.bias_ih))

    def step(self, ctx: Context, state: State, prev: Read | None, t: int) -> tuple[torch.Tensor, State]:
        keys, values, records, fixed_gates = state
        query, h = self._attended(ctx, state, prev, t)
        gates = fixed_gates if fixed_gates.shape[-1] else query.apply("gates", self.gru.weight_ih, self.gru.bias_ih)
        m = gru_from_gates(gates, F.linear(h, self.gru.weight_hh, self.gru.bias_hh), h)
        return m, (*self.attend.append((keys, values), m), records, fixed_gates)

    def update_record(self, old: torch.Tensor, done: Read) -> torch.Tensor:
        cell = self.record_gru
        # an untouched record is zero, and W_hh 0 + b_hh is b_hh: no need to read W_hh
        hidden = F.linear(old, cell.weight_hh, cell.bias_hh) if old.any() else cell.bias_hh.expand(len(old), -1)
        return gru_from_gates(done.apply("record", cell.weight_ih, cell.bias_ih), hidden, old)


def gru_from_gates(gates_in: torch.Tensor, gates_hidden: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
    """nn.GRUCell(x, h) given its input gates W_ih x + b_ih and hidden gates W_hh h + b_hh,
    so that the input gates can come from the lookup tables, or once per sequence for a
    fixed x."""
    split = (2 * h.shape[-1], h.shape[-1])
    (rz_in, n_in), (rz_hidden, n_hidden) = gates_in.split(split, -1), gates_hidden.split(split, -1)
    reset, update = torch.sigmoid(rz_in + rz_hidden).chunk(2, -1)
    return torch.lerp(torch.tanh(torch.addcmul(n_in, reset, n_hidden)), h, update)  # (1 - z) n + z h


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
    rows = torch.arange(len(objects), device=objects.device)
    chosen = torch.where(ingredient, objects, 0)
    old = records[rows, chosen]
    # out of place, so the update stays differentiable; a row with no ingredient writes its old record back
    return records.index_put((rows, chosen), torch.where(ingredient.unsqueeze(-1), update(old), old))


def read_records(read: nn.Linear, scale: float, z: torch.Tensor, records: torch.Tensor,
                 ctx: Context) -> torch.Tensor:
    """The object logits' share from the records, (B, C), given the heads' normed output z:
    zero for the fixed candidates."""
    scores = (records @ read(z).unsqueeze(-1)).squeeze(-1) * scale
    return F.pad(scores, (0, ctx.candidates.shape[1] - records.shape[1]))
