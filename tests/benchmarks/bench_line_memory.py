"""Benchmark: the line memory (learned/line_memory.py), alone and in the proposer's plans.

Two measures, both with the project's success metric (`verify.metrics.score`):

- `develop`: the memory alone, leave one recipe out, on FOON-111's develop part (the recipes
  its rules were chosen on): each recipe's own objects recalled from the lines of the other
  60, as a memory of recipes unlike it would recall them;
- per set the proposer is measured on (the project's unseen ingredients and unseen recipes,
  FOON-111's held-out recipes, the 28 hand-checked unseen recipes), the checkpoint's
  decoder alone against its plans with the lines it recalls.

Each figure gives `success` (right subgoals / generated), `generated`, `right` and `gold`
(subgoals in the gold plans), since the memory changes how long plans are.

    python tests/benchmarks/bench_line_memory.py [--model CKPT] [--foon-dir DIR]

Prints one JSON object. Needs `../shared` for the FOON and web sets, and the cached dataset
of the checkpoint's seed for the project's splits (`hybridplan train --write-card` builds it).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

import torch

from domains.foon.split import DEVELOP, HELD_OUT
from hybridplan.checked import authored_samples, web_samples
from hybridplan.resolve import NameResolver
from learned.checkpoint import DEFAULT_CHECKPOINT
from learned.dataset import CACHE_ROOT, Sample, load_dataset
from learned.decode import Proposer, load_proposer
from learned.evaluate import generate
from learned.foon_data import FoonRecipe, read_foon
from learned.line_memory import compose, line_memory
from verify.metrics import Score, score

FOON_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "foon"


def figures(result: Score) -> dict:
    return {"success": round(result.success_rate, 4), "generated": result.generated,
            "right": result.succeeded, "gold": result.gold}


def develop_left_out(develop: Sequence[FoonRecipe], proposer: Proposer) -> dict:
    """The memory alone on each develop recipe, built from the other develop recipes."""
    pairs = []
    for k, recipe in enumerate(develop):
        memory = line_memory(r.sample() for r in (*develop[:k], *develop[k + 1:]))
        own = sorted({*recipe.ingredients, *recipe.defined})
        recalled = memory.recall(own, own, proposer.names.embed)
        pairs.append((compose((), recalled), recipe.subgoals))
    return figures(score(pairs))


def with_and_without(proposer: Proposer, samples: Sequence[Sample]) -> dict:
    memory, golds = proposer.memory, [s.subgoals for s in samples]
    with_lines = score(zip(generate(proposer, samples), golds, strict=True))
    proposer.memory = None
    try:
        decoder = score(zip(generate(proposer, samples), golds, strict=True))
    finally:
        proposer.memory = memory
    return {"decoder": figures(decoder), "with_lines": figures(with_lines)}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", type=Path, default=DEFAULT_CHECKPOINT)
    parser.add_argument("--foon-dir", type=Path, default=FOON_DIR)
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    proposer = load_proposer(args.model)
    if proposer.memory is None:
        raise SystemExit(f"{args.model} has no line memory (python -m learned.line_memory gives it one)")
    foon = read_foon(args.foon_dir, NameResolver().similarities)[0]
    dataset = load_dataset(CACHE_ROOT / str(proposer.meta["dataset"]["seed"]))
    sets = {"unseen_ingredients": dataset.splits["test"], "unseen_recipes": dataset.splits["unseen"],
            "foon_held_out": [r.sample() for r in foon if r.part == HELD_OUT],
            "hand_checked": authored_samples() + web_samples()}
    result = {"model": str(args.model),
              "develop_left_out": develop_left_out([r for r in foon if r.part == DEVELOP], proposer),
              **{name: with_and_without(proposer, samples) for name, samples in sets.items()}}
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
