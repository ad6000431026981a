"""The paper's proposer, as its equations read: the reference model that training runs.

Object encoder (eq. 1-2): self-attention over [ingredients ‖ recipe], the frozen text
vectors projected to the hidden width; e_tgt is the output at the recipe token.
Memory decoder (eq. 3-5), at step t with the query q_t = e_tgt + the embedding of the
subgoal chosen at t - 1 (a learned start at t = 0) + the step's position:
    h_t = LayerNorm(q_t + MHA(q_t, M_{t-1}, M_{t-1}))
    m_t = GRU(q_t, h_t)              the gate decides what of the attended memory m_t keeps
    M_t = [m_0, m_1, .., m_t]        m_0 learned
Heads (eq. 6-7), from z_t = LayerNorm(m_t): actions (multi-label over the skills), object and
target (pointers over the candidates' keys, so an unseen name can be chosen), relation, stop.
Beyond the paper (figures and the ablations behind each in docs/model.md): the GRU reads
q_t where the paper's reads e_tgt (`gate_reads_query`); the query carries the step's index
(`step_positions`); an input ingredient's pointer key carries its encoder output too; and
object records (`object_records`): when a subgoal acts on input ingredient o,
r_o = GRU_r(subgoal, r_o), and the object pointer reads every ingredient's record.

Every decoder (ours here, the baselines in learned/baselines.py) has one step interface:
`start(ctx)`, `step(ctx, state, prev, t) -> (m_t, state)` given the feedback of the subgoal
chosen at t - 1 (None at t = 0), `logits(ctx, state, m_t)`, and `record(state, object,
feedback)` once a subgoal is chosen. Decoding runs it on tables (learned/fast_decode.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields, replace

import torch
import torch.nn.functional as F
from torch import nn

from learned.batch import Inputs, Targets
from learned.objective import disguise_names, losses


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


@dataclass
class DecoderState:
    """What a decoder carries from one step to the next, batch-first; each decoder fills
    the fields it uses and leaves the others None. The `with_` methods build the next state
    directly: dataclasses.replace costs several microseconds, at every step."""

    memory_keys: torch.Tensor | None = None    # (B, heads, t + 1, H / heads) M_t through MHA's key map
    memory_values: torch.Tensor | None = None  # (B, heads, t + 1, H / heads) ... and its value map
    records: torch.Tensor | None = None        # (B, N, H) one per input ingredient; zero: untouched
    hidden: torch.Tensor | None = None         # (B, H) the RNN baseline's hidden state
    prefix: torch.Tensor | None = None         # (B, t, H) the transformer baseline's queries so far

    def with_memory(self, keys: torch.Tensor, values: torch.Tensor) -> DecoderState:
        return DecoderState(keys, values, self.records, self.hidden, self.prefix)

    def with_records(self, records: torch.Tensor) -> DecoderState:
        return DecoderState(self.memory_keys, self.memory_values, records, self.hidden, self.prefix)

    def select(self, rows: torch.Tensor) -> DecoderState:
        """The states of the hypotheses at `rows` (beam search keeps the best)."""
        chosen = {f.name: getattr(self, f.name)[rows] for f in fields(self)
                  if getattr(self, f.name) is not None}
        return replace(self, **chosen)


@dataclass
class StepLogits:
    actions: torch.Tensor   # (B, S)
    objects: torch.Tensor   # (B, C), masked to -inf
    relations: torch.Tensor  # (B, R)
    targets: torch.Tensor   # (B, C), masked to -inf
    stop: torch.Tensor      # (B,)


class ObjectEncoder(nn.Module):
    """Eq. 1-2: self-attention over the recipe name and the ingredients; no positions, so the
    ingredient order carries nothing. Returns e_tgt, every token's output, and the padding."""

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
    """MHA(q, M, M) over a memory that grows one entry a step: each entry's keys and values
    are projected once, when it is written, and kept in the decoder's state."""

    def __init__(self, hidden: int, heads: int) -> None:
        super().__init__()
        self.heads, self.width = heads, hidden // heads
        self.q, self.k, self.v = (nn.Linear(hidden, hidden) for _ in range(3))
        self.out = nn.Linear(hidden, hidden)

    def split(self, x: torch.Tensor) -> torch.Tensor:
        """(B, H) as (B, heads, 1, H / heads)."""
        return x.view(x.shape[0], 1, self.heads, self.width).transpose(1, 2)

    def write(self, keys: torch.Tensor, values: torch.Tensor,
              entry: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The memory's keys and values with `entry` (B, H) appended."""
        return (torch.cat([keys, self.split(self.k(entry))], 2),
                torch.cat([values, self.split(self.v(entry))], 2))

    def forward(self, query: torch.Tensor, keys: torch.Tensor, values: torch.Tensor) -> torch.Tensor:
        return self.attend(self.q(query), keys, values)

    def attend(self, projected: torch.Tensor, keys: torch.Tensor, values: torch.Tensor) -> torch.Tensor:
        """MHA given the query already through its projection W_q q + b_q."""
        q = self.split(projected)
        attended = F.scaled_dot_product_attention(q, keys, values)  # (B, heads, 1, H / heads)
        return self.out(attended.transpose(1, 2).reshape(q.shape[0], -1))


class Heads(nn.Module):
    """Eq. 6-7: actions, object, relation, target and stop from z = norm(m_t), for one step
    (B, H) or all steps at once (B, T, H)."""

    def __init__(self, c: ModelConfig) -> None:
        super().__init__()
        self.norm = nn.LayerNorm(c.hidden)
        self.actions = nn.Linear(c.hidden, c.skills)
        self.relations = nn.Linear(c.hidden, c.relations)
        self.stop = nn.Linear(c.hidden, 1)
        self.object_query = nn.Linear(c.hidden, c.hidden)
        self.target_query = nn.Linear(c.hidden, c.hidden)
        self.scale = 1.0 / math.sqrt(c.hidden)

    def forward(self, z: torch.Tensor, ctx: Context, record_logits: torch.Tensor | None = None) -> StepLogits:
        """`record_logits`, shaped like the object logits, is the object records' share."""
        mask = ctx.candidate_mask if z.dim() == 2 else ctx.candidate_mask.unsqueeze(1)

        def point(query: nn.Linear, keys: torch.Tensor) -> torch.Tensor:
            scores = torch.einsum("b...h,bch->b...c", query(z), keys)
            return (scores * self.scale).masked_fill(~mask, float("-inf"))

        objects = point(self.object_query, ctx.object_keys)
        if record_logits is not None:
            objects = objects + record_logits
        return StepLogits(self.actions(z), objects, self.relations(z),
                          point(self.target_query, ctx.target_keys), self.stop(z).squeeze(-1))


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

    def context(self, inputs: Inputs, fixed_keys: tuple[torch.Tensor, torch.Tensor] | None = None,
                name_keys: tuple[torch.Tensor, torch.Tensor] | None = None) -> Context:
        """The encoder's output and the pointer keys; `fixed_keys`, the fixed candidates'
        (object, target) keys where already projected: they are the same in every request;
        `name_keys`, the request's own candidates' (ingredients', then defined names')
        object_key and target_key of their names (B, own, H) where already projected: they
        depend on the name alone."""
        if self.training:
            inputs = disguise_names(inputs, self.config.name_swap, self.config.name_noise)
        e_tgt, tokens, pad = self.encoder(inputs)
        ingredients = tokens[:, 1:]
        fixed_object, fixed_target = (None, None) if fixed_keys is None else fixed_keys
        named_object, named_target = (None, None) if name_keys is None else name_keys
        return Context(e_tgt, tokens, pad, inputs.candidates, inputs.candidate_mask,
                       _keys(self.object_key, self.object_context, inputs, ingredients, fixed_object,
                             named_object),
                       _keys(self.target_key, self.target_context, inputs, ingredients, fixed_target,
                             named_target))

    def feedback(self, ctx: Context, actions: torch.Tensor, objects: torch.Tensor,
                 relations: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        """The embedding of a chosen subgoal: its action set, relation, and the frozen
        embeddings of its object and target (so an unseen name feeds back sensibly). Every
        index must be a real choice (see `gold_feedback` for padded gold steps)."""
        rows = torch.arange(ctx.candidates.shape[0], device=objects.device)
        chosen = (self.feed_object(ctx.candidates[rows, objects])
                  + self.feed_target(ctx.candidates[rows, targets]))
        return self.feed_actions(actions) + self.feed_relation(relations) + chosen

    def gold_feedback(self, ctx: Context, targets: Targets, t: int) -> torch.Tensor:
        """The feedback of the gold subgoal at step t; a padding step (IGNORE) feeds back
        choice 0, which no real step reads."""
        return self.feedback(ctx, targets.actions[:, t], targets.objects[:, t].clamp(min=0),
                             targets.relations[:, t].clamp(min=0), targets.targets[:, t].clamp(min=0))

    def query(self, ctx: Context, prev: torch.Tensor | None) -> torch.Tensor:
        """e_tgt plus the feedback of the subgoal chosen before (the learned start at t = 0)."""
        return ctx.e_tgt + (self.begin.expand_as(ctx.e_tgt) if prev is None else prev)

    def start(self, ctx: Context) -> DecoderState:
        raise NotImplementedError

    def step(self, ctx: Context, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        """m_t and the next state, given the feedback of the subgoal chosen at t - 1."""
        raise NotImplementedError

    def record(self, state: DecoderState, objects: torch.Tensor, done: torch.Tensor) -> DecoderState:
        """Note that the chosen subgoals (their feedback `done`) acted on `objects` (candidate
        indices, IGNORE for none); only a decoder that keeps object records changes state."""
        return state

    def record_logits(self, ctx: Context, state: DecoderState, z: torch.Tensor) -> torch.Tensor | None:
        """The object records' share of the object logits given z = heads.norm(m_t); None without."""
        return None

    def logits(self, ctx: Context, state: DecoderState, m: torch.Tensor) -> StepLogits:
        z = self.heads.norm(m)
        return self.heads(z, ctx, self.record_logits(ctx, state, z))

    def teacher(self, ctx: Context, targets: Targets) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        """m_t for every decode step t = 0..T, feeding back the gold subgoals, and the object
        records' share of the object logits at every step (none without records)."""
        state, outputs, shares = self.start(ctx), [], []
        for t in range(targets.stop.shape[1]):
            prev = None
            if t > 0:
                prev = self.gold_feedback(ctx, targets, t - 1)
                state = self.record(state, targets.objects[:, t - 1], prev)
            m, state = self.step(ctx, state, prev, t)
            outputs.append(m)
            share = self.record_logits(ctx, state, self.heads.norm(m))
            if share is not None:
                shares.append(share)
        return outputs, shares

    def loss(self, inputs: Inputs, targets: Targets) -> tuple[torch.Tensor, dict[str, float]]:
        ctx = self.context(inputs)
        outputs, shares = self.teacher(ctx, targets)
        share = torch.stack(shares, dim=1) if shares else None  # (B, T + 1, C)
        return losses(self.heads(self.heads.norm(torch.stack(outputs, dim=1)), ctx, share), targets)


class MemoryDecoder(Proposal):
    """What ours and Mem share: the external memory M (m_0 learned), attended by the step's
    query (eq. 3-4); subclasses say how h_t becomes m_t (`merge`) and how a record is updated."""

    keeps_records = True

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.memory0 = nn.Parameter(torch.randn(c.hidden) * 0.02)
        self.attend = IncrementalAttention(c.hidden, c.heads)
        self.attend_norm = nn.LayerNorm(c.hidden)
        # attention is blind to order; without the step's index the decoder must tell "pour
        # the milk" early from late by what the memory holds alone (docs/model.md)
        self.position = nn.Embedding(c.max_steps + 1, c.hidden) if c.step_positions else None
        if c.object_records:
            self.record_read = nn.Linear(c.hidden, c.hidden)

    def start(self, ctx: Context) -> DecoderState:
        batch, like = ctx.e_tgt.shape[0], ctx.e_tgt
        empty = like.new_zeros(batch, self.attend.heads, 0, self.attend.width)
        records = (like.new_zeros(batch, ctx.tokens.shape[1] - 1, like.shape[-1])
                   if self.config.object_records else None)
        return self.remember(DecoderState(empty, empty, records), self.memory0.expand(batch, -1))

    def step_query(self, ctx: Context, prev: torch.Tensor | None, t: int) -> torch.Tensor:
        """q_t = e_tgt + the feedback (or the start) + the step's position."""
        query = self.query(ctx, prev)
        if self.position is None:
            return query
        return query + self.position.weight[min(t, self.position.num_embeddings - 1)]

    def step(self, ctx: Context, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        q = self.step_query(ctx, prev, t)
        h = self.attend_norm(q + self.attend(q, state.memory_keys, state.memory_values))
        m = self.merge(ctx, q, h)
        return m, self.remember(state, m)

    def merge(self, ctx: Context, q: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        """m_t from the step's query and the attended memory h_t."""
        raise NotImplementedError

    def remember(self, state: DecoderState, m: torch.Tensor) -> DecoderState:
        """M_t = [M_{t-1}; m_t]."""
        keys, values = self.attend.write(state.memory_keys, state.memory_values, m)
        return state.with_memory(keys, values)

    def record(self, state: DecoderState, objects: torch.Tensor, done: torch.Tensor) -> DecoderState:
        if not self.config.object_records:
            return state
        return state.with_records(write_records(state.records, objects,
                                                lambda old: self.update_record(old, done)))

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """An ingredient's record after the subgoal `done` (its feedback) acted on it."""
        raise NotImplementedError

    def record_logits(self, ctx: Context, state: DecoderState, z: torch.Tensor) -> torch.Tensor | None:
        if not self.config.object_records:
            return None
        return read_records(self.record_read(z), self.heads.scale, state.records, ctx.candidates.shape[1])


class MemoryProposer(MemoryDecoder):
    """Ours: m_t = GRU(q_t, h_t) (eq. 5; GRU(e_tgt, h_t) without `gate_reads_query`, as the
    paper), and with `object_records` r_o = GRU_r(subgoal, r_o) for the ingredient acted on."""

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.gru = nn.GRUCell(c.hidden, c.hidden)
        if c.object_records:
            self.record_gru = nn.GRUCell(c.hidden, c.hidden)

    def merge(self, ctx: Context, q: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        return self.gru(q if self.config.gate_reads_query else ctx.e_tgt, h)

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        return self.record_gru(done, old)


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


def read_records(read: torch.Tensor, scale: float, records: torch.Tensor, candidates: int) -> torch.Tensor:
    """The object logits' share from the records, (B, C), given the record query W_r z + b_r
    (B, H): each ingredient's record against it, zero for the fixed candidates."""
    scores = (records @ read.unsqueeze(-1)).squeeze(-1) * scale
    return F.pad(scores, (0, candidates - records.shape[1]))


def _keys(project: nn.Module, context: nn.Module, inputs: Inputs, encoded: torch.Tensor,
          fixed: torch.Tensor | None = None, named: torch.Tensor | None = None) -> torch.Tensor:
    """Pointer keys: the projected frozen embedding of every candidate, plus for the input
    ingredients their object-encoder output (the names a recipe defines are no encoder
    input, so theirs is the projection alone); the fixed candidates are the same in every
    row of a batch, so they are projected once, not once per sample (or given, once per
    model), and the request's own candidates' projected names may be given (`named`,
    (B, own, H): ingredients, then defined names)."""
    n, own, batch = inputs.ingredients.shape[1], inputs.own, inputs.candidates.shape[0]
    fixed = project(inputs.candidates[0, own:]) if fixed is None else fixed
    names = project(inputs.candidates[:, :own]) if named is None else named
    keys = torch.cat([names[:, :n] + context(encoded), names[:, n:]], dim=1)
    return torch.cat([keys, fixed.unsqueeze(0).expand(batch, -1, -1)], dim=1)
