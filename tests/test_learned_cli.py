"""`hybridplan train` and `hybridplan evaluate` end to end on the cooking knowledge base,
with a tiny budget, and their user errors (exit 2, one line)."""

from __future__ import annotations

import json

import pytest

from hybridplan.cli import main


def test_bad_options_exit_2_with_one_line(capsys, tmp_path):
    assert main(["train", "--epochs", "0", "--out", str(tmp_path / "x.pt")]) == 2
    err = capsys.readouterr().err
    assert "epochs" in err and len(err.strip().splitlines()) == 1
    assert main(["evaluate", "--model", str(tmp_path / "missing.pt")]) == 2
    assert "missing.pt" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exited:  # argparse's own usage error
        main(["evaluate", "--all-models", "--models", "rnn,lstm"])
    assert exited.value.code == 2 and "lstm" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exited:
        main(["evaluate", "--ablation", "size", "--sizes", "2000,0"])
    assert exited.value.code == 2 and "2000,0" in capsys.readouterr().err
    assert main(["evaluate", "--draws", "50"]) == 2
    assert "--draws 50" in capsys.readouterr().err
    assert main(["train", "--model", "trnsf", "--object-records", "--out", str(tmp_path / "x.pt")]) == 2
    err = capsys.readouterr().err
    assert "'trnsf' keeps no object records" in err and len(err.strip().splitlines()) == 1


def test_table_row_from_a_checkpoint_of_another_budget_is_refused_before_training(capsys):
    # The shipped model trained 5 epochs: a 1-epoch comparison cannot borrow its row.
    assert main(["evaluate", "--all-models", "--models", "rnn", "--epochs", "1"]) == 2
    err = capsys.readouterr().err
    assert "epochs" in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_train_then_evaluate_json(capsys, tmp_path):
    out = tmp_path / "tiny.pt"
    # a seed of its own, so the default dataset cache (seed 0) is left alone
    assert main(["train", "--seed", "7", "--samples-per-recipe", "2", "--epochs", "1", "--out", str(out),
                 "--quiet"]) == 0
    assert out.is_file()
    capsys.readouterr()
    assert main(["evaluate", "--model", str(out), "--json", "--draws", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["draws"]["seeds"] == [7, 8] and len(result["draws"]["unseen_ingredients"]["ours"]) == 2
    assert result["model"] == "ours"
    assert set(result) >= {"unseen_ingredients", "unseen_recipes", "whole_plan_exact"}
    assert all(0.0 <= result[k] <= 1.0 for k in ("unseen_ingredients", "unseen_recipes", "whole_plan_exact"))


def test_table_one_averages_each_model_before_and_after_retraining():
    from hybridplan.commands.evaluate import _table

    before = {"unseen_ingredients": 0.9, "foon_unseen_ingredients": 0.9, "unseen_recipes": 0.3, "pseudo": 0.3}
    rows = {"rnn": {**before, "foon_held_out": 0.1, "after": {**before, "pseudo": 0.6}},
            "ours": {**before, "pseudo": None}}  # no Pseudo figure: no average
    lines = _table(rows).splitlines()
    assert lines[2] == "| RNN | 90.0% | 90.0% | 10.0% | 30.0% | 30.0% | 60.0% | 50.0% | 60.0% |"
    assert lines[3] == "| Ours | 90.0% | 90.0% | – | 30.0% | – | – | – | – |"


def test_a_borrowed_checkpoint_row_carries_its_own_pseudo_and_held_out_figures():
    from hybridplan.commands.evaluate import _borrowed_row

    result = {"unseen_ingredients": 0.97, "models": {},
              "pseudo": {"before": 0.26, "after": 0.27, "model": 0.26},
              "foon": {"parts": {"develop": {"success": 0.98}, "held-out": {"success": 0.07}}}}
    row = _borrowed_row(result, {"train_seconds": 60.0})
    assert row == {"unseen_ingredients": 0.97, "pseudo": 0.26, "foon_held_out": 0.07,
                   "train_seconds": 60.0, "checkpoint": True}


def test_only_a_model_retrained_from_the_borrowed_one_stands_as_its_row_after():
    from domains.errors import InvalidInputError
    from hybridplan.commands.evaluate import _check_retrained_from
    from learned.checkpoint import DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT, load_checkpoint

    def check(after, before):
        _check_retrained_from(after, load_checkpoint(after).meta, before)

    check(PSEUDO_CHECKPOINT, DEFAULT_CHECKPOINT)  # the shipped pair, under the budget
    with pytest.raises(InvalidInputError, match="not retrained from"):
        check(DEFAULT_CHECKPOINT, DEFAULT_CHECKPOINT)  # trained from scratch
    with pytest.raises(InvalidInputError, match="not retrained from"):
        check(PSEUDO_CHECKPOINT, PSEUDO_CHECKPOINT)  # fine-tuned from another


def test_a_borrowed_row_after_retraining_is_the_after_checkpoints_own(monkeypatch, capsys, tmp_path):
    """`--all-models --models rnn --pseudo-dir DIR`, evaluating the shipped model: Ours is
    not trained, its row is the evaluated checkpoint's, and its row after retraining is
    scored on --after, loaded once; the trained models get the retraining. The measuring
    itself is faked (its own tests are in test_learned_evaluate.py): this is the wiring."""
    import hybridplan.checked as checked
    import hybridplan.commands.evaluate as command
    from learned.checkpoint import PSEUDO_CHECKPOINT

    loads = []
    real_load = command.load_proposer
    monkeypatch.setattr(command, "load_proposer", lambda path: loads.append(path) or real_load(path))
    monkeypatch.setattr(command, "evaluate", lambda proposer, *a: {"unseen_ingredients": 0.97,
                                                                    "unseen_recipes": 0.45})
    monkeypatch.setattr(checked, "score_checked", lambda proposer: {"success": 0.3})
    monkeypatch.setattr(checked, "pseudo_column", lambda before, after: {"before": 0.26, "after": 0.27})
    monkeypatch.setattr(command, "_retraining", lambda folder, dataset: ("retraining", folder))
    monkeypatch.setattr(command, "model_row", lambda proposer, *a: {"init": proposer.meta["options"]["init"]})
    trained = {}
    monkeypatch.setattr(command, "compare_models", lambda options, dataset, score, **kw: trained.update(kw)
                        or {"rnn": {"unseen_ingredients": 0.9, "unseen_recipes": 0.4}})
    saved = {}
    monkeypatch.setattr(command, "save_results", lambda name, rows, cmd: saved.update({name: rows}))

    assert main(["evaluate", "--all-models", "--models", "rnn", "--pseudo-dir", str(tmp_path), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["models"]
    assert loads == [PSEUDO_CHECKPOINT]  # --before is the evaluated checkpoint: not loaded again
    assert rows["ours"]["checkpoint"] and rows["ours"]["pseudo"] == 0.26  # the evaluated one is --before
    assert rows["ours"]["after"] == {"init": "data/models/ours.pt"}  # scored on --after, retrained from it
    assert trained["models"] == ["rnn"] and trained["retrain"] == ("retraining", tmp_path)
    assert saved["table1"] == rows
