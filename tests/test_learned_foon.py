"""The names a recipe defines as candidates (learned/batch.py), FOON-111 as training data
(learned/foon_data.py, learned/dataset.py) and its evaluation (learned/evaluate.py), the
source-grouped batches and the warm start of training (learned/train.py)."""

from __future__ import annotations

import random
from dataclasses import dataclass, field, replace

import pytest
import torch

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.substitutions import required_affordances
from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.foon.format import read_subgraph
from domains.foon.split import DEVELOP, HELD_OUT
from domains.recipe import UNSEEN, Recipe
from foon_samples import CUT_AND_SPRINKLED_LEMON
from hybridplan.resolve import NameResolver
from learned.augment import ALTERNATIVES
from learned.baselines import build_model
from learned.batch import IGNORE, collate
from learned.checkpoint import Checkpoint, load_checkpoint
from learned.dataset import FOON_TEST, TRAIN, DatasetOptions, build_dataset, dataset_card
from learned.decode import Proposer
from learned.evaluate import evaluate, evaluate_foon
from learned.fast_decode import FastDecoder
from learned.foon_data import foon_recipe, nearest_stand_ins, read_foon
from learned.model import ModelConfig
from learned.train import TrainOptions, _batches, embedding_table, fit
from test_compiled_decode import _assert_same, _reference
from test_learned_dataset import HashEncoder, synthetic_kb
from test_learned_model import _assert_same_logits, _cache, _embed, _gold_row
from verify.metrics import score

P, POUR, MIX = ("pick-and-place",), ("pour",), ("mix",)


@dataclass(frozen=True)
class FakeFoon:
    name: str
    file: str
    part: str
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]
    defined: tuple[str, ...]
    roles: dict = field(default_factory=dict)


def _wrap(part: str, file: str = "0001-wrap.txt") -> FakeFoon:
    """A FOON-like recipe whose product ("tortilla wrap") no fixed candidate names."""
    s = (Subgoal(P, "tortilla", "on", "cutting board"), Subgoal(POUR, "salsa", "on", "tortilla"),
         Subgoal(P, "cheese", "on", "tortilla"), Subgoal(MIX, "tortilla wrap", "on", "cutting board"),
         Subgoal(P, "tortilla wrap", "on", "serving plate"))
    return FakeFoon("tortilla wrap", file, part, ("tortilla", "salsa", "cheese"), s,
                    ("cutting board", "serving plate", "tortilla wrap"),
                    {"cheese": ("cheddar", "arugula"), "salsa": ("pesto",)})


def _with_foon(draws: int = 40):
    recipes, roles, held = synthetic_kb()
    foon = [_wrap(DEVELOP), _wrap(HELD_OUT, "0002-kept.txt")]
    options = DatasetOptions(seed=0, samples_per_recipe=10, unseen_per_recipe=5, foon_per_recipe=draws)
    return build_dataset(recipes, roles, held, options, foon), build_dataset(recipes, roles, held, options)


def test_defined_names_follow_the_ingredients_and_are_the_gold_pointers():
    data, _ = _with_foon()
    foon = [s for s in data.splits[TRAIN] if s.defined][:3]
    plain = [s for s in data.splits[TRAIN] if not s.defined][:2]
    inputs, targets = collate(foon + plain, data.vocab, _embed)
    n, fixed = max(len(s.ingredients) for s in foon + plain), len(data.vocab.fixed)
    new = [d for d in foon[0].defined if d not in data.vocab.fixed]
    assert "tortilla wrap" in new and "tortilla wrap" not in data.vocab.fixed  # per recipe, not fixed
    assert inputs.defined == len(new) and inputs.own == n + len(new)
    assert inputs.candidates.shape[1] == n + len(new) + fixed
    for b in range(len(foon)):
        assert inputs.names[b][n:n + len(new)] == new and inputs.candidate_mask[b, n:n + len(new)].all()
        assert torch.equal(inputs.candidates[b, n], _embed([new[0]])[0])
    for b in range(len(foon), len(foon) + len(plain)):  # a request without defined names cannot choose one
        assert not inputs.candidate_mask[b, n:n + len(new)].any()
    assert (targets.objects[targets.step_mask] != IGNORE).all()
    assert (targets.targets[targets.step_mask] != IGNORE).all()
    wrapped = [inputs.names[b][targets.objects[b, k]] for b in range(3) for k in range(5)]
    assert "tortilla wrap" in wrapped


