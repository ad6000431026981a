"""The paper's two ablations and Table I under one reduced budget, on the cooking knowledge base.

Run: python tests/benchmarks/bench_ablations.py [--epochs N] [--what table1,size,encoder]
Trains every model it compares (minutes each on two CPU cores) and writes
data/results/<what>.json with the command that produced it.
"""

from __future__ import annotations

import argparse
import json
import sys

import torch

from learned.dataset import DatasetOptions, build_dataset
from learned.evaluate import compare_models, encoder_ablation, save_results, size_ablation
from learned.knowledge import cooking_knowledge
from learned.train import TrainOptions
from verify.metrics import score


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epochs", type=int, default=1)
    parser.add_argument("--train-size", type=int, default=None,
                        help="training samples per model (table1, encoder)")
    parser.add_argument("--what", default="table1,size,encoder")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    recipes, roles, held_out = cooking_knowledge()
    dataset = build_dataset(recipes, roles, held_out, DatasetOptions())
    options = TrainOptions(epochs=args.epochs, train_size=args.train_size, progress=False)
    arguments = argv if argv is not None else sys.argv[1:]
    command = "python tests/benchmarks/bench_ablations.py " + " ".join(arguments)
    runs = {"table1": lambda: compare_models(options, dataset, score),
            "size": lambda: size_ablation(TrainOptions(epochs=args.epochs, progress=False), dataset, score),
            "encoder": lambda: encoder_ablation(options, dataset, score)}
    results = {}
    for what in args.what.split(","):
        results[what] = runs[what]()
        path = save_results(f"bench_{what}", results[what], command)
        print(what, json.dumps({k: {m: round(v, 3) for m, v in r.items() if isinstance(v, float)}
                                for k, r in results[what].items()}), "->", path)
    return results


if __name__ == "__main__":
    main()
