"""`hybridplan train`: build the augmented dataset from the cooking knowledge base (and, with
--foon-dir, the FOON-111 recipes of the split's develop part; with --pseudo-dir, learned
recipes) and train a proposer (the
shipped default: ours, to data/models/ours.pt)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch

from domains.errors import InvalidInputError
from hybridplan.pseudo_samples import SAMPLES_PER_RECIPE, add_pseudo
from hybridplan.resolve import NameResolver
from learned.baselines import MODELS
from learned.checkpoint import DEFAULT_CHECKPOINT
from learned.dataset import CARD_PATH, DatasetOptions, build_dataset, dataset_card, save_dataset
from learned.foon_data import read_foon
from learned.knowledge import cooking_knowledge
from learned.train import TrainOptions, embedding_table, fit


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan train` to its parser."""
    p.description = __doc__
    p.add_argument("--model", choices=sorted(MODELS), default="ours", help="the architecture (default ours)")
    p.add_argument("--epochs", type=int, default=TrainOptions.epochs,
                   help=f"passes over the training set (default {TrainOptions.epochs})")
    p.add_argument("--batch-size", type=int, default=TrainOptions.batch_size,
                   help=f"samples per step (default {TrainOptions.batch_size})")
    p.add_argument("--lr", type=float, default=TrainOptions.lr,
                   help=f"learning rate (default {TrainOptions.lr:g})")
    p.add_argument("--seed", type=int, default=TrainOptions.seed,
                   help=f"seed of the dataset draw and the weights (default {TrainOptions.seed})")
    p.add_argument("--samples-per-recipe", type=int, default=TrainOptions.samples_per_recipe,
                   help=f"augmented samples drawn per recipe (default {TrainOptions.samples_per_recipe})")
    p.add_argument("--foon-dir", type=Path, default=None,
                   help="also train on the FOON recipes here that compile (the develop part of the "
                        "FOON split; e.g. ../shared/foon)")
    p.add_argument("--foon-per-recipe", type=int, default=DatasetOptions.foon_per_recipe,
                   help=f"augmented samples per FOON recipe (default {DatasetOptions.foon_per_recipe})")
    p.add_argument("--pseudo-dir", type=Path, default=None, metavar="DIR",
                   help="also train on the learned recipes in DIR (the pseudo-data that `python -m "
                        "hybridplan.pseudo` or `hybridplan learn` wrote)")
    p.add_argument("--pseudo-per-recipe", type=int, default=SAMPLES_PER_RECIPE,
                   help=f"augmented samples per pseudo recipe (default {SAMPLES_PER_RECIPE})")
    p.add_argument("--encoder", default=TrainOptions.encoder,
                   help="text encoder of the names: minilm, minilm-mean, bert:PATH, ... "
                        f"(default {TrainOptions.encoder})")
    p.add_argument("--object-records", action=argparse.BooleanOptionalAction, default=None,
                   help="keep a record per ingredient for the object pointer (ours and mem; "
                        "default: ours does, the paper's baselines do not)")
    p.add_argument("--out", type=Path, default=None,
                   help=f"checkpoint path (default {DEFAULT_CHECKPOINT} for ours)")
    p.add_argument("--resume", action="store_true", help="continue from the last finished epoch")
    p.add_argument("--init", type=Path, default=None, metavar="CHECKPOINT",
                   help="start from this checkpoint's weights (the same model) rather than random "
                        "ones: fine-tune it on the data built here")
    p.add_argument("--replay", type=int, default=None, metavar="N",
                   help="with --init: of the project's own samples train on N only (a replay of "
                        "what the checkpoint saw), beside every FOON and pseudo sample")
    p.add_argument("--write-card", action="store_true", help=f"also rewrite {CARD_PATH.name}")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    torch.set_num_threads(args.threads)  # two threads on a shared machine ran many times slower
    own = DEFAULT_CHECKPOINT.with_name(f"{args.model}.pt")
    out = args.out or (DEFAULT_CHECKPOINT if args.model == "ours" else own)
    options = TrainOptions(model=args.model, epochs=args.epochs, batch_size=args.batch_size, lr=args.lr,
                           seed=args.seed, samples_per_recipe=args.samples_per_recipe, out=out,
                           resume=args.resume, encoder=args.encoder, progress=not args.quiet,
                           object_records=args.object_records, init=args.init,
                           replay=args.replay)
    options.check()
    began = time.perf_counter()
    for name in ("foon_per_recipe", "pseudo_per_recipe"):
        if getattr(args, name) < 1:
            flag = "--" + name.replace("_", "-")
            raise InvalidInputError(f"{flag} must be at least 1, got {getattr(args, name)}")
    recipes, roles, held_out = cooking_knowledge()
    foon = read_foon(args.foon_dir, NameResolver().similarities)[0] if args.foon_dir is not None else []
    dataset = build_dataset(recipes, roles, held_out,
                            DatasetOptions(seed=args.seed, samples_per_recipe=args.samples_per_recipe,
                                           foon_per_recipe=args.foon_per_recipe), foon)
    foon_names = {s.recipe for s in dataset.splits["train"] if s.defined}
    dataset = add_pseudo(dataset, args.pseudo_dir, args.pseudo_per_recipe)
    pseudo = frozenset(s.recipe for s in dataset.splits["train"] if s.defined) - foon_names
    folder = save_dataset(dataset)
    if args.write_card:
        CARD_PATH.parent.mkdir(parents=True, exist_ok=True)
        with_foon = f" --foon-dir {args.foon_dir} --foon-per-recipe {args.foon_per_recipe}" if foon else ""
        if pseudo:
            with_foon += f" --pseudo-dir {args.pseudo_dir} --pseudo-per-recipe {args.pseudo_per_recipe}"
        CARD_PATH.write_text(dataset_card(dataset, f"hybridplan train --write-card --seed {args.seed}"
                                                   f" --samples-per-recipe {args.samples_per_recipe}"
                                                   + with_foon, pseudo, args.pseudo_per_recipe))
    counts = {k: len(v) for k, v in dataset.splits.items()}
    print(f"dataset {folder}: {counts}")
    path = fit(options, dataset, embedding_table(dataset, options.encoder))
    print(f"saved {path} ({path.stat().st_size / 1e6:.1f} MB) in {time.perf_counter() - began:.0f} s")
    return 0
