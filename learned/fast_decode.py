"""Fast decoding: a trained model's steps with most per-step weight reads replaced by table rows.

A decoding step on the CPU is bound by reading weights, not by arithmetic: a linear map of
one (1, H) vector reads its whole (out, H) matrix. Where a step's input is a chosen
subgoal, the map can instead be read from a table with a row per possible choice, because
a linear map commutes with choosing a row:
- the feedback (the chosen subgoal's embedding) is a sum of rows, one per part: its
  action set's skills, its relation, its object and its target;
- what the decoder's readers (the linear maps it applies to the feedback, or to its query,
  which is e_tgt plus the feedback plus the step's position) make of the feedback is then
  the sum of the same rows' reads, W x without the bias;
- a pointer head's score against a candidate's key k: (W z + b) . k = z . (k W) + b . k.

A row is (B, H + P): the vector in its first H columns, then each reader's W x in the
columns `SharedTables.columns` names. The fixed candidates (kitchen objects, products) are
the same in every request, so their rows, and those of the relations, skills, step
positions and the first step's start, are built once per loaded model (`SharedTables`); a
request builds its ingredients' rows alone. `FastDecoder.from_model(model, fixed)` wraps a
model of any kind; ours and Mem get their memory steps from the tables, the other kinds
their feedback and pointers alone. tests/test_learned_model.py holds every kind's fast
path to its reference model (learned/model.py).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import torch
import torch.nn.functional as F

from learned.baselines import UngatedMemoryProposer
from learned.batch import Inputs
from learned.model import (
    Context,
    DecoderState,
    MemoryDecoder,
    MemoryProposer,
    Proposal,
    StepLogits,
    write_records,
)


def read_row(x: torch.Tensor, readers: torch.Tensor) -> torch.Tensor:
    """x (..., H) followed by what each reader makes of it, without biases: (..., H + P),
    given the readers' weights stacked and transposed, (H, P)."""
    return torch.cat([x, x @ readers], -1) if readers.shape[1] else x


def expand_batch(x: torch.Tensor, rows: int) -> torch.Tensor:
    """A batch-first tensor of one row as `rows` rows, a view."""
    return x.expand(rows, *x.shape[1:])


