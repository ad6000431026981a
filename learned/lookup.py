"""Decoding's lookup tables: what a decoding step would otherwise recompute from the weights.

A decoding step on the CPU is bound by reading weights, not by arithmetic: a linear map of
one (1, H) vector reads its whole (out, H) matrix. Where a step's input is a chosen
subgoal, the map can instead be read from a table with a row per possible choice, because
a linear map commutes with choosing a row:
- the feedback (the chosen subgoal's embedding) is a sum of rows, one per part: its
  action set's skills, its relation, its object and its target;
- what a decoder's readers (`Proposal.readers`: the linear maps it applies to the feedback,
  or to its query, which is e_tgt plus the feedback plus the step's position) make of the
  feedback is then the sum of the same rows' reads, W x without the bias;
- a pointer head's score against a candidate's key k: (W z + b) . k = z . (k W) + b . k.

The fixed candidates (kitchen objects, products) are the same in every request, so their
rows, and those of the relations, skills, step positions and the first step's start, are
built once per loaded model (`SharedTables`); a request builds its ingredients' rows alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import torch
import torch.nn.functional as F


@dataclass
class Read:
    """A vector a decoder reads (a feedback or a query), and in decoding what each of its
    readers makes of it: `row` is (B, H + P), the vector in its first H columns and each
    reader's W x (no bias) in the columns `columns` names. In training, the vector alone."""

    row: torch.Tensor
    columns: dict[str, slice] = field(default_factory=dict)
    hidden: int | None = None  # H; None when the row is the vector alone

    @property
    def vector(self) -> torch.Tensor:
        return self.row if self.hidden is None else self.row[:, :self.hidden]

    def apply(self, reader: str, weight: torch.Tensor, bias: torch.Tensor) -> torch.Tensor:
        """weight @ vector + bias: from the row where decoding's tables hold it."""
        columns = self.columns.get(reader)
        if columns is None:
            return F.linear(self.vector, weight, bias)
        return self.row[:, columns] + bias


def read_row(x: torch.Tensor, readers: torch.Tensor) -> torch.Tensor:
    """x (..., H) followed by what each reader makes of it, without biases: (..., H + P),
    given the readers' weights stacked and transposed, (H, P)."""
    return torch.cat([x, x @ readers], -1) if readers.shape[1] else x


def expand_batch(x: torch.Tensor, rows: int) -> torch.Tensor:
    """A batch-first tensor of one row as `rows` rows, a view."""
    return x.expand(rows, *x.shape[1:])


@dataclass
class CandidateRows:
    """Per-candidate rows, the candidates along the second-last dimension and the two roles
    (object, target) before them: the pointer heads' keys pulled through their query
    projections (scaled), and each candidate's feedback row in either role."""

    pointers: torch.Tensor       # (..., 2, C, H)
    pointer_bias: torch.Tensor   # (..., 2, C, 1)
    feeds: torch.Tensor          # (..., 2, C, H + P)

    def then(self, fixed: "CandidateRows") -> "CandidateRows":
        """These rows, the input ingredients' (B, ..., N, ·), followed in every row of the
        batch by the fixed candidates' (..., F, ·), as the candidate lists order them."""
        def join(own: torch.Tensor, shared: torch.Tensor) -> torch.Tensor:
            return torch.cat([own, shared.expand(*own.shape[:-2], *shared.shape[-2:])], -2)
        return CandidateRows(*(join(getattr(self, f.name), getattr(fixed, f.name)) for f in fields(self)))


@dataclass
class SharedTables:
    """The rows every request shares, built once per loaded model (`Proposal.shared_tables`)."""

    fixed_object_keys: torch.Tensor  # (F, H) the fixed candidates' pointer keys
    fixed_target_keys: torch.Tensor  # (F, H)
    fixed: CandidateRows             # (F, ·)
    relations: torch.Tensor          # (R, H + P) each relation's feedback row
    skills: torch.Tensor             # (S, H + P) each skill's share of an action set's row
    skills_bias: torch.Tensor        # (H + P,) the action-set embedding's bias, read
    begin: torch.Tensor              # (H + P,) the first step's start, in place of a feedback
    positions: torch.Tensor | None   # (T + 1, H + P) the step positions, for decoders with them
    readers: torch.Tensor            # (H, P) the readers' weights, stacked and transposed
    columns: dict[str, slice]        # each reader's columns
    hidden: int

    def read(self, row: torch.Tensor) -> Read:
        return Read(row, self.columns, self.hidden)


@dataclass
class Lookup:
    """A request's tables: its candidates' rows (B, ..., C, ·), e_tgt's row (B, H + P), the
    candidates no pointer may choose (B, 1, C), and the shared tables."""

    rows: CandidateRows
    e_tgt: torch.Tensor
    blocked: torch.Tensor
    shared: SharedTables

    def repeat(self, rows: int) -> "Lookup":
        """One request's tables as `rows` rows (see Context.repeat)."""
        candidates = CandidateRows(*(expand_batch(getattr(self.rows, f.name), rows) for f in fields(self.rows)))
        return Lookup(candidates, expand_batch(self.e_tgt, rows), expand_batch(self.blocked, rows), self.shared)
