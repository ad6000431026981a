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
    from learned.checkpoint import DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT

    _check_retrained_from(PSEUDO_CHECKPOINT, DEFAULT_CHECKPOINT)  # the shipped pair, under the budget
    with pytest.raises(InvalidInputError, match="not retrained from"):
        _check_retrained_from(DEFAULT_CHECKPOINT, DEFAULT_CHECKPOINT)  # trained from scratch
    with pytest.raises(InvalidInputError, match="not retrained from"):
        _check_retrained_from(PSEUDO_CHECKPOINT, PSEUDO_CHECKPOINT)  # fine-tuned from another
