"""The paper's baselines, on the same encoder, feedback and heads as ours (Table I), and the
registry of every model kind (ours from learned/model.py, and these).

- RNN: a GRU over the queries, no external memory.
- Trnsf: a causal transformer decoder over the generated prefix, cross-attending to the
  object encoder's outputs.
- Mem: external memory without the GRU gate: m_t = h_t + FF(h_t).
"""

from __future__ import annotations

import torch
from torch import nn

from domains.errors import InvalidInputError, UnknownNameError
from learned.batch import Targets
from learned.model import (
    Context,
    DecoderState,
    MemoryDecoder,
    MemoryProposer,
    ModelConfig,
    Proposal,
)


class RNNProposer(Proposal):
    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.gru = nn.GRUCell(c.hidden, c.hidden)

    def start(self, ctx: Context) -> DecoderState:
        return DecoderState(hidden=ctx.e_tgt)

    def step(self, ctx: Context, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        h = self.gru(self.query(ctx, prev), state.hidden)
        return h, DecoderState(hidden=h)


class TransformerProposer(Proposal):
    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.position = nn.Embedding(c.max_steps + 1, c.hidden)
        layer = nn.TransformerDecoderLayer(c.hidden, c.heads, c.ff, c.dropout, activation="gelu",
                                           batch_first=True, norm_first=True)
        self.decoder = nn.TransformerDecoder(layer, 2)
        self.norm = nn.LayerNorm(c.hidden)

    def _run(self, ctx: Context, prefix: torch.Tensor) -> torch.Tensor:
        steps = prefix.shape[1]
        causal = nn.Transformer.generate_square_subsequent_mask(steps, device=prefix.device)
        out = self.decoder(prefix, ctx.tokens, tgt_mask=causal, tgt_is_causal=True,
                           memory_key_padding_mask=ctx.token_pad)
        return self.norm(out)

    def start(self, ctx: Context) -> DecoderState:
        return DecoderState(prefix=ctx.e_tgt.new_zeros(ctx.e_tgt.shape[0], 0, ctx.e_tgt.shape[1]))

    def step(self, ctx: Context, state: DecoderState, prev: torch.Tensor | None,
             t: int) -> tuple[torch.Tensor, DecoderState]:
        x = self.query(ctx, prev) + self.position.weight[min(t, self.config.max_steps)]
        prefix = torch.cat([state.prefix, x.unsqueeze(1)], dim=1)
        return self._run(ctx, prefix)[:, -1], DecoderState(prefix=prefix)

    def teacher(self, ctx: Context, targets: Targets) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        """All steps in one causal pass, the way a transformer decoder trains (no records)."""
        steps = targets.stop.shape[1]
        queries = [self.query(ctx, None)]
        for t in range(1, steps):
            queries.append(self.query(ctx, self.gold_feedback(ctx, targets, t - 1)))
        prefix = torch.stack(queries, 1) + self.position.weight[:steps].unsqueeze(0)
        return list(self._run(ctx, prefix).unbind(1)), []


class UngatedMemoryProposer(MemoryDecoder):
    """Mem: the same external memory as ours, appended without the gate. With
    `object_records` (an ablation, not the paper's baseline) it keeps ours' object records,
    updated without a gate too: r_o = r_o + W subgoal."""

    def __init__(self, c: ModelConfig) -> None:
        super().__init__(c)
        self.ff = nn.Sequential(nn.Linear(c.hidden, c.ff), nn.GELU(), nn.Linear(c.ff, c.hidden))
        if c.object_records:
            self.record_add = nn.Linear(c.hidden, c.hidden)

    def merge(self, ctx: Context, q: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        return h + self.ff(h)

    def update_record(self, old: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        return old + self.record_add(done)


MODELS: dict[str, type[Proposal]] = {"ours": MemoryProposer, "rnn": RNNProposer,
                                     "trnsf": TransformerProposer, "mem": UngatedMemoryProposer}


def build_model(config: ModelConfig) -> Proposal:
    if config.kind not in MODELS:
        raise UnknownNameError(f"unknown model {config.kind!r}; choose from {sorted(MODELS)}")
    if config.object_records and not MODELS[config.kind].keeps_records:
        raise InvalidInputError(records_refusal(config.kind))
    return MODELS[config.kind](config)


def records_refusal(kind: str) -> str:
    keepers = sorted(k for k, m in MODELS.items() if m.keeps_records)
    return f"model {kind!r} keeps no object records; only {keepers} do"