def test_a_defined_name_already_an_ingredient_or_fixed_is_not_given_twice():
    data, _ = _with_foon()
    sample = replace(next(s for s in data.splits[TRAIN] if s.defined),
                     defined=("cutting board", "tortilla wrap", next(iter(data.vocab.fixed))))
    sample = replace(sample, defined=(*sample.defined, sample.ingredients[0]))
    inputs, _ = collate([sample], data.vocab, _embed)
    assert inputs.defined == 1 and inputs.names[0].count("tortilla wrap") == 1
    assert inputs.names[0].count(sample.ingredients[0]) == 1


def _model(data, records: bool = True):
    torch.manual_seed(4)
    model = build_model(ModelConfig(text_dim=16, hidden=32, ff=64, dropout=0.0, object_records=records,
                                    relations=len(data.vocab.relations))).eval()
    with torch.no_grad():  # an untrained model stops at once; make its plans long
        model.heads.stop.bias.fill_(-4.0)
    return model


@pytest.mark.parametrize("records", [True, False])
def test_fast_path_and_graph_decode_defined_names_as_the_reference_model(records):
    data, _ = _with_foon()
    samples = [s for s in data.splits[TRAIN] if s.defined][:3] + data.splits[TRAIN][:2]
    inputs, targets = collate(samples, data.vocab, _embed)
    model = _model(data, records)
    with torch.no_grad():
        fast = FastDecoder.from_model(model, inputs.candidates[0, inputs.own:])
        plain, ctx = model.context(inputs), fast.context(inputs)
        states, prevs = (model.start(plain), fast.start(ctx)), (None, None)
        for t in range(4):
            (m, plain_state), (m_fast, fast_state) = (model.step(plain, states[0], prevs[0], t),
                                                      fast.step(ctx, states[1], prevs[1], t))
            assert torch.allclose(m, m_fast, atol=1e-5)
            _assert_same_logits(model.logits(plain, plain_state, m), fast.logits(ctx, fast_state, m))
            prevs = (model.gold_feedback(plain, targets, t), _gold_row(fast, ctx, targets, t))
            states = (model.record(plain_state, targets.objects[:, t], prevs[0]),
                      fast.record(fast_state, targets.objects[:, t], prevs[1]))
    proposer = Proposer(Checkpoint(model, data.vocab, "hash", embedding_table(data, "hash", _cache())),
                        _cache())
    batch = proposer.inputs([s.recipe for s in samples], [s.ingredients for s in samples],
                            [s.defined for s in samples])
    greedy = proposer.greedy(batch, 20)
    _assert_same(greedy, proposer.greedy_eager(batch, 20))
    _assert_same(greedy, _reference(proposer).greedy_eager(batch, 20))
    one = samples[0]
    beams = proposer.propose(one.recipe, list(one.ingredients), beams=3, max_steps=20, defined=one.defined)
    _assert_same(beams, proposer.beam_eager(proposer.inputs([one.recipe], [one.ingredients], [one.defined]),
                                            3, 20))


def test_bad_defined_names_are_named():
    data, _ = _with_foon()
    proposer = Proposer(Checkpoint(_model(data), data.vocab, "hash", embedding_table(data, "hash", _cache())),
                        _cache())
    with pytest.raises(InvalidInputError, match="defined names must be a list"):
        proposer.propose("tortilla wrap", ["salsa"], defined="tortilla wrap")
    with pytest.raises(InvalidInputError, match="defined name"):
        proposer.propose("tortilla wrap", ["salsa"], defined=["  "])