def gru_from_gates(gates_in: torch.Tensor, gates_hidden: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
    """nn.GRUCell(x, h) given its input gates W_ih x + b_ih and hidden gates W_hh h + b_hh,
    so that the input gates can come from the tables, or once per request for a fixed x."""
    split = (2 * h.shape[-1], h.shape[-1])
    (rz_in, n_in), (rz_hidden, n_hidden) = gates_in.split(split, -1), gates_hidden.split(split, -1)
    reset, update = torch.sigmoid(rz_in + rz_hidden).chunk(2, -1)
    return torch.lerp(torch.tanh(torch.addcmul(n_in, reset, n_hidden)), h, update)  # (1 - z) n + z h


@dataclass
class CandidateRows:
    """Per-candidate rows, the candidates along the second-last dimension and the two roles
    (object, target) before them: the pointer heads' keys pulled through their query
    projections (scaled), and each candidate's feedback row in either role."""

    pointers: torch.Tensor       # (..., 2, C, H)
    pointer_bias: torch.Tensor   # (..., 2, C, 1)
    feeds: torch.Tensor          # (..., 2, C, H + P)

    def then(self, fixed: CandidateRows) -> CandidateRows:
        """These rows, the input ingredients' (B, ..., N, ·), followed in every row of the
        batch by the fixed candidates' (..., F, ·), as the candidate lists order them."""
        def join(own: torch.Tensor, shared: torch.Tensor) -> torch.Tensor:
            return torch.cat([own, shared.expand(*own.shape[:-2], *shared.shape[-2:])], -2)
        return CandidateRows(*(join(getattr(self, f.name), getattr(fixed, f.name)) for f in fields(self)))

    def repeat(self, rows: int) -> CandidateRows:
        return CandidateRows(*(expand_batch(getattr(self, f.name), rows) for f in fields(self)))


@dataclass
class SharedTables:
    """The rows every request shares, built once per loaded model."""

    fixed_keys: tuple[torch.Tensor, torch.Tensor]  # (F, H) each: the fixed candidates' object and target keys
    fixed: CandidateRows             # (F, ·)
    relations: torch.Tensor          # (R, H + P) each relation's feedback row
    skills: torch.Tensor             # (S, H + P) each skill's share of an action set's row
    skills_bias: torch.Tensor        # (H + P,) the action-set embedding's bias, read
    begin: torch.Tensor              # (H + P,) the first step's start, in place of a feedback
    positions: torch.Tensor | None   # (T + 1, H + P) the step positions, for decoders with them
    readers: torch.Tensor            # (H, P) the readers' weights, stacked and transposed
    columns: dict[str, slice]        # each reader's columns


@dataclass
class FastContext:
    """A request's context and its tables: its candidates' rows (B, ..., C, ·), e_tgt's row
    (B, H + P), the candidates no pointer may choose (B, 1, C), and for ours when its gate
    reads e_tgt alone the GRU's input gates of e_tgt (B, 3H), the same at every step."""

    plain: Context
    rows: CandidateRows
    e_tgt: torch.Tensor
    blocked: torch.Tensor
    gates: torch.Tensor | None = None

    def repeat(self, rows: int) -> FastContext:
        """A one-request context as `rows` rows, one per beam hypothesis: views, not copies."""
        plain = Context(*(expand_batch(getattr(self.plain, f.name), rows) for f in fields(self.plain)))
        gates = None if self.gates is None else expand_batch(self.gates, rows)
        return FastContext(plain, self.rows.repeat(rows), expand_batch(self.e_tgt, rows),
                           expand_batch(self.blocked, rows), gates)


class NameRows:
    """What the fast path makes of an input ingredient's name alone, kept per name (at most
    `limit` names, the oldest dropped first): its feedback rows as object and as target,
    read (2, H + P), and its object and target keys' share from the name (2, H). A request
    then computes only what its encoder makes of its ingredients together. Each name's rows
    are computed alone, so a name has the same rows in whatever request it comes."""

    def __init__(self, model: Proposal, readers: torch.Tensor, limit: int = 512) -> None:
        self.model, self.readers, self.limit = model, readers, limit
        self.rows: dict[bytes, tuple[torch.Tensor, torch.Tensor]] = {}

    def __call__(self, embeddings: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The rows of ingredients (B, N, D): feedback rows (B, 2, N, H + P), keys (B, 2, N, H)."""
        batch, n, _ = embeddings.shape
        found = [self.row(vector) for vector in embeddings.reshape(batch * n, -1)]
        def batched(rows: list[torch.Tensor]) -> torch.Tensor:  # (B N, 2, ·) as (B, 2, N, ·)
            return torch.stack(rows).view(batch, n, 2, -1).transpose(1, 2)
        return batched([f for f, _ in found]), batched([k for _, k in found])

    def row(self, vector: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """One name's rows, given its frozen embedding (D,), which identifies it."""
        key = vector.numpy().tobytes()
        found = self.rows.get(key)
        if found is None:
            if len(self.rows) >= self.limit:
                del self.rows[next(iter(self.rows))]
            model, one = self.model, vector.unsqueeze(0)
            with torch.no_grad():  # kept across requests: no autograd history with them
                found = (read_row(_feeds(model, one), self.readers).squeeze(1),
                         torch.cat([model.object_key(one), model.target_key(one)]))
            self.rows[key] = found
        return found


class FastDecoder:
    """A model's decoding steps on the tables: the feedback and the pointer heads from rows,
    the rest from the model itself (`FastMemoryDecoder` reads more from the tables)."""

    def __init__(self, model: Proposal, shared: SharedTables) -> None:
        self.model, self.shared, self.hidden = model, shared, model.config.hidden
        self.names = NameRows(model, shared.readers)

    @classmethod
    def from_model(cls, model: Proposal, fixed: torch.Tensor) -> FastDecoder:
        """The fast path of `model` given the fixed candidates' embeddings (F, D): build it
        after the weights are final, as its tables copy what they make of them."""
        kind = _FAST_DECODERS.get(type(model), FastDecoder)
        return kind(model, kind.shared_tables(model, fixed))

    @staticmethod
    def readers(model: Proposal) -> dict[str, torch.Tensor]:
        """The weights of the linear maps the fast step reads from rows, by name."""
        return {}

    @classmethod
    def shared_tables(cls, model: Proposal, fixed: torch.Tensor) -> SharedTables:
        readers = cls.readers(model)
        hidden = model.config.hidden
        weights = torch.cat(list(readers.values())).T.contiguous() if readers else fixed.new_zeros(hidden, 0)
        columns, at = {}, hidden
        for name, weight in readers.items():
            columns[name], at = slice(at, at + weight.shape[0]), at + weight.shape[0]
        keys = model.object_key(fixed), model.target_key(fixed)
        rows = CandidateRows(*_pointer_rows(model, *keys), read_row(_feeds(model, fixed), weights))
        return SharedTables(keys, rows, read_row(model.feed_relation.weight, weights),
                            read_row(model.feed_actions.weight.T, weights),
                            read_row(model.feed_actions.bias, weights),
                            read_row(model.begin, weights), None, weights, columns)

    def context(self, inputs: Inputs) -> FastContext:
        n, shared = inputs.own, self.shared  # the request's own candidates: ingredients, defined names
        feeds, named = self.names(inputs.candidates[:, :n])
        ctx = self.model.context(inputs, shared.fixed_keys, (named[:, 0], named[:, 1]))
        own = CandidateRows(*_pointer_rows(self.model, ctx.object_keys[:, :n], ctx.target_keys[:, :n]), feeds)
        return FastContext(ctx, own.then(shared.fixed), read_row(ctx.e_tgt, shared.readers),
                           ~inputs.candidate_mask.unsqueeze(1))

    def vector(self, row: torch.Tensor) -> torch.Tensor:
        return row[:, :self.hidden]

    def read(self, row: torch.Tensor, reader: str, bias: torch.Tensor) -> torch.Tensor:
        """reader's W x + b for the row's vector x."""
        return row[:, self.shared.columns[reader]] + bias

    def start(self, fctx: FastContext) -> DecoderState:
        return self.model.start(fctx.plain)

    def step(self, fctx: FastContext, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        """The model's step, given the feedback row of the subgoal chosen at t - 1."""
        return self.model.step(fctx.plain, state, None if prev is None else self.vector(prev), t)

    def record(self, state: DecoderState, objects: torch.Tensor, done: torch.Tensor) -> DecoderState:
        return self.model.record(state, objects, self.vector(done))

    def logits(self, fctx: FastContext, state: DecoderState, m: torch.Tensor) -> StepLogits:
        heads = self.model.heads
        z = heads.norm(m)
        rows = fctx.rows
        scores = torch.baddbmm(rows.pointer_bias.flatten(1, 2), rows.pointers.flatten(1, 2), z.unsqueeze(-1))
        scores = scores.view(z.shape[0], 2, -1).masked_fill(fctx.blocked, float("-inf"))
        objects, targets = scores.unbind(1)
        records = self.model.record_logits(fctx.plain, state, z)
        if records is not None:
            objects = objects + records
        return StepLogits(heads.actions(z), objects, heads.relations(z), targets, heads.stop(z).squeeze(-1))

    def feedback(self, fctx: FastContext, actions: torch.Tensor, objects: torch.Tensor,
                 relations: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
        """The chosen subgoals' feedback rows: a sum of table rows (Proposal.feedback)."""
        rows, shared = torch.arange(objects.shape[0], device=objects.device), self.shared
        return (fctx.rows.feeds[rows, 0, objects] + fctx.rows.feeds[rows, 1, targets]
                + shared.relations[relations] + actions @ shared.skills + shared.skills_bias)


class FastMemoryDecoder(FastDecoder):
    """Ours' and Mem's steps: the query's row, MHA's query map from it (and, in subclasses,
    the gate's and the records' input maps), the memory written as the model writes it."""

    model: MemoryDecoder

    @staticmethod
    def readers(model: Proposal) -> dict[str, torch.Tensor]:
        return {"attend": model.attend.q.weight}

    @classmethod
    def shared_tables(cls, model: Proposal, fixed: torch.Tensor) -> SharedTables:
        shared = super().shared_tables(model, fixed)
        if model.position is None:
            return shared
        return replace(shared, positions=read_row(model.position.weight, shared.readers))

    def query_row(self, fctx: FastContext, prev: torch.Tensor | None, t: int) -> torch.Tensor:
        """q_t's row (MemoryDecoder.step_query): the rows of e_tgt, the feedback (or the
        start) and the step's position, summed."""
        shared = self.shared
        row = fctx.e_tgt + (shared.begin if prev is None else prev)
        if shared.positions is not None:
            row = row + shared.positions[min(t, len(shared.positions) - 1)]
        return row

    def step(self, fctx: FastContext, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        model, query = self.model, self.query_row(fctx, prev, t)
        attended = model.attend.attend(self.read(query, "attend", model.attend.q.bias),
                                       state.memory_keys, state.memory_values)
        h = model.attend_norm(self.vector(query) + attended)
        m = self.merge(fctx, query, h)
        return m, model.remember(state, m)

    def merge(self, fctx: FastContext, query: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        """MemoryDecoder.merge given the query's row."""
        return self.model.merge(fctx.plain, self.vector(query), h)

    def record(self, state: DecoderState, objects: torch.Tensor, done: torch.Tensor) -> DecoderState:
        if not self.model.config.object_records:
            return state
        return state.with_records(write_records(state.records, objects,
                                                lambda old: self.update_record(old, done)))

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """MemoryDecoder.update_record given the feedback's row."""
        return self.model.update_record(old, self.vector(done))


class FastGatedMemory(FastMemoryDecoder):
    """Ours: the GRU's and the record GRU's input gates W_ih x from rows."""

    model: MemoryProposer

    @staticmethod
    def readers(model: Proposal) -> dict[str, torch.Tensor]:
        readers = FastMemoryDecoder.readers(model)
        if model.config.gate_reads_query:
            readers["gates"] = model.gru.weight_ih
        if model.config.object_records:
            readers["record"] = model.record_gru.weight_ih
        return readers

    def context(self, inputs: Inputs) -> FastContext:
        fctx = super().context(inputs)
        if self.model.config.gate_reads_query:
            return fctx
        gru = self.model.gru
        return replace(fctx, gates=F.linear(fctx.plain.e_tgt, gru.weight_ih, gru.bias_ih))

    def merge(self, fctx: FastContext, query: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        gru = self.model.gru
        gates = fctx.gates if fctx.gates is not None else self.read(query, "gates", gru.bias_ih)
        return gru_from_gates(gates, F.linear(h, gru.weight_hh, gru.bias_hh), h)

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        cell = self.model.record_gru
        # an untouched record is zero, and W_hh 0 + b_hh is b_hh: no need to read W_hh
        hidden = (F.linear(old, cell.weight_hh, cell.bias_hh) if old.any()
                  else cell.bias_hh.expand(len(old), -1))
        return gru_from_gates(self.read(done, "record", cell.bias_ih), hidden, old)


class FastUngatedMemory(FastMemoryDecoder):
    """Mem: the records' additive update W x from rows."""

    model: UngatedMemoryProposer

    @staticmethod
    def readers(model: Proposal) -> dict[str, torch.Tensor]:
        readers = FastMemoryDecoder.readers(model)
        if model.config.object_records:
            readers["record"] = model.record_add.weight
        return readers

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        return old + self.read(done, "record", self.model.record_add.bias)


_FAST_DECODERS: dict[type[Proposal], type[FastDecoder]] = {MemoryProposer: FastGatedMemory,
                                                           UngatedMemoryProposer: FastUngatedMemory}


def _feeds(model: Proposal, embeddings: torch.Tensor) -> torch.Tensor:
    """The feedback embeddings of candidates (..., C, D) as object and as target: (..., 2, C, H)."""
    return torch.stack([model.feed_object(embeddings), model.feed_target(embeddings)], -3)


def _pointer_rows(model: Proposal, object_keys: torch.Tensor,
                  target_keys: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The object and target keys (..., C, H) pulled through the heads' query projections,
    scaled: (..., 2, C, H), and the biases' share (..., 2, C, 1)."""
    heads = model.heads
    keys = torch.stack([object_keys, target_keys], -3)
    weights = torch.stack([heads.object_query.weight, heads.target_query.weight])
    biases = torch.stack([heads.object_query.bias, heads.target_query.bias]).unsqueeze(-1)
    return keys @ weights * heads.scale, keys @ biases * heads.scale
