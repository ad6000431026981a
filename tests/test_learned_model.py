"""Model shapes and masks, decoding (greedy, beam, input checks), and a tiny training run
that must overfit a handful of synthetic samples, for ours and every baseline."""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path

import pytest
import torch
import torch.nn.functional as F

from domains.errors import InvalidInputError, UnknownNameError
from learned.baselines import MODELS, build_model
from learned.batch import IGNORE, collate
from learned.checkpoint import Checkpoint
from learned.dataset import DatasetOptions, build_dataset
from learned.decode import Proposer, load_proposer
from learned.embedding_cache import EmbeddingCache
from learned.fast_decode import FastDecoder, gru_from_gates
from learned.line_memory import line_memory, remember
from learned.model import ModelConfig, StepLogits
from learned.train import TrainOptions, embedding_table, fit
from test_learned_dataset import HashEncoder, small_dataset, synthetic_kb


def _cache() -> EmbeddingCache:
    return EmbeddingCache("hash", root=None, factory=lambda name: HashEncoder())


def _embed(names):
    return HashEncoder().encode(names)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A few synthetic samples without order swaps, and a small model trained until it
    reproduces them."""
    recipes, roles, held = synthetic_kb()
    data = build_dataset(recipes, roles, held, DatasetOptions(seed=1, samples_per_recipe=3, swap_tries=0,
                                                              unseen_per_recipe=2))
    table = embedding_table(data, "hash", _cache())
    path = fit(TrainOptions(epochs=150, batch_size=8, lr=2e-3, hidden=32, progress=False, encoder="hash",
                            out=tmp_path_factory.mktemp("ckpt") / "tiny.pt"), data, table)
    proposer = load_proposer(path)
    proposer.cache.factory = lambda name: HashEncoder()
    proposer.cache.root = None
    return data, proposer


@pytest.fixture(scope="module")
def untrained():
    """An untrained proposer: decoding and input checks need no training."""
    data = small_dataset(10)
    config = ModelConfig(text_dim=16, hidden=32, ff=64, relations=len(data.vocab.relations))
    model = build_model(config).eval()
    table = embedding_table(data, "hash", _cache())
    return data, Proposer(Checkpoint(model, data.vocab, "hash", table), _cache())


def test_batch_shapes_and_candidate_masks():
    data = small_dataset(10)
    samples = data.splits["train"][:4]
    inputs, targets = collate(samples, data.vocab, _embed)
    n, fixed = max(len(s.ingredients) for s in samples), len(data.vocab.fixed)
    assert inputs.candidates.shape == (4, n + fixed, 16)
    assert targets.actions.shape == (4, max(len(s.subgoals) for s in samples), len(data.vocab.skills))
    assert targets.stop.shape[1] == targets.actions.shape[1] + 1
    for b, s in enumerate(samples):
        assert inputs.candidate_mask[b, :len(s.ingredients)].all()
        assert not inputs.candidate_mask[b, len(s.ingredients):n].any()  # padding
        assert targets.stop[b, len(s.subgoals)] == 1 and targets.stop_mask[b].sum() == len(s.subgoals) + 1
        for k, g in enumerate(s.subgoals):
            assert inputs.names[b][targets.objects[b, k]] == g.object
            assert inputs.names[b][targets.targets[b, k]] == g.target
    assert (targets.objects != IGNORE).sum() == targets.step_mask.sum()


# (kind, object records)
VARIANTS = [(kind, False) for kind in sorted(MODELS)] + [("ours", True), ("mem", True)]


def _small_model(data, kind: str = "ours", records: bool = False, dropout: float = 0.1):
    return build_model(ModelConfig(kind=kind, text_dim=16, hidden=32, ff=64, dropout=dropout,
                                   relations=len(data.vocab.relations), object_records=records))


@pytest.mark.parametrize("kind, records", VARIANTS)
def test_every_model_gives_masked_step_logits(kind, records):
    data = small_dataset(10)
    inputs, targets = collate(data.splits["train"][:3], data.vocab, _embed)
    model = _small_model(data, kind, records)
    ctx = model.context(inputs)
    start = model.start(ctx)
    m, state = model.step(ctx, start, None, 0)
    logits = model.logits(ctx, state, m)
    assert m.shape == (3, 32) and logits.actions.shape == (3, 10) and logits.stop.shape == (3,)
    assert torch.isinf(logits.objects[~inputs.candidate_mask]).all()
    assert torch.isfinite(logits.objects[inputs.candidate_mask]).all()
    loss, parts = model.loss(inputs, targets)
    loss.backward()
    assert torch.isfinite(loss) and set(parts) == {"actions", "object", "relation", "target", "stop"}
    outputs, biases = model.teacher(ctx, targets)
    assert torch.stack(outputs, 1).shape == (3, targets.stop.shape[1], 32)
    assert all(b.shape == (3, inputs.candidates.shape[1]) for b in biases)


@pytest.mark.parametrize("kind", ["ours", "mem"])
def test_object_records_note_only_the_ingredient_acted_on(kind):
    """A record is written for an input ingredient that a subgoal acted on, and for nothing
    else (a kitchen object or product, or no object); the pointer reads exactly those."""
    data = small_dataset(10)
    inputs, _ = collate(data.splits["train"][:3], data.vocab, _embed)
    model = _small_model(data, kind, records=True).eval()
    n = inputs.ingredients.shape[1]
    with torch.no_grad():
        ctx = model.context(inputs)
        m, state = model.step(ctx, model.start(ctx), None, 0)
        assert not model.record_logits(ctx, state, model.heads.norm(m)).any()  # nothing done yet
        acted_on = torch.tensor([1, n, IGNORE])  # an ingredient; the first fixed candidate; none
        state = model.record(state, acted_on, torch.randn(3, 32))
        written = state.records.abs().sum(-1) > 0
        expected = torch.zeros(3, n, dtype=torch.bool)
        expected[0, 1] = True
        assert torch.equal(written, expected)
        read = model.record_logits(ctx, state, model.heads.norm(m))
        assert read.shape == inputs.candidate_mask.shape
        assert torch.equal(read != 0, torch.nn.functional.pad(expected, (0, read.shape[1] - n)))


@pytest.mark.parametrize("kind", ["ours", "mem"])
def test_decoding_step_by_step_gives_the_teachers_logits_with_object_records(kind):
    """Decoding (lookup tables, a record after every choice) and training (the teacher over
    gold subgoals) must see the same object logits, or the model decodes what it never
    learned."""
    data = small_dataset(10)
    inputs, targets = collate(data.splits["train"][:3], data.vocab, _embed)
    model = _small_model(data, kind, records=True, dropout=0.0).eval()
    with torch.no_grad():
        plain = model.context(inputs)
        outputs, records = model.teacher(plain, targets)
        normed = model.heads.norm(torch.stack(outputs, 1))
        taught = model.heads(normed, plain, torch.stack(records, 1)).objects
        fast = _fast(model, inputs)
        ctx = fast.context(inputs)
        state, prev = fast.start(ctx), None
        for t in range(targets.stop.shape[1]):
            if t:
                prev = _gold_row(fast, ctx, targets, t - 1)
                state = fast.record(state, targets.objects[:, t - 1], prev)
            m, state = fast.step(ctx, state, prev, t)
            stepped = fast.logits(ctx, state, m).objects
            finite = torch.isfinite(stepped)
            assert torch.equal(finite, torch.isfinite(taught[:, t]))
            assert torch.allclose(stepped[finite], taught[:, t][finite], atol=1e-5)
        assert state.records.abs().sum() > 0


def test_transformer_teacher_matches_its_step_by_step_decoding():
    data = small_dataset(10)
    inputs, targets = collate(data.splits["train"][:2], data.vocab, _embed)
    model = build_model(ModelConfig(kind="trnsf", text_dim=16, hidden=32, ff=64, dropout=0.0)).eval()
    ctx = model.context(inputs)
    parallel = torch.stack(model.teacher(ctx, targets)[0], 1)
    sequential = torch.stack(super(type(model), model).teacher(ctx, targets)[0], 1)
    assert torch.allclose(parallel, sequential, atol=1e-4)


def _fast(model, inputs, generic: bool = False) -> FastDecoder:
    """The model's fast path, its fixed candidates those of `inputs`; `generic`: the base
    FastDecoder, which reads the feedback and the pointers alone from the tables."""
    fixed = inputs.candidates[0, inputs.ingredients.shape[1]:]
    if generic:
        return FastDecoder(model, FastDecoder.shared_tables(model, fixed))
    return FastDecoder.from_model(model, fixed)


def _gold_row(fast, ctx, targets, t):
    return fast.feedback(ctx, targets.actions[:, t], targets.objects[:, t].clamp(min=0),
                         targets.relations[:, t].clamp(min=0), targets.targets[:, t].clamp(min=0))


def _assert_same_logits(plain, fast):
    for field in ("actions", "objects", "relations", "targets", "stop"):
        a, b = getattr(plain, field), getattr(fast, field)
        assert torch.equal(torch.isinf(a), torch.isinf(b)), field
        assert torch.allclose(a[torch.isfinite(a)], b[torch.isfinite(b)], atol=1e-5), field


@pytest.mark.parametrize("generic", [False, True])
@pytest.mark.parametrize("kind, records, legacy", [(*v, False) for v in VARIANTS] + [("ours", False, True)])
def test_fast_decoding_gives_the_reference_models_logits_feedback_and_steps(kind, records, legacy, generic):
    """The fast path's tables are an algebraic shortcut: the step logits, the feedback, what
    every reader makes of it, the next steps' outputs and the records must equal the
    reference model's (legacy: ours as first shipped, without step positions and with the
    gate reading e_tgt)."""
    data = small_dataset(10)
    inputs, targets = collate(data.splits["train"][:3], data.vocab, _embed)
    model = _small_model(data, kind, records, dropout=0.0)
    if legacy:
        model = build_model(replace(model.config, step_positions=False, gate_reads_query=False))
    model.eval()
    with torch.no_grad():
        fast = _fast(model, inputs, generic)
        plain, ctx = model.context(inputs), fast.context(inputs)
        assert set(fast.shared.columns) == set(type(fast).readers(model))
        assert generic or kind not in ("ours", "mem") or "attend" in fast.shared.columns
        states, prevs = (model.start(plain), fast.start(ctx)), (None, None)
        for t in range(3):
            (m, plain_state), (m_fast, fast_state) = (model.step(plain, states[0], prevs[0], t),
                                                      fast.step(ctx, states[1], prevs[1], t))
            assert torch.allclose(m, m_fast, atol=1e-5)
            _assert_same_logits(model.logits(plain, plain_state, m), fast.logits(ctx, fast_state, m))
            prevs = (model.gold_feedback(plain, targets, t), _gold_row(fast, ctx, targets, t))
            assert torch.allclose(prevs[0], fast.vector(prevs[1]), atol=1e-5)
            for reader, weight in type(fast).readers(model).items():
                bias = torch.randn(weight.shape[0])
                assert torch.allclose(fast.read(prevs[1], reader, bias), F.linear(prevs[0], weight, bias),
                                      atol=1e-5)
            states = (model.record(plain_state, targets.objects[:, t], prevs[0]),
                      fast.record(fast_state, targets.objects[:, t], prevs[1]))
            if records:
                assert torch.allclose(states[0].records, states[1].records, atol=1e-5)


def test_the_proposer_decodes_on_its_models_fast_path(untrained):
    _, proposer = untrained
    assert type(proposer.fast).__name__ == "FastGatedMemory" and proposer.fast.model is proposer.model
    assert set(proposer.fast.shared.columns) == {"attend", "gates"}


def test_gru_from_gates_is_the_gru_cell():
    cell = torch.nn.GRUCell(8, 8)
    x, h = torch.randn(2, 8), torch.randn(2, 8)
    gates_in = F.linear(x, cell.weight_ih, cell.bias_ih)
    gates_hidden = F.linear(h, cell.weight_hh, cell.bias_hh)
    assert torch.allclose(gru_from_gates(gates_in, gates_hidden, h), cell(x, h), atol=1e-6)


def test_a_first_record_update_is_the_record_gru_on_a_zero_record():
    """The fast path skips reading W_hh for an untouched (zero) record; it must be the same update."""
    data = small_dataset(10)
    inputs, _ = collate(data.splits["train"][:3], data.vocab, _embed)
    model = _small_model(data, "ours", records=True).eval()
    fast = _fast(model, inputs)
    done = torch.randn(3, 32)
    row = torch.cat([done, done @ fast.shared.readers], -1)  # the row a feedback `done` has in decoding
    for old in (torch.zeros(3, 32), torch.randn(3, 32)):
        assert torch.allclose(fast.update_record(old, row), model.record_gru(done, old), atol=1e-6)


def test_unknown_model_is_named():
    with pytest.raises(UnknownNameError, match="lstm"):
        build_model(ModelConfig(kind="lstm"))
    with pytest.raises(InvalidInputError, match="lstm"):
        TrainOptions(model="lstm").check()


def test_tiny_training_run_overfits_to_every_sample(tiny):
    data, proposer = tiny
    train = data.splits["train"]
    plans = proposer.greedy(proposer.inputs([s.recipe for s in train], [s.ingredients for s in train]))
    assert [p.subgoals for p in plans] == [s.subgoals for s in train]
    best = proposer.propose(train[0].recipe, list(train[0].ingredients))[0]
    assert best.subgoals == train[0].subgoals and best.score <= 0
    [beam] = proposer.propose(train[0].recipe, list(train[0].ingredients), beams=2)[:1]
    assert beam.subgoals == train[0].subgoals


def test_an_unseen_recipe_is_proposed_as_the_nearest_recipe_trained_on(tiny):
    data, proposer = tiny
    assert proposer.known is not None and proposer.known.trained == {"pancake", "green salad"}
    unseen = data.splits["unseen"][0]  # buttered toast, never trained on
    vectors = F.normalize(_embed([unseen.recipe, "green salad", "pancake"]), dim=-1)
    nearest = ("green salad", "pancake")[int((vectors[1:] @ vectors[0]).argmax())]
    assert proposer.planned_as([unseen.recipe, "pancake"]) == [nearest, "pancake"]
    asked, as_nearest = (proposer.propose(name, list(unseen.ingredients))[0].subgoals
                         for name in (unseen.recipe, nearest))
    assert asked == as_nearest


def test_a_checkpoint_without_its_recipes_asks_every_name_as_given(untrained):
    _, proposer = untrained
    assert proposer.known is None
    assert proposer.planned_as(["a dish nobody wrote down"]) == ["a dish nobody wrote down"]


def test_beam_returns_k_sorted_candidates_with_masks(untrained):
    data, proposer = untrained
    sample = data.splits["train"][0]
    candidates = proposer.propose(sample.recipe, list(sample.ingredients), beams=3, max_steps=40)
    assert 1 < len(candidates) <= 3
    scores = [c.score for c in candidates]
    assert scores == sorted(scores, reverse=True) and all(s <= 0 for s in scores)
    allowed = set(sample.ingredients) | set(data.vocab.fixed)
    for c in candidates:
        assert c.subgoals  # no stop before the first step
        assert all(g.object in allowed and g.target in allowed for g in c.subgoals)
    assert len(proposer.propose(sample.recipe, list(sample.ingredients), max_steps=2)[0].subgoals) <= 2


def test_step_scores_are_the_log_probabilities_of_each_choice(untrained):
    """Decoding scores an action set as the sum of its skills' log sigmoid and the other
    skills' log sigmoid of minus the logit, and stopping against going on likewise."""
    _, proposer = untrained
    sets = proposer.action_sets
    logits = StepLogits(torch.randn(3, sets.shape[1]) * 5, torch.randn(3, 7), torch.randn(3, 5),
                        torch.randn(3, 7), torch.randn(3) * 5)
    scores = proposer._scores(logits, t=1)
    expected = F.logsigmoid(logits.actions) @ sets.T + F.logsigmoid(-logits.actions) @ (1 - sets).T
    assert torch.allclose(scores.actions, expected, atol=1e-5)
    assert torch.allclose(scores.go, F.logsigmoid(-logits.stop), atol=1e-6)