def test_foon_develop_recipes_are_drawn_held_out_ones_never_and_the_project_draws_stay():
    data, plain = _with_foon(draws=60)
    held = synthetic_kb()[2]
    foon_train = [s for s in data.splits[TRAIN] if s.defined]
    assert foon_train and data.splits[FOON_TEST]
    assert len(foon_train) + len(data.splits[FOON_TEST]) == 60  # the develop recipe's draws alone
    assert all(not held & set(s.ingredients) for s in data.splits[TRAIN])
    assert all(held & set(s.ingredients) for s in data.splits[FOON_TEST])
    for name in ("test", "unseen"):
        assert data.splits[name] == plain.splits[name]
    assert [s for s in data.splits[TRAIN] if not s.defined] == plain.splits[TRAIN]
    renamed = {alt for s in foon_train for _, alt in s.substitutions}
    assert renamed and renamed <= {"cheddar", "pesto"}
    for s in foon_train:
        named = {n for g in s.subgoals for n in (g.object, g.target)}
        mapping = dict(s.substitutions)
        assert set(s.ingredients) == {mapping.get(i, i) for i in _wrap(DEVELOP).ingredients}
        assert all(alt in named and role not in named for role, alt in s.substitutions)
    card = dataset_card(data, "hybridplan train --foon-dir X")
    assert "foon-test" in card and "DEVELOP" in card
    assert "FOON-111" not in dataset_card(plain, "hybridplan train")


def test_batches_never_mix_sources_and_one_source_is_the_plain_split():
    groups = [0] * 50 + [1] * 13
    batches = _batches(groups, 8, random.Random(3))
    assert sorted(i for b in batches for i in b) == list(range(63))
    assert all(len({groups[i] for i in b}) == 1 for b in batches)
    rng, order = random.Random(3), list(range(20))
    rng.shuffle(order)
    assert _batches([0] * 20, 8, random.Random(3)) == [order[:8], order[8:16], order[16:]]


def test_training_starts_from_a_checkpoint_given_and_refuses_another_model(tmp_path):
    data, _ = _with_foon()
    table = embedding_table(data, "hash", _cache())
    options = TrainOptions(epochs=1, batch_size=16, hidden=32, progress=False, encoder="hash",
                           out=tmp_path / "a.pt")
    first = fit(options, data, table)
    zero = fit(replace(options, out=tmp_path / "b.pt", lr=1e-12, init=first), data, table)
    assert load_checkpoint(zero).meta["init"]["train_samples"] == load_checkpoint(first).meta["train_samples"]
    a, b = load_checkpoint(first).model.state_dict(), load_checkpoint(zero).model.state_dict()
    assert all(torch.allclose(a[k], b[k], atol=1e-2) for k in a)  # a vanishing step from the same start
    with pytest.raises(InvalidInputError, match="init"):
        fit(replace(options, out=tmp_path / "c.pt", hidden=16, init=first), data, table)


def test_foon_unseen_ingredients_are_evaluated_where_the_data_has_them():
    data, plain = _with_foon()
    proposer = Proposer(Checkpoint(_model(data), data.vocab, "hash", embedding_table(data, "hash", _cache())),
                        _cache())
    result = evaluate(proposer, data, score)
    assert 0.0 <= result["foon_unseen_ingredients"] <= 1.0
    assert result["samples"]["foon_unseen_ingredients"] == len(data.splits[FOON_TEST])
    assert "foon_unseen_ingredients" not in evaluate(proposer, plain, score)


def test_every_gold_name_of_a_foon_recipe_is_choosable(foon_dir):
    recipes, skipped = read_foon(foon_dir, NameResolver().similarities)
    assert len(recipes) + len(skipped) == len(list((foon_dir / "subgraphs").glob("*.txt")))
    assert len(recipes) > 70 and all(s.reason for s in skipped)
    assert {r.part for r in recipes} == {DEVELOP, HELD_OUT}
    from domains.cooking.kitchen import DEFAULT_KITCHEN

    kitchen = set(DEFAULT_KITCHEN.names())
    for r in recipes:
        assert not set(r.defined) & set(r.ingredients)
        named = {n for g in r.subgoals for n in (g.object, g.target)}
        assert named <= set(r.ingredients) | set(r.defined) | kitchen, r.name
        for role, alternatives in r.roles.items():
            assert role in r.ingredients and not set(alternatives) & (set(r.ingredients) | set(r.defined))
            assert 1 <= len(alternatives) <= ALTERNATIVES
            assert {CATALOGUE[a].kind for a in alternatives} == {CATALOGUE[role].kind}


