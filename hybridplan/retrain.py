"""Retraining the proposer on learned recipes: `hybridplan learn --retrain`.

A user's route to a model that knows their recipes. The shipped checkpoint is fine-tuned on
the recipes of a learned folder (drawn with object and order replacement, as pseudo-data is:
`hybridplan.pseudo_samples`), beside a replay of the project's own samples so that what it
knew stays. The new checkpoint goes to a user folder; the shipped one is never overwritten.
`hybridplan plan --model PATH` plans with it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.pseudo_samples import SAMPLES_PER_RECIPE, add_pseudo
from learned.checkpoint import DEFAULT_CHECKPOINT, MODELS_DIR, load_checkpoint
from learned.dataset import Dataset, DatasetOptions, build_dataset
from learned.knowledge import cooking_knowledge
from learned.train import TrainOptions, embedding_table, fit


@dataclass(frozen=True)
class RetrainOptions:
    epochs: int = 2
    per_recipe: int = SAMPLES_PER_RECIPE  # draws of each learned recipe
    replay: int = 2000                     # the project's own samples, replayed
    lr: float = TrainOptions.lr
    seed: int = 0
    progress: bool = True

    def check(self) -> None:
        for name in ("epochs", "per_recipe"):
            if getattr(self, name) < 1:
                flag = "--" + name.replace("_", "-")
                raise InvalidInputError(f"{flag} must be at least 1, got {getattr(self, name)}")
        if self.replay < 0:
            raise InvalidInputError(f"--replay must be at least 0, got {self.replay}")


def default_model_out() -> Path:
    """Where a retrained model goes unless told: $HYBRIDPLAN_HOME/models/ours.pt, or the XDG
    data folder's hybridplan/models/ours.pt (~/.local/share/hybridplan/models/ours.pt)."""
    home = os.environ.get("HYBRIDPLAN_HOME")
    if home:
        return Path(home) / "models" / "ours.pt"
    data = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data) / "hybridplan" / "models" / "ours.pt"


def check_model_out(out: Path) -> None:
    """InvalidInputError when `out` lies in the shipped models' folder."""
    if Path(out).resolve().parent == MODELS_DIR.resolve():
        raise InvalidInputError(f"--model-out {out}: that is the shipped models' folder; "
                                "give a path of your own (the shipped model is never overwritten)")


def retraining_data(folder: Path, options: RetrainOptions, dataset_options: DatasetOptions) -> Dataset:
    """The project's dataset (as the initial model's was drawn) with the folder's recipes
    added to its train split."""
    recipes, roles, held_out = cooking_knowledge()
    dataset = build_dataset(recipes, roles, held_out, dataset_options)
    return add_pseudo(dataset, folder, options.per_recipe)


def estimate_seconds(meta: dict, dataset: Dataset, options: RetrainOptions) -> float | None:
    """The run's time, from what training the initial model took a subgoal (its meta), or
    None where the meta does not say."""
    seconds, samples = meta.get("train_seconds"), meta.get("train_samples")
    epochs = int(meta.get("options", {}).get("epochs", 0) or 0)
    own = [s for s in dataset.splits["train"] if not s.defined]
    if not seconds or not samples or not epochs or not own:
        return None
    own_length = sum(len(s.subgoals) for s in own) / len(own)  # subgoals of a project sample
    per_subgoal = float(seconds) / (epochs * samples * own_length)
    learned = sum(len(s.subgoals) for s in dataset.splits["train"] if s.defined)
    return per_subgoal * options.epochs * (min(options.replay, len(own)) * own_length + learned)


def retrain(folder: Path, out: Path, options: RetrainOptions = RetrainOptions(),
            init: Path = DEFAULT_CHECKPOINT, announce=print) -> Path:
    """Fine-tune the checkpoint at `init` on the learned recipes in `folder` and write it
    to `out`; returns `out`. `announce` gets one line: the samples and the time estimate."""
    options.check()
    check_model_out(out)
    start = load_checkpoint(init)
    saved = start.meta.get("dataset", {})
    known = DatasetOptions.__dataclass_fields__
    dataset_options = DatasetOptions(**{k: v for k, v in saved.items() if k in known})
    dataset = retraining_data(folder, options, dataset_options)
    learned = sum(1 for s in dataset.splits["train"] if s.defined)
    estimate = estimate_seconds(start.meta, dataset, options)
    about = f", about {estimate / 60:.0f} min" if estimate is not None else ""
    announce(f"retraining {init.name} on {learned} samples of learned recipes and {options.replay} "
             f"of the project's, {options.epochs} epoch(s){about} -> {out}")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    config = start.model.config
    train_options = TrainOptions(model=config.kind, epochs=options.epochs, lr=options.lr, seed=options.seed,
                                 out=Path(out), encoder=start.encoder, hidden=config.hidden,
                                 progress=options.progress, object_records=config.object_records,
                                 init=Path(init), replay=options.replay)
    return fit(train_options, dataset, embedding_table(dataset, start.encoder))