def test_unknown_recipe_and_ingredient_names_are_fine(untrained):
    _, proposer = untrained
    [best] = proposer.propose("a dish nobody wrote down", ["quinoa", "kale"], max_steps=5)
    assert all(isinstance(g.object, str) for g in best.subgoals)


@pytest.mark.parametrize("ingredients,match", [
    ([], "empty"), (["milk", " "], "blank"), (["milk", "milk"], "twice"), (["milk", 3], "3"),
    ([f"item {i}" for i in range(501)], "501"), ("milk", "list"),
])
def test_bad_ingredients_are_named(untrained, ingredients, match):
    _, proposer = untrained
    with pytest.raises(InvalidInputError, match=match):
        proposer.propose("pancake", ingredients)


def test_bad_recipe_and_beams_are_named(untrained):
    _, proposer = untrained
    with pytest.raises(InvalidInputError, match="recipe name"):
        proposer.propose("  ", ["milk"])
    with pytest.raises(InvalidInputError, match="beams"):
        proposer.propose("pancake", ["milk"], beams=0)


def test_checkpoint_is_fp16_and_resumes(tmp_path):
    data = small_dataset(4)
    table = embedding_table(data, "hash", _cache())
    options = TrainOptions(epochs=1, batch_size=8, hidden=32, progress=False, encoder="hash",
                           out=tmp_path / "m.pt")
    fit(options, data, table)
    stored = torch.load(tmp_path / "m.pt", weights_only=True)
    assert all(v.dtype == torch.float16 for v in stored["state_dict"].values() if v.is_floating_point())
    path = fit(TrainOptions(**{**options.__dict__, "epochs": 2, "resume": True}), data, table)
    assert [h["epoch"] for h in load_proposer(path).meta["history"]] == [1, 2]
    with pytest.raises(InvalidInputError, match="other options"):  # another budget never resumes
        fit(TrainOptions(**{**options.__dict__, "epochs": 3, "resume": True, "lr": 1e-2}), data, table)
    with pytest.raises(UnknownNameError, match="nowhere"):
        load_proposer(Path("/nowhere/x.pt"))


