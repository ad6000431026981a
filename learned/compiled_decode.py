"""Ours' decoding step, and greedy decoding's whole loop, as one TorchScript graph.

On the CPU a decoding step is a few matrix-vector products (some 10 MB of weights) and some
hundred small tensor operations, each a few microseconds of Python and dispatch: eager, the
small operations cost more than the products (docs/performance.md). `StepGraph` is
`learned/fast_decode.py`'s `FastGatedMemory` step written for `torch.jit.script`, with the
maps that read the same vector stacked into one product each:
- the memory's keys and values of m_t in one product, written into a buffer sized for the
  longest plan instead of concatenated each step;
- every head that reads z_t (actions, relations, stop, the records' query) in one product;
- each step's scores (`Proposer._scores`) and greedy's choices in the same graph.
`greedy` runs every step of a batch and returns each step's odds and choices, which the
caller reads back once; beam search calls `step_scores`, `extend` and `advance` from Python,
once each a step.

Scripting and freezing run once, when a proposer is built (about a second); there is no
per-call compile and nothing to cache. A process that proposes once (`hybridplan plan`)
builds its proposer without the graph (Proposer(compiled=False)) and decodes on the eager
fast path, which costs it less than building the graph. tests/test_compiled_decode.py holds
the graph to the eager fast path and to the reference model (learned/model.py): the same
plans and beams.
"""
# no `from __future__ import annotations`: TorchScript reads the buffers' annotations as types

import math
import warnings

import torch
import torch.nn.functional as F
from torch import Tensor, nn

from learned.fast_decode import FastContext, FastGatedMemory


def _gru(gates_in: Tensor, gates_hidden: Tensor, h: Tensor) -> Tensor:
    """`learned.fast_decode.gru_from_gates`, in a form TorchScript compiles."""
    width = h.shape[-1]
    reset, update = torch.sigmoid(gates_in[:, :2 * width] + gates_hidden[:, :2 * width]).chunk(2, -1)
    return torch.lerp(torch.tanh(torch.addcmul(gates_in[:, 2 * width:], reset, gates_hidden[:, 2 * width:])),
                      h, update)


def best_extensions(sets: Tensor, objects: Tensor, relations: Tensor, targets: Tensor, go: Tensor,
                    scores: Tensor, k: int,
                    choosable: int) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
    """Beam search's k best one-subgoal extensions of its hypotheses (B,) with running
    `scores`, given a step's log-probabilities: their totals, the hypotheses they extend,
    and their action-set, object, relation and target indices. Only the k best of each part
    can be among the k best wholes, so the search ranks k^4 combinations a hypothesis."""
    ta, ia = sets.topk(min(k, sets.shape[1]), -1)
    to, io = objects.topk(min(k, choosable), -1)
    tr, ir = relations.topk(min(k, relations.shape[1]), -1)
    tg, ig = targets.topk(min(k, choosable), -1)
    total = ((scores + go)[:, None, None, None, None] + ta[:, :, None, None, None]
             + to[:, None, :, None, None] + tr[:, None, None, :, None] + tg[:, None, None, None, :])
    flat = total.reshape(-1)
    best, index = flat.topk(min(k, int(torch.isfinite(flat).sum())))
    picks: list[Tensor] = []
    for size in (total.shape[4], total.shape[3], total.shape[2], total.shape[1]):
        picks.append(index % size)
        index = torch.div(index, size, rounding_mode="floor")
    rows = index
    return (best, rows, ia[rows, picks[3]], io[rows, picks[2]], ir[rows, picks[1]], ig[rows, picks[0]])


