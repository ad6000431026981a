"""Measuring proposers the paper's way, and the comparisons and ablations built on it.

Success is progress-line alignment (verify-free: the metric lives in `verify.metrics`, but
`learned` must not import `verify`, so the caller passes the scoring function in; the CLI
passes `verify.metrics.score`). Splits: unseen ingredients (the test split) and unseen
recipes; optionally the FOON-111 subgraphs as an external set.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from domains.core import Subgoal
from domains.foon.split import DEVELOP, HELD_OUT
from learned.dataset import FOON_TEST, ROOT, Dataset, Sample
from learned.decode import Proposer, load_proposer
from learned.foon_data import FoonRecipe, Skipped
from learned.line_memory import compose
from learned.train import TrainOptions, embedding_table, fit

RESULTS_DIR = ROOT / "data" / "results"
CHECKPOINTS = ROOT / "data" / "cache" / "checkpoints"  # comparison and ablation models, git-ignored
Plan = Sequence[Subgoal]
# returns an object with success_rate, whole_plan_exact
Scorer = Callable[[Iterable[tuple[Plan, Plan]]], object]


def generate(proposer: Proposer, samples: Sequence[Sample], batch: int = 64,
             max_steps: int = 80) -> list[tuple[Subgoal, ...]]:
    """Greedy plans for many samples, a batch at a time, with the line memory's lines where
    the proposer recalls any (`Proposer.recalled`)."""
    plans: list[tuple[Subgoal, ...]] = []
    for start in range(0, len(samples), batch):
        chunk = samples[start:start + batch]
        requests = [s.recipe for s in chunk], [s.ingredients for s in chunk], [s.defined for s in chunk]
        decoded = proposer.greedy(proposer.inputs(*requests), max_steps)
        recalled = proposer.recalled(*requests)
        plans.extend(compose(c.subgoals, lines) for c, lines in zip(decoded, recalled, strict=True))
    return plans


def evaluate_split(proposer: Proposer, samples: Sequence[Sample], scorer: Scorer) -> object:
    return scorer(zip(generate(proposer, samples), (s.subgoals for s in samples), strict=True))


def evaluate(proposer: Proposer, dataset: Dataset, scorer: Scorer, name: str = "ours") -> dict:
    """{"model", "unseen_ingredients", "unseen_recipes", "whole_plan_exact", ...}, and
    "foon_unseen_ingredients" where the dataset holds FOON test samples."""
    test = evaluate_split(proposer, dataset.splits["test"], scorer)
    unseen = evaluate_split(proposer, dataset.splits["unseen"], scorer)
    result = {"model": name, "unseen_ingredients": test.success_rate,
              "unseen_recipes": unseen.success_rate, "whole_plan_exact": test.whole_plan_exact,
              "whole_plan_exact_unseen_recipes": unseen.whole_plan_exact,
              "samples": {"unseen_ingredients": len(dataset.splits["test"]),
                          "unseen_recipes": len(dataset.splits["unseen"])}}
    foon_test = dataset.splits.get(FOON_TEST, [])
    if foon_test:
        foon = evaluate_split(proposer, foon_test, scorer)
        result["foon_unseen_ingredients"] = foon.success_rate
        result["whole_plan_exact_foon_unseen_ingredients"] = foon.whole_plan_exact
        result["samples"]["foon_unseen_ingredients"] = len(foon_test)
    return result


def evaluate_draws(proposers: dict[str, Proposer], draws: Sequence[Sequence[Sample]],
                   scorer: Scorer) -> dict[str, list[float]]:
    """Success on each draw of unseen-ingredient test samples, per proposer: how far the
    figure of one test split moves with the draw, beside the gaps between models."""
    return {name: [evaluate_split(proposer, samples, scorer).success_rate for samples in draws]
            for name, proposer in proposers.items()}


def evaluate_foon(proposer: Proposer, recipes: Sequence[FoonRecipe], skipped: Sequence[Skipped],
                  scorer: Scorer) -> dict:
    """{"recipes", "success", "whole_plan_exact", "skipped": [{"recipe", "reason"}], "parts":
    {part: {"recipes", "success", "whole_plan_exact"}}} over every FOON recipe that compiles
    (`read_foon`'s recipes and skipped subgraphs), each as written, and per part of the FOON
    split (develop: trained on where the model's data held FOON; held-out: never)."""
    samples = [r.sample() for r in recipes]
    plans = generate(proposer, samples)

    def scored(part: str | None) -> dict:
        pairs = [(plan, s.subgoals) for plan, s, r in zip(plans, samples, recipes, strict=True)
                 if part in (None, r.part)]
        result = scorer(pairs) if pairs else None
        return {"recipes": len(pairs), "success": float(getattr(result, "success_rate", 0.0)),
                "whole_plan_exact": float(getattr(result, "whole_plan_exact", 0.0))}

    return {**scored(None), "skipped": [{"recipe": s.recipe, "reason": s.reason} for s in skipped],
            "parts": {part: scored(part) for part in (DEVELOP, HELD_OUT)}}


def compare_models(options: TrainOptions, dataset: Dataset, scorer: Scorer,
                   models: Sequence[str] = ("rnn", "trnsf", "mem", "ours"), out_dir: Path | None = None,
                   table: dict | None = None, more: Callable[[Proposer], dict] | None = None,
                   retrain: Retraining | None = None) -> dict:
    """Table I: every model trained on the same data for the same epochs, then evaluated.
    `table` is the phrase -> embedding table (computed with options.encoder when absent;
    with `retrain`, it must cover the retraining data too). `more(proposer)` adds fields
    to each model's row (figures measured above this layer: the hand-checked unseen
    recipes). With `retrain`, each model is then fine-tuned from its own weights on that
    data (pseudo-data beside a replay of the project's), and its row gains "after", the
    fine-tuned model's row."""
    table = table or embedding_table(retrain.dataset if retrain else dataset, options.encoder)
    out_dir = Path(out_dir or CHECKPOINTS)
    results = {}
    for name in models:
        path = fit(replace(options, model=name, out=out_dir / f"{name}.pt"), dataset, table)
        results[name] = model_row(load_proposer(path), dataset, scorer, name, more)
        if retrain is not None:
            tuned = fit(replace(options, model=name, out=out_dir / f"{name}-retrained.pt",
                                epochs=retrain.epochs, init=path, replay=retrain.replay),
                        retrain.dataset, table)
            results[name]["after"] = model_row(load_proposer(tuned), dataset, scorer, name, more)
    return results


@dataclass(frozen=True)
class Retraining:
    """What Table I's models are fine-tuned on for its Pseudo column: a dataset with the
    pseudo samples in its train split, its epochs, and the project samples replayed."""

    dataset: Dataset
    epochs: int
    replay: int


def model_row(proposer: Proposer, dataset: Dataset, scorer: Scorer, name: str,
              more: Callable[[Proposer], dict] | None) -> dict:
    """A Table I row: the model's figures on `dataset`, `more(proposer)`'s, and its training time."""
    row = {**evaluate(proposer, dataset, scorer, name), **(more(proposer) if more else {})}
    # the checkpoint's own count, which a resumed run adds up across its sessions
    row["train_seconds"] = round(float(proposer.meta["train_seconds"]), 1)
    return row


def size_ablation(options: TrainOptions, dataset: Dataset, scorer: Scorer,
                  sizes: Sequence[int] = (2000, 6000, 10000, 18000), out_dir: Path | None = None,
                  table: dict | None = None) -> dict:
    """Success against the number of training samples (the paper's Fig. 5 analogue)."""
    table = table or embedding_table(dataset, options.encoder)
    out_dir = Path(out_dir or CHECKPOINTS)
    results = {}
    for size in sizes:
        path = fit(replace(options, train_size=size, out=out_dir / f"{options.model}-n{size}.pt"),
                   dataset, table)
        results[str(size)] = evaluate(load_proposer(path), dataset, scorer, options.model)
    return results


def encoder_ablation(options: TrainOptions, dataset: Dataset, scorer: Scorer,
                     encoders: Sequence[str] = ("minilm", "minilm-mean"), out_dir: Path | None = None,
                     known: dict[str, dict] | None = None) -> dict:
    """Success against the frozen text encoder (CLS against mean pooling by default).
    `known` holds rows already measured under this budget (the shipped checkpoint's own
    encoder), which are taken rather than trained again."""
    out_dir = Path(out_dir or CHECKPOINTS)
    results = dict(known or {})
    for encoder in encoders:
        if encoder in results:
            continue
        table = embedding_table(dataset, encoder)
        safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", encoder)
        path = fit(replace(options, encoder=encoder, out=out_dir / f"{options.model}-{safe}.pt"),
                   dataset, table)
        proposer = load_proposer(path)
        results[encoder] = evaluate(proposer, dataset, scorer, options.model)
    return results


RECORDS_VARIANTS = {"ours": ("ours", True), "ours-no-records": ("ours", False),
                    "mem": ("mem", False), "mem-records": ("mem", True)}  # row -> (model, object records)


def records_ablation(options: TrainOptions, dataset: Dataset, scorer: Scorer, out_dir: Path | None = None,
                     table: dict | None = None, known: dict[str, dict] | None = None) -> dict:
    """Ours and Mem, each with and without object records, under one budget: whether ours'
    lead comes from the records, from the gate, or from both. `known` holds rows measured
    under this budget already (the shipped ours), which are taken rather than trained."""
    table = table or embedding_table(dataset, options.encoder)
    out_dir = Path(out_dir or CHECKPOINTS)
    results = dict(known or {})
    for name, (model, records) in RECORDS_VARIANTS.items():
        if name in results:
            continue
        path = fit(replace(options, model=model, object_records=records, out=out_dir / f"{name}.pt"),
                   dataset, table)
        results[name] = evaluate(load_proposer(path), dataset, scorer, model)
    return results


def save_results(name: str, results: dict, command: str, root: Path = RESULTS_DIR) -> Path:
    """data/results/<name>.json with the command that produced it."""
    root.mkdir(parents=True, exist_ok=True)
    path = root / f"{name}.json"
    path.write_text(json.dumps({"command": command, "results": results}, indent=1) + "\n")
    return path