def test_foon_evaluation_reports_every_recipe_that_compiles_per_part(foon_dir):
    recipes, roles, held = synthetic_kb()
    data = build_dataset(recipes, roles, held, DatasetOptions(samples_per_recipe=5, unseen_per_recipe=2))
    model = _model(data)
    with torch.no_grad():
        model.heads.stop.bias.fill_(4.0)  # one subgoal a plan: the point is the report, not the plans
    cache = _cache()
    proposer = Proposer(Checkpoint(model, data.vocab, "hash", embedding_table(data, "hash", cache)), cache)
    proposer.cache.factory = lambda name: HashEncoder()
    result = evaluate_foon(proposer, *read_foon(foon_dir, NameResolver().similarities), score)
    parts = result["parts"]
    assert result["recipes"] == parts[DEVELOP]["recipes"] + parts[HELD_OUT]["recipes"] > 70
    assert result["recipes"] + len(result["skipped"]) == len(list((foon_dir / "subgraphs").glob("*.txt")))
    for block in (result, *parts.values()):
        assert 0.0 <= block["success"] <= 1.0 and 0.0 <= block["whole_plan_exact"] <= 1.0


def test_bad_foon_training_options_exit_2_with_one_line(capsys, tmp_path):
    from hybridplan.cli import main

    for args, word in ((["--foon-per-recipe", "0"], "--foon-per-recipe"), (["--replay", "10"], "replay"),
                       (["--foon-dir", str(tmp_path / "nowhere")], "nowhere")):
        assert main(["train", *args, "--out", str(tmp_path / "x.pt"), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert word in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_train_with_foon_then_evaluate_foon_json(capsys, tmp_path, foon_dir):
    import json

    from hybridplan.cli import main

    out = tmp_path / "tiny.pt"
    # a seed of its own, so the default dataset cache (seed 0) is left alone
    assert main(["train", "--seed", "7", "--samples-per-recipe", "2", "--foon-dir", str(foon_dir),
                 "--foon-per-recipe", "2", "--epochs", "1", "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["evaluate", "--model", str(out), "--json", "--foon-dir", str(foon_dir)]) == 0
    result = json.loads(capsys.readouterr().out)
    foon = result["foon"]
    assert set(foon) == {"recipes", "success", "whole_plan_exact", "skipped", "parts"}
    assert set(foon["parts"]) == {DEVELOP, HELD_OUT} and foon["recipes"] > 70
    assert 0.0 <= result["foon_unseen_ingredients"] <= 1.0


def test_a_fine_tuned_checkpoint_lends_no_table_row():
    from hybridplan.commands.evaluate import _check_same_budget

    meta = {"options": {"epochs": "2", "lr": "0.0001", "init": "data/models/ours.pt"}}
    with pytest.raises(InvalidInputError, match="fine-tuned"):
        _check_same_budget(meta, TrainOptions(epochs=2, lr=1e-4))


def test_a_stand_in_is_asked_what_the_original_affords_and_no_more(tmp_path):
    path = tmp_path / "0001-lemon_pot.txt"
    path.write_text(CUT_AND_SPRINKLED_LEMON)
    subgraph = read_subgraph(path)
    recipe = foon_recipe(subgraph, path.name, DEVELOP, NameResolver().similarities)
    asked = required_affordances(Recipe(recipe.name, subgraph, split=UNSEEN), "lemon")
    assert {"cuttable", "sprinklable"} <= asked
    assert "sprinklable" not in CATALOGUE["lemon"].affordances
    alternatives = recipe.roles["lemon"]
    assert "lime" in alternatives  # a fruit that does all a lemon does
    assert alternatives and all(CATALOGUE[a].affords("cuttable") for a in alternatives)
    assert "raisins" not in alternatives  # a fruit that cannot be cut


def test_stand_ins_are_the_nearest_few_of_the_kind_that_do_what_is_asked():
    nearness = {"lime": 3.0, "orange": 2.5, "raisins": 2.0, "grape": 1.0, "lemon curd": 5.0}

    def similarities(names, choices):
        return torch.tensor([[nearness.get(c, 0.0) for c in choices] for _ in names])

    assert not CATALOGUE["raisins"].affords("cuttable") and CATALOGUE["grape"].affords("cuttable")
    found = nearest_stand_ins("lemon", "fruit", frozenset({"cuttable"}), {"orange"}, similarities, limit=2)
    assert found == ("lime", "grape")  # orange excluded, raisins not cuttable, lemon curd no catalogue name
    assert len(nearest_stand_ins("lemon", "fruit", frozenset(), set(), similarities)) == ALTERNATIVES
    assert nearest_stand_ins("lemon", "fruit", frozenset({"crackable"}), set(), similarities) == ()
