"""Benchmark: `hybridplan learn --retrain`, a user's route to a model that knows their recipes.

Fine-tunes the shipped proposer on the learned recipes of FOLDER (as `learn --retrain`
does, with its defaults) and reports the time against the printed estimate, then, for the
shipped and the retrained model, greedy success on those recipes (each request: its title,
its ingredients and the names its reading defines; the gold: its own structure) and on the
project's unseen recipes and first 500 unseen-ingredient samples (what it knew).

    python tests/benchmarks/bench_retrain.py FOLDER [--out /tmp/retrained.pt]

FOLDER holds FOON files that `hybridplan learn` or `python -m hybridplan.pseudo` wrote.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch

from hybridplan.pseudo_samples import read_pseudo
from hybridplan.retrain import RetrainOptions, retrain
from learned.checkpoint import DEFAULT_CHECKPOINT, load_checkpoint
from learned.dataset import DatasetOptions, Sample, build_dataset
from learned.decode import Proposer
from learned.evaluate import evaluate_split
from learned.foon_data import defined_names
from learned.knowledge import cooking_knowledge
from verify.metrics import score


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--out", type=Path, default=Path("/tmp/retrained.pt"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    began = time.perf_counter()
    retrain(args.folder, args.out, RetrainOptions(progress=False))
    print(f"retrained in {time.perf_counter() - began:.0f} s")
    mine = [Sample(r.name, r.ingredients, r.subgoals, "mine", defined=defined_names(r, r.ingredients))
            for r in read_pseudo(args.folder)]
    project = build_dataset(*cooking_knowledge(), DatasetOptions())
    for label, path in (("shipped", DEFAULT_CHECKPOINT), ("retrained", args.out)):
        proposer = Proposer(load_checkpoint(path))
        own = evaluate_split(proposer, mine, score)
        unseen = evaluate_split(proposer, project.splits["unseen"], score)
        test = evaluate_split(proposer, project.splits["test"][:500], score)
        print(f"{label}: their {len(mine)} recipes {own.success_rate:.1%} (whole plan exact "
              f"{own.whole_plan_exact:.0%}); unseen recipes {unseen.success_rate:.1%}; "
              f"unseen ingredients, first 500 {test.success_rate:.2%}")


if __name__ == "__main__":
    main()