class StepGraph(nn.Module):
    """FastGatedMemory's step, heads, scores, feedback and record update, on copies of its
    model's weights and tables (build it after the weights are final)."""

    # buffers (registered in __init__), declared for the type checker
    begin: Tensor
    choice_rows: Tensor
    outside_sets: Tensor
    positions: Tensor
    query_bias: Tensor
    out_weight: Tensor
    out_bias: Tensor
    memory_weight: Tensor
    memory_bias: Tensor
    attend_norm_weight: Tensor
    attend_norm_bias: Tensor
    gru_input_bias: Tensor
    gru_weight: Tensor
    gru_bias: Tensor
    heads_norm_weight: Tensor
    heads_norm_bias: Tensor
    head_weight: Tensor
    head_bias: Tensor
    record_input_bias: Tensor
    record_weight: Tensor
    record_bias: Tensor
    first_memory: Tensor

    def __init__(self, fast: FastGatedMemory, action_sets: Tensor, outside_sets: Tensor) -> None:
        super().__init__()
        model, shared, c = fast.model, fast.shared, fast.model.config
        attend, heads = model.attend, model.heads
        self.hidden, self.heads, self.width = c.hidden, attend.heads, attend.width
        self.skills, self.relations = c.skills, c.relations
        self.scale, self.attend_scale = heads.scale, 1.0 / math.sqrt(attend.width)
        self.has_records, self.has_positions = c.object_records, shared.positions is not None
        self.query_at = _columns(shared.columns, "attend")
        self.gates_at = _columns(shared.columns, "gates")
        self.record_at = _columns(shared.columns, "record")
        hidden = c.hidden
        # an action set's and a relation's share of a feedback row, summed once per model: (A * R, H + P)
        choices = (action_sets @ shared.skills + shared.skills_bias).unsqueeze(1) + shared.relations
        tables = {
            "begin": shared.begin, "choice_rows": choices.flatten(0, 1), "outside_sets": outside_sets,
            "positions": shared.positions if shared.positions is not None else shared.begin.new_zeros(1, 1),
            "query_bias": attend.q.bias, "out_weight": attend.out.weight, "out_bias": attend.out.bias,
            "memory_weight": torch.cat([attend.k.weight, attend.v.weight]),
            "memory_bias": torch.cat([attend.k.bias, attend.v.bias]),
            "attend_norm_weight": model.attend_norm.weight, "attend_norm_bias": model.attend_norm.bias,
            "gru_input_bias": model.gru.bias_ih, "gru_weight": model.gru.weight_hh,
            "gru_bias": model.gru.bias_hh,
            "heads_norm_weight": heads.norm.weight, "heads_norm_bias": heads.norm.bias,
        }
        head_maps = [heads.actions, heads.relations, heads.stop]
        if c.object_records:
            head_maps.append(model.record_read)
        tables["head_weight"] = torch.cat([h.weight for h in head_maps])
        tables["head_bias"] = torch.cat([h.bias for h in head_maps])
        record = model.record_gru if c.object_records else None
        for name, weight in (("record_input_bias", "bias_ih"), ("record_weight", "weight_hh"),
                             ("record_bias", "bias_hh")):
            tables[name] = getattr(record, weight) if record is not None else shared.begin.new_zeros(1)
        for name, value in tables.items():
            self.register_buffer(name, value.detach().clone().contiguous())
        first = F.linear(model.memory0.detach().unsqueeze(0), self.memory_weight, self.memory_bias)
        self.register_buffer("first_memory", first.view(2, self.heads, self.width))
        self.eps = (model.attend_norm.eps, heads.norm.eps)
        assert hidden == self.heads * self.width

    @torch.jit.export
    def start(self, batch: int, steps: int, ingredients: int) -> tuple[Tensor, Tensor]:
        """The memory buffer (B, 2, heads, steps + 1, width), keys then values, with m_0 written,
        and the records (B, N, H), zero."""
        memory = self.first_memory.new_zeros(batch, 2, self.heads, steps + 1, self.width)
        memory[:, :, :, 0] = self.first_memory
        return memory, self.first_memory.new_zeros(batch, ingredients if self.has_records else 0, self.hidden)

    def step(self, e_tgt: Tensor, prev: Tensor | None, t: int, memory: Tensor,
             gates: Tensor | None) -> Tensor:
        """m_t (B, H) given the rows of e_tgt and of the feedback chosen at t - 1 (None at
        t = 0); writes m_t's keys and values into `memory` at t + 1."""
        hidden = self.hidden
        row = e_tgt + (self.begin if prev is None else prev)  # one request's e_tgt serves all its hypotheses
        if self.has_positions:
            row = row + self.positions[min(t, self.positions.shape[0] - 1)]
        batch = row.shape[0]
        query = row[:, self.query_at[0]:self.query_at[1]] + self.query_bias
        query = query.view(batch, self.heads, 1, self.width)
        # attention written out: one query over a few entries, where scaled_dot_product_attention's
        # kernel costs several times the arithmetic
        weights = torch.softmax(query @ memory[:, 0, :, :t + 1].transpose(-1, -2) * self.attend_scale, -1)
        attended = (weights @ memory[:, 1, :, :t + 1]).view(batch, hidden)  # the heads side by side
        attended = F.linear(attended, self.out_weight, self.out_bias)
        h = F.layer_norm(row[:, :hidden] + attended, [hidden], self.attend_norm_weight, self.attend_norm_bias,
                         self.eps[0])
        if gates is None:
            gates = row[:, self.gates_at[0]:self.gates_at[1]] + self.gru_input_bias
        m = _gru(gates, F.linear(h, self.gru_weight, self.gru_bias), h)
        memory[:, :, :, t + 1] = F.linear(m, self.memory_weight, self.memory_bias).view(
            batch, 2, self.heads, self.width)
        return m

    def scores(self, m: Tensor, t: int, pointers: Tensor, pointer_bias: Tensor, blocked: Tensor,
               records: Tensor) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
        """Log-probabilities of every choice at step t, as `Proposer._scores`: action sets,
        objects, relations, targets (B, ·), and stopping and going on (B,)."""
        batch, hidden = m.shape[0], self.hidden
        z = F.layer_norm(m, [hidden], self.heads_norm_weight, self.heads_norm_bias, self.eps[1])
        read = F.linear(z, self.head_weight, self.head_bias)
        at_stop = self.skills + self.relations
        if pointers.shape[0] == 1:  # one request's hypotheses (beam search) read its rows once
            points = F.linear(z, pointers[0], pointer_bias[0, :, 0]).view(batch, 2, -1)
        else:
            points = torch.baddbmm(pointer_bias, pointers, z.unsqueeze(-1)).view(batch, 2, -1)
        points = points.masked_fill(blocked, float("-inf"))
        objects, targets = points[:, 0], points[:, 1]
        if self.has_records:
            shares = (records @ read[:, at_stop + 1:].unsqueeze(-1)).squeeze(-1) * self.scale
            objects = objects + F.pad(shares, [0, objects.shape[1] - records.shape[1]])
        actions, stop_logit = read[:, :self.skills], read[:, at_stop]
        sets = F.logsigmoid(actions).sum(-1, keepdim=True) - actions @ self.outside_sets
        stop = F.logsigmoid(stop_logit)
        go = stop - stop_logit
        if t == 0:
            stop, go = torch.full_like(stop, float("-inf")), torch.zeros_like(go)
        return (sets, F.log_softmax(objects, -1), F.log_softmax(read[:, self.skills:at_stop], -1),
                F.log_softmax(targets, -1), stop, go)

    @torch.jit.export
    def step_scores(self, e_tgt: Tensor, prev: Tensor | None, t: int, memory: Tensor, gates: Tensor | None,
                    pointers: Tensor, pointer_bias: Tensor, blocked: Tensor,
                    records: Tensor) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
        """`step`, then `scores` of its m_t: beam search's one call into the graph a step."""
        m = self.step(e_tgt, prev, t, memory, gates)
        return self.scores(m, t, pointers, pointer_bias, blocked, records)

    @torch.jit.export
    def advance(self, memory: Tensor, records: Tensor, rows: Tensor, filled: int, feeds: Tensor, a: Tensor,
                o: Tensor, r: Tensor, g: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        """Beam search's hypotheses at `rows` extended by the chosen subgoals: their memory
        (`filled` entries written), their records after the subgoals, and the subgoals'
        feedback rows."""
        prev = self.feed(feeds, a, o, r, g)
        return self.keep(memory, rows, filled), self.record(records[rows], o, prev), prev

    def keep(self, memory: Tensor, rows: Tensor, filled: int) -> Tensor:
        """The memory buffers of the hypotheses at `rows` (beam search), copying only their
        `filled` first entries: the rest is written before it is read."""
        kept = memory.new_empty([rows.shape[0]] + memory.shape[1:])
        kept[:, :, :, :filled] = memory[rows, :, :, :filled]
        return kept

    def feed(self, feeds: Tensor, a: Tensor, o: Tensor, r: Tensor, g: Tensor) -> Tensor:
        """The chosen subgoals' feedback rows (FastDecoder.feedback), given the action-set,
        object, relation and target indices."""
        if feeds.shape[0] == 1:
            chosen = feeds[0, 0, o] + feeds[0, 1, g]
        else:
            rows = torch.arange(o.shape[0], device=o.device)
            chosen = feeds[rows, 0, o] + feeds[rows, 1, g]
        return chosen + self.choice_rows[a * self.relations + r]

    def record(self, records: Tensor, objects: Tensor, done: Tensor) -> Tensor:
        """The records after the subgoals `done` (feedback rows) acted on `objects`
        (learned.model.write_records with FastGatedMemory.update_record)."""
        ingredient = objects < records.shape[1]  # a decoded choice is a candidate, never IGNORE
        if not self.has_records or not bool(ingredient.any()):
            return records
        rows = torch.arange(objects.shape[0], device=objects.device)
        chosen = torch.where(ingredient, objects, 0)
        old = records[rows, chosen]
        # an untouched record is zero, and W_hh 0 + b_hh is b_hh: no need to read W_hh
        if bool(old.any()):
            hidden = F.linear(old, self.record_weight, self.record_bias)
        else:
            hidden = self.record_bias.expand(old.shape[0], -1)
        gates = done[:, self.record_at[0]:self.record_at[1]] + self.record_input_bias
        new = torch.where(ingredient.unsqueeze(-1), _gru(gates, hidden, old), old)
        return records.index_put((rows, chosen), new)

    @torch.jit.export
    def greedy(self, e_tgt: Tensor, gates: Tensor | None, pointers: Tensor, pointer_bias: Tensor,
               blocked: Tensor, feeds: Tensor, ingredients: int, max_steps: int) -> tuple[Tensor, Tensor]:
        """Greedy decoding of a batch until every row stops or `max_steps`: each step's odds
        (B, T, 6: stopping, going on, the best action set, object, relation, target) and
        choices (B, T, 4: action set, object, relation, target). The caller decides from
        them (Proposer.greedy)."""
        memory, records = self.start(e_tgt.shape[0], max_steps, ingredients)
        live = torch.ones(e_tgt.shape[0], dtype=torch.bool, device=e_tgt.device)
        prev: Tensor | None = None
        odds: list[Tensor] = []
        choices: list[Tensor] = []
        for t in range(max_steps):
            m = self.step(e_tgt, prev, t, memory, gates)
            sets, objects, relations, targets, stop, go = self.scores(m, t, pointers, pointer_bias, blocked,
                                                                      records)
            ta, a = sets.max(-1)
            to, o = objects.max(-1)
            tr, r = relations.max(-1)
            tg, g = targets.max(-1)
            odds.append(torch.stack([stop, go, ta, to, tr, tg], 1))
            choices.append(torch.stack([a, o, r, g], 1))
            live = live & (stop <= go)
            if not bool(live.any()):
                break
            prev = self.feed(feeds, a, o, r, g)
            records = self.record(records, o, prev)
        return torch.stack(odds, 1), torch.stack(choices, 1)

    @torch.jit.export
    def extend(self, sets: Tensor, objects: Tensor, relations: Tensor, targets: Tensor, go: Tensor,
               scores: Tensor, k: int,
               choosable: int) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
        return best_extensions(sets, objects, relations, targets, go, scores, k, choosable)

    def forward(self, e_tgt: Tensor) -> Tensor:  # TorchScript wants a forward; decoding uses the exports
        return e_tgt


# the methods decoding calls: freezing keeps them and folds everything else into them
METHODS = ["greedy", "start", "step_scores", "extend", "advance"]


class CompiledDecoder:
    """A scripted and frozen StepGraph, and what it reads from a request's FastContext.
    Freezing makes the weights and tables constants of the graph (its products then read
    weights transposed once, at load, not at every call): 6 to 10% off the graph's time."""

    def __init__(self, fast: FastGatedMemory, action_sets: Tensor, outside_sets: Tensor) -> None:
        with warnings.catch_warnings():  # torch.jit.script is deprecated in favour of torch.compile
            warnings.simplefilter("ignore", DeprecationWarning)
            scripted = torch.jit.script(StepGraph(fast, action_sets, outside_sets).eval())
            self.graph = torch.jit.freeze(scripted, preserved_attrs=METHODS)
        # the request gives the GRU's input gates where the gate reads e_tgt alone (no "gates" columns)
        self.warm_up(fast.hidden, int(fast.shared.begin.shape[0]), "gates" in fast.shared.columns)

    @torch.inference_mode()
    def warm_up(self, hidden: int, row: int, gates_in_rows: bool) -> None:
        """Run every method once on a made-up request (two candidates, one an ingredient):
        TorchScript's executor profiles a graph's first run and optimises it after, which
        made the first proposal several times slower than the next."""
        graph, candidates = self.graph, 2
        e_tgt, gates = torch.zeros(1, row), None if gates_in_rows else torch.zeros(1, 3 * hidden)
        pointers, bias = torch.zeros(1, 2 * candidates, hidden), torch.zeros(1, 2 * candidates, 1)
        blocked, feeds = torch.zeros(1, 1, candidates, dtype=torch.bool), torch.zeros(1, 2, candidates, row)
        graph.greedy(e_tgt, gates, pointers, bias, blocked, feeds, 1, 2)
        memory, records = graph.start(1, 2, 1)
        prev: Tensor | None = None
        for t in range(2):  # beam search's calls, with two hypotheses after the first step
            sets, objects, relations, targets, stop, go = graph.step_scores(
                e_tgt, prev, t, memory, gates, pointers, bias, blocked, records)
            _, rows, a, o, r, g = graph.extend(sets, objects, relations, targets, go,
                                               torch.zeros(len(stop)), 2, candidates)
            memory, records, prev = graph.advance(memory, records, rows, t + 2, feeds, a, o, r, g)

    @staticmethod
    def request(fctx: FastContext) -> tuple[Tensor, Tensor, Tensor, Tensor]:
        """A request's pointer rows (B, 2C, H) and biases (B, 2C, 1), the blocked candidates
        (B, 1, C) and the feedback rows (B, 2, C, H + P)."""
        rows = fctx.rows
        return rows.pointers.flatten(1, 2), rows.pointer_bias.flatten(1, 2), fctx.blocked, rows.feeds

    def steps(self, fctx: FastContext, max_steps: int) -> "CompiledSteps":
        """Beam search's steps over a one-request context on the graph."""
        return CompiledSteps(self.graph, fctx, max_steps)

    def greedy(self, fctx: FastContext,
               max_steps: int) -> tuple[list[list[list[float]]], list[list[list[int]]]]:
        """StepGraph.greedy for a request: odds and choices per row and step, as lists."""
        pointers, bias, blocked, feeds = self.request(fctx)
        ingredients = fctx.plain.tokens.shape[1] - 1
        odds, choices = self.graph.greedy(fctx.e_tgt, fctx.gates, pointers, bias, blocked, feeds,
                                          ingredients, max_steps)
        return odds.tolist(), choices.tolist()


class CompiledSteps:
    """Beam search's hypotheses on the graph: `scores` runs a step of every hypothesis,
    `advance` keeps the chosen ones and feeds their subgoals back (as decode.EagerSteps)."""

    def __init__(self, graph: torch.jit.ScriptModule, fctx: FastContext, max_steps: int) -> None:
        self.graph, self.gates = graph, fctx.gates
        self.e_tgt = fctx.e_tgt
        self.pointers, self.bias, self.blocked, self.feeds = CompiledDecoder.request(fctx)
        self.memory, self.records = graph.start(1, max_steps, fctx.plain.tokens.shape[1] - 1)
        self.prev: Tensor | None = None
        self.filled = 1  # memory entries written: m_0

    def scores(self, t: int) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
        self.filled = t + 2  # the step writes m_t's entry
        return self.graph.step_scores(self.e_tgt, self.prev, t, self.memory, self.gates, self.pointers,
                                      self.bias, self.blocked, self.records)

    def extend(self, *args: Tensor | int) -> tuple[Tensor, Tensor, Tensor, Tensor, Tensor, Tensor]:
        return self.graph.extend(*args)

    def advance(self, rows: Tensor, a: Tensor, o: Tensor, r: Tensor, g: Tensor) -> None:
        # the request's rows stay one row: the graph broadcasts them over the hypotheses
        self.memory, self.records, self.prev = self.graph.advance(
            self.memory, self.records, rows, self.filled, self.feeds, a, o, r, g)


def compile_decoder(fast: object, action_sets: Tensor, outside_sets: Tensor) -> CompiledDecoder | None:
    """The compiled graph for a fast path it covers (ours, FastGatedMemory); None for the
    baselines, which decode on the eager fast path."""
    if type(fast) is not FastGatedMemory:
        return None
    return CompiledDecoder(fast, action_sets, outside_sets)


def _columns(columns: dict[str, slice], name: str) -> tuple[int, int]:
    """A reader's columns in a row, (0, 0) for a reader the model lacks."""
    where = columns.get(name)
    return (0, 0) if where is None else (int(where.start), int(where.stop))
