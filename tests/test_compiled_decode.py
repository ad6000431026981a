"""The compiled decoding graph (learned/compiled_decode.py) against the eager fast path and
the reference model (learned/model.py): the same greedy plans and the same beams, their
scores within rounding, on small models of every variant of ours and on the shipped
checkpoint's test and unseen-recipe samples."""

from __future__ import annotations

from dataclasses import dataclass

import pytest
import torch

from learned.baselines import build_model
from learned.checkpoint import DEFAULT_CHECKPOINT, Checkpoint
from learned.compiled_decode import CompiledDecoder
from learned.dataset import DatasetOptions, build_dataset
from learned.decode import Proposer, load_proposer
from learned.knowledge import cooking_knowledge
from learned.model import Context, ModelConfig
from learned.train import embedding_table
from test_learned_dataset import small_dataset
from test_learned_model import _cache

torch.set_num_threads(1)


@dataclass
class PlainContext:
    """What decoding reads of a context, for the reference model."""

    plain: Context
    e_tgt: torch.Tensor

    def repeat(self, rows: int) -> PlainContext:
        plain = Context(*(getattr(self.plain, f).expand(rows, *getattr(self.plain, f).shape[1:])
                          for f in Context.__dataclass_fields__))
        return PlainContext(plain, plain.e_tgt)


class PlainDecoder:
    """The reference model behind the fast path's interface: decoding on it is decoding by
    the paper's equations, with no tables and no graph."""

    def __init__(self, model):
        self.model = model

    def context(self, inputs):
        plain = self.model.context(inputs)
        return PlainContext(plain, plain.e_tgt)

    def start(self, ctx):
        return self.model.start(ctx.plain)

    def step(self, ctx, state, prev, t):
        return self.model.step(ctx.plain, state, prev, t)

    def logits(self, ctx, state, m):
        return self.model.logits(ctx.plain, state, m)

    def feedback(self, ctx, actions, objects, relations, targets):
        return self.model.feedback(ctx.plain, actions, objects, relations, targets)

    def record(self, state, objects, done):
        return self.model.record(state, objects, done)


def _reference(proposer: Proposer) -> Proposer:
    """A proposer that decodes on the plain model, sharing `proposer`'s vocabularies."""
    reference = Proposer.__new__(Proposer)
    reference.__dict__.update(proposer.__dict__)
    reference.fast, reference.compiled = PlainDecoder(proposer.model), None
    return reference


def _assert_same(compiled, eager, tolerance=1e-4):
    assert [c.subgoals for c in compiled] == [c.subgoals for c in eager]
    for a, b in zip(compiled, eager, strict=True):
        assert a.score == pytest.approx(b.score, rel=1e-5, abs=tolerance)


def _proposer(model, data) -> Proposer:
    return Proposer(Checkpoint(model, data.vocab, "hash", embedding_table(data, "hash", _cache())), _cache())


# (object records, step positions, gate reads the query)
OURS = [(True, True, True), (False, True, True), (True, False, False), (False, False, False)]


@pytest.mark.parametrize("records, positions, gate_query", OURS)
def test_graph_decodes_as_the_eager_path_and_the_reference_model(records, positions, gate_query):
    data = small_dataset(10)
    config = ModelConfig(text_dim=16, hidden=32, ff=64, relations=len(data.vocab.relations),
                         object_records=records, step_positions=positions, gate_reads_query=gate_query)
    torch.manual_seed(3)
    model = build_model(config).eval()
    with torch.no_grad():  # an untrained model stops at once; make its plans long
        model.heads.stop.bias.fill_(-4.0)
    proposer = _proposer(model, data)
    assert isinstance(proposer.compiled, CompiledDecoder)
    reference = _reference(proposer)
    samples = data.splits["train"][:8] + data.splits["test"][:8]
    inputs = proposer.inputs([s.recipe for s in samples], [s.ingredients for s in samples])
    greedy = proposer.greedy(inputs, 30)
    assert any(len(c.subgoals) > 3 for c in greedy)
    _assert_same(greedy, proposer.greedy_eager(inputs, 30))
    _assert_same(greedy, reference.greedy_eager(inputs, 30))
    for s in samples[:4]:
        one = proposer.inputs([s.recipe], [s.ingredients])
        _assert_same(proposer.greedy(one, 30), greedy[samples.index(s):samples.index(s) + 1])
        beam = proposer.beam(one, 3, 30)
        assert len(beam) > 1
        _assert_same(beam, proposer.beam_eager(one, 3, 30))
        _assert_same(beam, reference.beam_eager(one, 3, 30))


