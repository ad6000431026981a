"""`hybridplan evaluate`: the proposer's success rate (progress-line alignment) on unseen
ingredients and unseen recipes; optionally on FOON-111, all four models, and ablations."""

from __future__ import annotations

import argparse
import json
import shlex
from pathlib import Path

import torch

from domains.errors import InvalidInputError
from learned.checkpoint import DEFAULT_CHECKPOINT, load_checkpoint
from learned.dataset import DatasetOptions, build_dataset
from learned.decode import Proposer
from learned.evaluate import (compare_models, encoder_ablation, evaluate, evaluate_foon, save_results,
                              size_ablation)
from learned.knowledge import cooking_knowledge
from learned.train import TrainOptions
from verify.metrics import score

ROWS = (("rnn", "RNN"), ("trnsf", "Trnsf"), ("mem", "Mem"), ("ours", "Ours"))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("evaluate", help="measure a proposer", description=__doc__)
    p.add_argument("--model", type=Path, default=None, help="checkpoint (default: the shipped one)")
    p.add_argument("--json", action="store_true", help="print JSON only")
    p.add_argument("--foon-dir", type=Path, default=None, help="also evaluate on the FOON subgraphs here")
    p.add_argument("--all-models", action="store_true", help="train and evaluate RNN, Trnsf, Mem and Ours")
    p.add_argument("--ablation", choices=("size", "encoder"), action="append", default=[],
                   help="train and evaluate the paper's ablations")
    p.add_argument("--epochs", type=int, default=None, help="epochs for models trained here")
    p.add_argument("--train-size", type=int, default=None,
                   help="training samples for models trained here (a smaller budget, the same for all)")
    p.add_argument("--save", action="store_true", help="also write data/results/evaluate.json")
    p.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    p.set_defaults(run=run)


def _table(models: dict) -> str:
    lines = ["| model | unseen ingredients | unseen recipes |", "|---|---|---|"]
    for key, label in ROWS:
        if key in models:
            m = models[key]
            lines.append(f"| {label} | {m['unseen_ingredients']:.1%} | {m['unseen_recipes']:.1%} |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    torch.set_num_threads(args.threads)  # two threads on a shared machine ran many times slower
    ckpt = load_checkpoint(args.model or DEFAULT_CHECKPOINT)
    proposer = Proposer(ckpt)
    recipes, roles, held_out = cooking_knowledge()
    data_options = DatasetOptions(**{k: v for k, v in ckpt.meta.get("dataset", {}).items()
                                     if k in DatasetOptions.__dataclass_fields__})
    dataset = build_dataset(recipes, roles, held_out, data_options)
    result = evaluate(proposer, dataset, score, ckpt.model.config.kind)
    if args.foon_dir is not None:
        if not Path(args.foon_dir).is_dir():
            raise InvalidInputError(f"--foon-dir {args.foon_dir}: no such folder")
        result["foon"] = evaluate_foon(proposer, args.foon_dir, score)
    command = _command(args)
    options = _train_options(ckpt.meta, args.epochs, args.train_size)
    if args.all_models:
        result["models"] = compare_models(options, dataset, score)
        save_results("table1", result["models"], command)
    for kind in args.ablation:
        run_ablation = size_ablation if kind == "size" else encoder_ablation
        result[f"ablation_{kind}"] = run_ablation(options, dataset, score)
        save_results(f"ablation_{kind}", result[f"ablation_{kind}"], command)
    if args.save:
        save_results("evaluate", result, command)
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(json.dumps({k: v for k, v in result.items() if k != "models"}, indent=1))
        if "models" in result:
            print(_table(result["models"]))
    return 0


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces these results, for the results file."""
    words = ["hybridplan", "evaluate"]
    for flag, value in (("--model", args.model), ("--foon-dir", args.foon_dir), ("--epochs", args.epochs),
                        ("--train-size", args.train_size)):
        if value is not None:
            words += [flag, str(value)]
    words += ["--all-models"] * args.all_models + ["--save"] * args.save + [w for kind in args.ablation for w in ("--ablation", kind)]
    return shlex.join(words)


def _train_options(meta: dict, epochs: int | None, train_size: int | None) -> TrainOptions:
    """The shipped model's training options, so comparisons run under the same budget."""
    saved = meta.get("options", {})
    base = TrainOptions()
    return TrainOptions(epochs=epochs or int(saved.get("epochs", base.epochs)),
                        batch_size=int(saved.get("batch_size", base.batch_size)),
                        lr=float(saved.get("lr", base.lr)), seed=int(saved.get("seed", base.seed)),
                        samples_per_recipe=int(saved.get("samples_per_recipe", base.samples_per_recipe)),
                        encoder=saved.get("encoder", base.encoder), train_size=train_size, progress=False)
