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
from dataclasses import replace
from pathlib import Path

from domains.core import Subgoal
from domains.errors import UnsupportedMotionError
from learned.dataset import ROOT, Dataset, Sample
from learned.decode import Proposer, load_proposer
from learned.train import TrainOptions, embedding_table, fit

RESULTS_DIR = ROOT / "data" / "results"
CHECKPOINTS = ROOT / "data" / "cache" / "checkpoints"  # comparison and ablation models, git-ignored
Plan = Sequence[Subgoal]
# returns an object with success_rate, whole_plan_exact
Scorer = Callable[[Iterable[tuple[Plan, Plan]]], object]


def generate(proposer: Proposer, samples: Sequence[Sample], batch: int = 64,
             max_steps: int = 80) -> list[tuple[Subgoal, ...]]:
    """Greedy plans for many samples, a batch at a time."""
    plans: list[tuple[Subgoal, ...]] = []
    for start in range(0, len(samples), batch):
        chunk = samples[start:start + batch]
        inputs = proposer.inputs([s.recipe for s in chunk], [s.ingredients for s in chunk])
        plans.extend(c.subgoals for c in proposer.greedy(inputs, max_steps))
    return plans


def evaluate_split(proposer: Proposer, samples: Sequence[Sample], scorer: Scorer) -> object:
    return scorer(zip(generate(proposer, samples), (s.subgoals for s in samples), strict=True))


def evaluate(proposer: Proposer, dataset: Dataset, scorer: Scorer, name: str = "ours") -> dict:
    """{"model", "unseen_ingredients", "unseen_recipes", "whole_plan_exact", ...}."""
    test = evaluate_split(proposer, dataset.splits["test"], scorer)
    unseen = evaluate_split(proposer, dataset.splits["unseen"], scorer)
    return {"model": name, "unseen_ingredients": test.success_rate,
            "unseen_recipes": unseen.success_rate, "whole_plan_exact": test.whole_plan_exact,
            "whole_plan_exact_unseen_recipes": unseen.whole_plan_exact,
            "samples": {"unseen_ingredients": len(dataset.splits["test"]),
                        "unseen_recipes": len(dataset.splits["unseen"])}}


def evaluate_draws(proposers: dict[str, Proposer], draws: Sequence[Sequence[Sample]],
                   scorer: Scorer) -> dict[str, list[float]]:
    """Success on each draw of unseen-ingredient test samples, per proposer: how far the
    figure of one test split moves with the draw, beside the gaps between models."""
    return {name: [evaluate_split(proposer, samples, scorer).success_rate for samples in draws]
            for name, proposer in proposers.items()}


def foon_recipe_name(subgraph_name: str) -> str:
    """"0001-whipped_cream" -> "whipped cream"."""
    return re.sub(r"^\d+[-_ ]*", "", subgraph_name).replace("_", " ").strip()


def foon_samples(foon_dir: Path) -> tuple[list[Sample], int]:
    """A sample per FOON subgraph whose motions the robot covers, and the count skipped."""
    from domains.foon.format import read_subgraphs
    from domains.recipe import Recipe

    folder = Path(foon_dir)
    folder = folder / "subgraphs" if (folder / "subgraphs").is_dir() else folder
    samples, skipped = [], 0
    for graph in read_subgraphs(folder):
        recipe = Recipe(foon_recipe_name(graph.name), graph, split="unseen")
        try:
            subgoals, ingredients = recipe.subgoals, recipe.ingredients
        except UnsupportedMotionError:
            skipped += 1
            continue
        names = tuple(dict.fromkeys(i for i in ingredients if i.strip()))
        if subgoals and names:
            samples.append(Sample(recipe.name, names, subgoals, "foon"))
        else:
            skipped += 1
    return samples, skipped


def evaluate_foon(proposer: Proposer, foon_dir: Path, scorer: Scorer) -> dict:
    samples, skipped = foon_samples(foon_dir)
    result = evaluate_split(proposer, samples, scorer)
    return {"recipes": len(samples), "skipped_unsupported": skipped, "success": result.success_rate,
            "whole_plan_exact": result.whole_plan_exact}


def compare_models(options: TrainOptions, dataset: Dataset, scorer: Scorer,
                   models: Sequence[str] = ("rnn", "trnsf", "mem", "ours"), out_dir: Path | None = None,
                   table: dict | None = None) -> dict:
    """Table I: every model trained on the same data for the same epochs, then evaluated.
    `table` is the phrase -> embedding table (computed with options.encoder when absent)."""
    table = table or embedding_table(dataset, options.encoder)
    out_dir = Path(out_dir or CHECKPOINTS)
    results = {}
    for name in models:
        path = fit(replace(options, model=name, out=out_dir / f"{name}.pt"), dataset, table)
        proposer = load_proposer(path)
        results[name] = evaluate(proposer, dataset, scorer, name)
        # the checkpoint's own count, which a resumed run adds up across its sessions
        results[name]["train_seconds"] = round(float(proposer.meta["train_seconds"]), 1)
    return results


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