def test_the_baselines_decode_on_the_eager_path():
    data = small_dataset(10)
    model = build_model(ModelConfig(kind="mem", text_dim=16, hidden=32, ff=64,
                                    relations=len(data.vocab.relations))).eval()
    proposer = _proposer(model, data)
    assert proposer.compiled is None
    sample = data.splits["train"][0]
    assert proposer.propose(sample.recipe, list(sample.ingredients), max_steps=5)


@pytest.fixture(scope="module")
def shipped_samples():
    if not DEFAULT_CHECKPOINT.is_file():
        pytest.skip(f"the shipped checkpoint {DEFAULT_CHECKPOINT} is missing")
    proposer = load_proposer()
    recipes, roles, held_out = cooking_knowledge()
    options = DatasetOptions(**{k: v for k, v in proposer.meta.get("dataset", {}).items()
                                if k in DatasetOptions.__dataclass_fields__})
    dataset = build_dataset(recipes, roles, held_out, options)
    return proposer, dataset.splits["test"] + dataset.splits["unseen"]


def _greedy_as_eager(proposer, samples):
    for start in range(0, len(samples), 64):
        chunk = samples[start:start + 64]
        inputs = proposer.inputs([s.recipe for s in chunk], [s.ingredients for s in chunk])
        _assert_same(proposer.greedy(inputs, 80), proposer.greedy_eager(inputs, 80), tolerance=1e-3)


def test_shipped_models_greedy_plans_are_the_eager_paths_on_test_samples(shipped_samples):
    proposer, samples = shipped_samples
    _greedy_as_eager(proposer, samples[::8])


@pytest.mark.slow
def test_shipped_models_greedy_plans_are_the_eager_paths_on_every_test_sample(shipped_samples):
    proposer, samples = shipped_samples
    assert len(samples) > 1000
    _greedy_as_eager(proposer, samples)


def test_shipped_models_beams_are_the_eager_paths(shipped_samples):
    proposer, samples = shipped_samples
    for s in samples[::len(samples) // 12][:12]:
        inputs = proposer.inputs([s.recipe], [s.ingredients])
        _assert_same(proposer.beam(inputs, 4, 80), proposer.beam_eager(inputs, 4, 80), tolerance=3e-3)


def test_shipped_models_graph_plans_as_the_reference_model(shipped_samples):
    proposer, samples = shipped_samples
    chunk = samples[::len(samples) // 40][:40]
    inputs = proposer.inputs([s.recipe for s in chunk], [s.ingredients for s in chunk])
    _assert_same(proposer.greedy(inputs, 80), _reference(proposer).greedy_eager(inputs, 80), tolerance=1e-3)


@pytest.mark.slow
def test_shipped_models_graph_plans_as_the_reference_model_on_every_test_sample(shipped_samples):
    """The fast path's context reads each ingredient name's rows from a per-name table and the
    graph sums its feedback rows in its own order: the plans stay the reference model's."""
    proposer, samples = shipped_samples
    reference = _reference(proposer)
    for start in range(0, len(samples), 64):
        chunk = samples[start:start + 64]
        inputs = proposer.inputs([s.recipe for s in chunk], [s.ingredients for s in chunk])
        _assert_same(proposer.greedy(inputs, 80), reference.greedy_eager(inputs, 80), tolerance=1e-3)
