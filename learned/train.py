"""Training a proposer: seeded, resumable each epoch, with a progress bar.

`train` builds the augmented dataset from a knowledge base and fits one model; `fit` takes
a dataset that is already built so several models can share it under one budget.
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import torch
from tqdm import tqdm

from domains.errors import InvalidInputError
from learned.baselines import MODELS, build_model, records_refusal
from learned.batch import collate
from learned.checkpoint import (
    DEFAULT_CHECKPOINT,
    Checkpoint,
    config_from_dict,
    load_checkpoint,
    resume_path,
    save_checkpoint,
)
from learned.dataset import (
    Dataset,
    DatasetOptions,
    RecipeLike,
    SubstitutionRoles,
    build_dataset,
    save_dataset,
)
from learned.embedding_cache import EmbeddingCache, atomic_save
from learned.known_recipes import KnownRecipes, known_recipes
from learned.line_memory import LineMemory, line_memory
from learned.model import ModelConfig


@dataclass(frozen=True)
class TrainOptions:
    model: str = "ours"
    epochs: int = 5  # the shipped model's budget: 96.05% on unseen ingredients
    batch_size: int = 64
    lr: float = 3e-4  # the paper: 1e-4; 3e-4 fits the 60-minute CPU budget
    seed: int = 0
    samples_per_recipe: int = 1000
    out: Path = DEFAULT_CHECKPOINT
    resume: bool = False
    encoder: str = "minilm"
    train_size: int | None = None  # use only this many training samples (the size ablation)
    hidden: int = 512
    progress: bool = True
    # None: the model's own (ours keeps records, the paper's baselines none)
    object_records: bool | None = None
    # start from this checkpoint's weights (same model and shapes), not from random ones:
    # fine-tuning a trained model on more data, with a replay of the data it saw
    init: Path | None = None
    # with init: train on this many of the project's own samples (a replay of what the
    # initial model saw, drawn by the seed) beside every sample of a FOON recipe
    replay: int | None = None

    def check(self) -> None:
        if self.model not in MODELS:
            raise InvalidInputError(f"--model {self.model!r}: choose from {sorted(MODELS)}")
        if self.replay is not None and (self.init is None or self.replay < 0):
            raise InvalidInputError(f"replay {self.replay}: give a count of at least 0, with init")
        for name in ("epochs", "batch_size", "samples_per_recipe", "hidden"):
            if getattr(self, name) < 1:
                raise InvalidInputError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.lr <= 0:
            raise InvalidInputError(f"lr must be positive, got {self.lr}")
        if self.object_records and not MODELS[self.model].keeps_records:
            raise InvalidInputError(f"--object-records: {records_refusal(self.model)}")


def embedding_table(dataset: Dataset, encoder: str,
                    cache: EmbeddingCache | None = None) -> dict[str, torch.Tensor]:
    cache = cache or EmbeddingCache(encoder)
    phrases = dataset.phrases()
    return dict(zip(phrases, cache.embed(phrases), strict=True))


def _batches(groups: Sequence[int], size: int, rng: random.Random) -> list[list[int]]:
    """Shuffled batches of sample indices, each within one group (`groups[i]`, the source
    of sample i): a batch runs as many decoder steps as its longest plan, and FOON plans are
    longer than the project's, so mixing them would make every batch as slow as FOON's.
    With one group this is the plain shuffled split the project always trained on."""
    order = list(range(len(groups)))
    rng.shuffle(order)
    batches = []
    for group in sorted(set(groups)):
        members = [i for i in order if groups[i] == group]
        batches.extend(members[start:start + size] for start in range(0, len(members), size))
    if len(set(groups)) > 1:
        rng.shuffle(batches)
    return batches


def _budget(options: TrainOptions) -> dict:
    """What a resumed run must share with the run it continues (it may add epochs)."""
    budget = {k: v for k, v in asdict(options).items() if k not in ("epochs", "out", "resume", "progress")}
    if budget["object_records"] in (None, _own_records(options.model)):  # as runs from before the option
        del budget["object_records"]
    for name in ("init", "replay"):  # as runs from before the options
        if budget[name] is None:
            del budget[name]
    if "init" in budget:
        budget["init"] = str(budget["init"])
    return budget


def _own_records(model: str) -> bool:
    """Whether a model keeps object records unless told: ours does; the paper's baselines not."""
    return model == "ours"