def test_a_resume_file_of_another_architecture_is_refused(tmp_path, monkeypatch):
    data = small_dataset(4)
    table = embedding_table(data, "hash", _cache())
    options = TrainOptions(epochs=1, batch_size=8, hidden=32, progress=False, encoder="hash",
                           out=tmp_path / "m.pt")
    fit(options, data, table)
    import learned.train
    for changed in ({"step_positions": False}, {"gate_reads_query": False}):  # other shapes; the same
        monkeypatch.setattr(learned.train, "ModelConfig", partial(ModelConfig, **changed))
        with pytest.raises(InvalidInputError, match="another model configuration"):
            fit(TrainOptions(**{**options.__dict__, "epochs": 2, "resume": True}), data, table)


def test_a_checkpoint_written_before_a_config_field_loads_as_its_model_was(tmp_path):
    """Fields added since (step positions, the gate reading the query, object records) take
    the value the old model had, not today's default: the same weights mean another model
    otherwise."""
    data = small_dataset(4)
    table = embedding_table(data, "hash", _cache())
    options = TrainOptions(epochs=1, batch_size=8, hidden=32, progress=False, encoder="hash",
                           out=tmp_path / "m.pt")
    path = fit(options, data, table)
    stored = torch.load(path, weights_only=True)
    fields = ("gate_reads_query", "step_positions", "object_records")
    assert all(stored["config"][f] for f in fields)
    for f in fields:
        del stored["config"][f]
    stored["state_dict"] = {k: v for k, v in stored["state_dict"].items()
                            if not k.startswith(("position.", "record_"))}
    torch.save(stored, tmp_path / "old.pt")
    config = load_proposer(tmp_path / "old.pt").model.config
    assert not any(getattr(config, f) for f in fields)


def test_training_records_the_line_memory_of_its_training_split(tiny):
    data, proposer = tiny
    assert proposer.memory == line_memory(data.splits["train"]) and proposer.memory.lines


def test_remember_gives_a_checkpoint_from_before_the_memory_the_one_training_records(tmp_path):
    data = small_dataset(4)
    path = fit(TrainOptions(epochs=1, batch_size=8, hidden=32, progress=False, encoder="hash",
                            out=tmp_path / "m.pt"), data, embedding_table(data, "hash", _cache()))
    stored = torch.load(path, weights_only=True)
    recorded = stored["meta"].pop("lines")
    torch.save(stored, tmp_path / "old.pt")
    assert remember(tmp_path / "old.pt", data).to_dict() == recorded
    assert torch.load(tmp_path / "old.pt", weights_only=True)["meta"]["lines"] == recorded
    del stored["meta"]["recipes"]
    torch.save(stored, tmp_path / "older.pt")
    with pytest.raises(InvalidInputError, match="older.pt: no record of the recipes"):
        remember(tmp_path / "older.pt", data)
