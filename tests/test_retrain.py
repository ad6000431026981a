"""`hybridplan learn --retrain`: the shipped proposer fine-tuned on a user's learned recipes
into a checkpoint of their own, never over the shipped one; and `plan --model` planning
with it."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from hybridplan.cli import main
from hybridplan.retrain import RetrainOptions, estimate_seconds, retraining_data
from learned.checkpoint import DEFAULT_CHECKPOINT, MODELS_DIR, load_checkpoint
from learned.dataset import DatasetOptions

OMELETTE = Path(__file__).parent / "data" / "intake" / "paragraph_steps.txt"


def run(capsys, *argv: object) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def learned_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("learned")
    assert main(["learn", str(OMELETTE), "--backend", "rules", "--out", str(folder), "--json"]) == 0
    return folder


def test_the_retraining_data_adds_the_learned_recipes_to_the_project_samples(learned_folder: Path) -> None:
    options = RetrainOptions(per_recipe=7)
    dataset = retraining_data(learned_folder, options, DatasetOptions(samples_per_recipe=5))
    learned = [s for s in dataset.splits["train"] if s.defined]
    assert len(learned) == 7 and {s.recipe for s in learned} == {"Herb Omelette"}
    assert len(dataset.splits["train"]) > len(learned)  # the project's own, to replay
    estimate = estimate_seconds(load_checkpoint(DEFAULT_CHECKPOINT).meta, dataset, options)
    assert estimate is not None and estimate > 0
    assert estimate_seconds({}, dataset, options) is None


def test_retraining_writes_a_new_checkpoint_and_leaves_the_shipped_one(capsys, learned_folder: Path,
                                                                        tmp_path: Path) -> None:
    shipped = digest(DEFAULT_CHECKPOINT)
    out = tmp_path / "mine" / "ours.pt"
    code, _, err = run(capsys, "learn", OMELETTE, "--backend", "rules", "--out", learned_folder, "--json",
                       "--retrain", "--model-out", out, "--epochs", "1", "--replay", "30")
    assert code == 0 and out.is_file(), err
    assert "retraining ours.pt on 100 samples of learned recipes and 30 of the project's" in err
    assert "about" in err and f"plan --model {out}" in err
    assert digest(DEFAULT_CHECKPOINT) == shipped
    retrained = load_checkpoint(out)
    assert retrained.meta["train_samples"] == 130
    assert retrained.meta["options"]["init"] == str(DEFAULT_CHECKPOINT)
    assert retrained.model.config == load_checkpoint(DEFAULT_CHECKPOINT).model.config
    code, report, _ = run(capsys, "plan", "--recipe-file", next(learned_folder.glob("*.txt")), "--model", out,
                          "--format", "json")
    assert code in (0, 1) and json.loads(report)["status"] in ("verified", "repaired", "failed")


@pytest.mark.parametrize("argv, message", [
    (["--retrain", "--model-out", MODELS_DIR / "mine.pt"], "shipped models' folder"),
    (["--retrain", "--model-out", OMELETTE.parent], "is a folder"),
    (["--model-out", "/tmp/x.pt"], "--model-out needs --retrain"),
    (["--retrain", "--epochs", "0"], "--epochs must be at least 1"),
    (["--retrain", "--replay", "-1"], "--replay must be at least 0"),
])
def test_bad_retraining_options_are_refused_before_learning(capsys, tmp_path: Path, argv: list,
                                                            message: str) -> None:
    code, out, err = run(capsys, "learn", OMELETTE, "--backend", "rules", "--out", tmp_path, *argv)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())  # nothing learned
