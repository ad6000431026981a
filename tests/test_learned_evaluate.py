"""Evaluation plumbing on the synthetic knowledge base, and FOON-111 sample extraction."""

from __future__ import annotations

import json

from hybridplan.resolve import NameResolver
from learned.baselines import build_model
from learned.checkpoint import Checkpoint
from learned.decode import Proposer
from learned.embedding_cache import EmbeddingCache
from learned.evaluate import evaluate, evaluate_draws, generate, save_results
from learned.foon_data import foon_recipe_name, read_foon
from learned.model import ModelConfig
from learned.train import embedding_table
from test_learned_dataset import HashEncoder, small_dataset
from verify.metrics import score


def _proposer(data) -> Proposer:
    cache = EmbeddingCache("hash", root=None, factory=lambda name: HashEncoder())
    config = ModelConfig(text_dim=16, hidden=32, ff=64, relations=len(data.vocab.relations))
    model = build_model(config).eval()
    return Proposer(Checkpoint(model, data.vocab, "hash", embedding_table(data, "hash", cache)), cache)


def test_evaluate_reports_both_splits_in_range():
    data = small_dataset(10)
    result = evaluate(_proposer(data), data, score, "ours")
    assert result["model"] == "ours"
    for key in ("unseen_ingredients", "unseen_recipes", "whole_plan_exact"):
        assert 0.0 <= result[key] <= 1.0
    assert result["samples"]["unseen_recipes"] == len(data.splits["unseen"])


def test_each_draw_is_scored_apart_for_each_model():
    data = small_dataset(10)
    test = data.splits["test"]
    proposer = _proposer(data)
    rates = evaluate_draws({"a": proposer, "b": proposer}, [test, test[:2]], score)
    assert set(rates) == {"a", "b"} and rates["a"] == rates["b"]
    assert rates["a"][0] == evaluate(proposer, data, score)["unseen_ingredients"]
    pairs = zip(generate(proposer, test[:2]), [s.subgoals for s in test[:2]], strict=True)
    assert rates["a"][1] == score(pairs).success_rate


def test_batched_greedy_matches_one_at_a_time():
    data = small_dataset(10)
    proposer = _proposer(data)
    samples = data.splits["test"][:3] + data.splits["unseen"][:2]
    batched = generate(proposer, samples, batch=4, max_steps=12)
    single = [proposer.propose(s.recipe, list(s.ingredients), max_steps=12)[0].subgoals for s in samples]
    assert batched == single


def test_results_file_records_the_command(tmp_path):
    path = save_results("table1", {"ours": {"unseen_ingredients": 1.0}}, "hybridplan evaluate --all-models",
                        tmp_path)
    assert json.loads(path.read_text())["command"] == "hybridplan evaluate --all-models"


def test_foon_samples_are_read_at_run_time(foon_dir):
    recipes, skipped = read_foon(foon_dir, NameResolver().similarities)
    samples = [r.sample() for r in recipes]
    assert len(samples) + len(skipped) == len(list((foon_dir / "subgraphs").glob("*.txt")))
    assert len(samples) > 50
    assert all(s.subgoals and s.ingredients for s in samples)
    assert all(len(set(s.ingredients)) == len(s.ingredients) for s in samples)
    assert foon_recipe_name("0001-whipped_cream") == "whipped cream"
    assert foon_recipe_name("ACT-0024-tuna_sandwich-1") == "tuna sandwich"  # no code, no variant number


def test_compare_and_size_ablation_train_every_model_under_one_budget(tmp_path):
    from learned.evaluate import compare_models, size_ablation
    from learned.train import TrainOptions

    data = small_dataset(6)
    cache = EmbeddingCache("hash", root=None, factory=lambda name: HashEncoder())
    table = embedding_table(data, "hash", cache)
    options = TrainOptions(epochs=1, batch_size=16, hidden=32, progress=False, encoder="hash")
    table1 = compare_models(options, data, score, out_dir=tmp_path, table=table)
    assert list(table1) == ["rnn", "trnsf", "mem", "ours"]
    assert all(0.0 <= r["unseen_ingredients"] <= 1.0 for r in table1.values())
    sizes = size_ablation(options, data, score, sizes=(4, 8), out_dir=tmp_path, table=table)
    assert list(sizes) == ["4", "8"]


def test_encoder_ablation_takes_a_row_already_measured_under_its_budget(tmp_path):
    from learned.evaluate import encoder_ablation
    from learned.train import TrainOptions

    shipped = {"model": "ours", "unseen_ingredients": 0.5, "checkpoint": True}
    options = TrainOptions(epochs=1, batch_size=16, hidden=32, progress=False, encoder="hash")
    rows = encoder_ablation(options, small_dataset(6), score, encoders=("hash",), out_dir=tmp_path,
                            known={"hash": shipped})
    assert rows == {"hash": shipped}
    assert not list(tmp_path.iterdir())  # nothing trained


def test_records_ablation_trains_ours_and_mem_with_and_without_records(tmp_path):
    from learned.checkpoint import load_checkpoint
    from learned.evaluate import records_ablation
    from learned.train import TrainOptions

    data = small_dataset(6)
    cache = EmbeddingCache("hash", root=None, factory=lambda name: HashEncoder())
    table = embedding_table(data, "hash", cache)
    shipped = {"model": "ours", "unseen_ingredients": 0.5, "checkpoint": True}
    options = TrainOptions(epochs=1, batch_size=16, hidden=32, progress=False, encoder="hash")
    rows = records_ablation(options, data, score, out_dir=tmp_path, table=table, known={"ours": shipped})
    assert list(rows) == ["ours", "ours-no-records", "mem", "mem-records"] and rows["ours"] is shipped
    kept = {name: load_checkpoint(tmp_path / f"{name}.pt").model.config for name in list(rows)[1:]}
    kinds = [(c.kind, c.object_records) for c in kept.values()]
    assert kinds == [("ours", False), ("mem", False), ("mem", True)]
    assert not (tmp_path / "ours.pt").exists()  # the known row is not trained again


def test_table_one_retrains_each_model_for_its_pseudo_column(tmp_path):
    """With a retraining set, each model is fine-tuned from its own weights on it (its
    learned samples beside a replay of the project's) and its row gains "after"; `more`
    adds the figures measured above this layer to both rows."""
    from dataclasses import replace

    from learned.checkpoint import load_checkpoint
    from learned.dataset import Dataset
    from learned.evaluate import Retraining, compare_models
    from learned.train import TrainOptions

    data = small_dataset(6)
    learned = [replace(s, recipe="learned dish", defined=("learned mixture",))
               for s in data.splits["train"][:5]]
    retrain = Dataset(data.options, data.vocab, {**data.splits, "train": data.splits["train"] + learned})
    cache = EmbeddingCache("hash", root=None, factory=lambda name: HashEncoder())
    table = embedding_table(retrain, "hash", cache)
    options = TrainOptions(epochs=1, batch_size=16, hidden=32, progress=False, encoder="hash")
    rows = compare_models(options, data, score, models=("rnn",), out_dir=tmp_path, table=table,
                          more=lambda proposer: {"pseudo": 0.5}, retrain=Retraining(retrain, 1, 4))
    assert rows["rnn"]["pseudo"] == 0.5 and rows["rnn"]["after"]["pseudo"] == 0.5
    tuned = load_checkpoint(tmp_path / "rnn-retrained.pt")
    assert tuned.meta["train_samples"] == 4 + 5 and tuned.meta["options"]["init"] == str(tmp_path / "rnn.pt")