def fit(options: TrainOptions, dataset: Dataset, table: dict[str, torch.Tensor]) -> Path:
    """Train options.model on dataset["train"]; returns the checkpoint path."""
    options.check()
    torch.manual_seed(options.seed)
    train = dataset.splits["train"]
    if options.train_size is not None:
        train = random.Random(options.seed).sample(train, min(options.train_size, len(train)))
    if options.replay is not None:
        own = [sample for sample in train if not sample.defined]
        train = (random.Random(options.seed).sample(own, min(options.replay, len(own)))
                 + [sample for sample in train if sample.defined])
    if not train:
        raise InvalidInputError("the training split is empty: no recipe has split 'train'")
    dim = next(iter(table.values())).shape[-1]
    records = _own_records(options.model) if options.object_records is None else options.object_records
    config = ModelConfig(kind=options.model, text_dim=dim, hidden=options.hidden,
                         skills=len(dataset.vocab.skills), relations=len(dataset.vocab.relations),
                         object_records=records)
    model = build_model(config)
    # what the initial weights were trained on, kept: the file at options.init may be replaced
    init_meta = None if options.init is None else _warm_start(model, Path(options.init))
    optimizer = torch.optim.Adam(model.parameters(), lr=options.lr)

    def embed(names: list[str]) -> torch.Tensor:
        return torch.stack([table[n] for n in names])

    start, history, seconds = 0, [], 0.0
    resume = resume_path(options.out)
    if options.resume and resume.is_file():
        state = torch.load(resume, map_location="cpu", weights_only=False)
        if state.get("budget") != _budget(options):
            raise InvalidInputError(f"{resume} was written by a run with other options "
                                    f"({state.get('budget')}); delete it or train without resume")
        if config_from_dict(state.get("config", {})) != config:  # same shapes can mean another model
            raise InvalidInputError(f"{resume} was written for another model configuration "
                                    f"({state.get('config')}); delete it or train without resume")
        model.load_state_dict(state["model"])
        optimizer.load_state_dict(state["optimizer"])
        start, history, seconds = state["epoch"], state["history"], state["seconds"]
    groups = [int(bool(sample.defined)) for sample in train]  # 1: a FOON or pseudo recipe's sample
    per_epoch = sum(math.ceil(groups.count(g) / options.batch_size) for g in set(groups))  # as _batches cuts
    # one bar over every epoch left, so that its estimate is the whole run's
    bar = tqdm(total=per_epoch * max(0, options.epochs - start), disable=not options.progress,
               leave=False, unit="batch")
    for epoch in range(start, options.epochs):
        began = time.perf_counter()
        model.train()
        rng = random.Random(options.seed * 1000 + epoch)
        total, count = 0.0, 0
        bar.set_description(f"{options.model} epoch {epoch + 1}/{options.epochs}")
        for idx in _batches(groups, options.batch_size, rng):
            inputs, targets = collate([train[i] for i in idx], dataset.vocab, embed)
            loss, _ = model.loss(inputs, targets)
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            optimizer.step()
            total, count = total + loss.item(), count + 1
            bar.update()
            bar.set_postfix(loss=f"{total / count:.3f}")
        seconds += time.perf_counter() - began
        history.append({"epoch": epoch + 1, "loss": total / max(1, count), "seconds": seconds})
        atomic_save({"model": model.state_dict(), "optimizer": optimizer.state_dict(),
                     "epoch": epoch + 1, "history": history, "seconds": seconds,
                     "budget": _budget(options), "config": config.to_dict()}, resume)
    bar.close()
    model.eval()
    meta = {"options": {k: str(v) for k, v in asdict(options).items()}, "history": history,
            "train_samples": len(train), "dataset": asdict(dataset.options), "train_seconds": seconds}
    if init_meta is not None:  # its line memory is merged into this one's, not kept twice
        meta["init"] = {k: v for k, v in init_meta.items() if k != "lines"}
    init_known = KnownRecipes.from_dict(init_meta["recipes"]) if "recipes" in (init_meta or {}) else None
    meta["recipes"] = known_recipes(train, init_known).to_dict()
    init_lines = LineMemory.from_dict(init_meta["lines"]) if "lines" in (init_meta or {}) else None
    meta["lines"] = line_memory(train, init_lines).to_dict()
    return save_checkpoint(options.out, Checkpoint(model, dataset.vocab, options.encoder, table, meta))


def _warm_start(model: torch.nn.Module, path: Path) -> dict:
    """Load the weights of the checkpoint at `path`, which must hold the same model, into
    `model`; returns the checkpoint's meta (what its weights were trained on)."""
    init = load_checkpoint(path)
    if init.model.config != model.config:  # type: ignore[attr-defined]
        raise InvalidInputError(f"--init {path}: its model ({init.model.config}) is not the one "
                                f"trained here ({model.config})")  # type: ignore[attr-defined]
    model.load_state_dict(init.model.state_dict())
    return init.meta


def train(options: TrainOptions, recipes: Sequence[RecipeLike], roles: SubstitutionRoles,
          held_out: Iterable[str]) -> Path:
    """Build the dataset from the knowledge base (cached under data/cache/datasets/<seed>/),
    embed its names once, and fit the model."""
    dataset = build_dataset(recipes, roles, held_out,
                            DatasetOptions(seed=options.seed, samples_per_recipe=options.samples_per_recipe))
    save_dataset(dataset)
    return fit(options, dataset, embedding_table(dataset, options.encoder))
