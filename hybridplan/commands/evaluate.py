"""`hybridplan evaluate`: the proposer's success rate (progress-line alignment) on unseen
ingredients and unseen recipes; optionally on FOON-111 (every recipe that compiles, per
part of the FOON split, and the develop part's unseen ingredients), all four models, and
ablations."""

from __future__ import annotations

import argparse
import json
import shlex
from dataclasses import replace
from pathlib import Path

import torch

from domains.errors import InvalidInputError
from domains.foon.split import HELD_OUT
from hybridplan.resolve import NameResolver
from learned.checkpoint import DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT, Checkpoint, load_checkpoint
from learned.dataset import ROOT, DatasetOptions, build_dataset
from learned.decode import Proposer, load_proposer
from learned.evaluate import (
    CHECKPOINTS,
    RECORDS_VARIANTS,
    Retraining,
    compare_models,
    encoder_ablation,
    evaluate,
    evaluate_draws,
    evaluate_foon,
    model_row,
    records_ablation,
    save_results,
    size_ablation,
)
from learned.foon_data import read_foon
from learned.knowledge import cooking_knowledge
from learned.train import TrainOptions
from verify.metrics import score

ROWS = (("rnn", "RNN"), ("trnsf", "Trnsf"), ("mem", "Mem"), ("ours", "Ours"))


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan evaluate` to its parser."""
    p.description = __doc__
    p.add_argument("--model", type=Path, default=None, help="checkpoint (default: the shipped one)")
    p.add_argument("--before", type=Path, default=DEFAULT_CHECKPOINT, metavar="CHECKPOINT",
                   help="the Pseudo figures' model before retraining on pseudo-data "
                        f"(default the shipped {DEFAULT_CHECKPOINT.name})")
    p.add_argument("--after", type=Path, default=PSEUDO_CHECKPOINT, metavar="CHECKPOINT",
                   help="the Pseudo figures' model retrained on pseudo-data "
                        f"(default the shipped {PSEUDO_CHECKPOINT.name})")
    p.add_argument("--json", action="store_true", help="print JSON only")
    p.add_argument("--no-line-memory", action="store_true",
                   help="score --model, --before and --after by their decoders alone, without the lines "
                        "they recall for titles unlike all they trained on (learned/line_memory.py)")
    p.add_argument("--foon-dir", type=Path, default=None, help="also evaluate on the FOON subgraphs here")
    p.add_argument("--all-models", action="store_true", help="train and evaluate RNN, Trnsf, Mem and Ours")
    p.add_argument("--pseudo-dir", type=Path, default=None, metavar="DIR",
                   help="with --all-models, also fine-tune each model on the pseudo-data in DIR "
                        "(python -m hybridplan.pseudo) as the shipped model was: Pseudo after")
    p.add_argument("--models", type=_model_list, default=None, metavar="LIST",
                   help="with --all-models, train only these (comma-separated, e.g. rnn,trnsf,mem); "
                        "a model left out takes its row from the checkpoint evaluated, which must "
                        "have been trained under the same budget")
    p.add_argument("--resume", action="store_true",
                   help="continue interrupted comparison or ablation training from its last epoch")
    p.add_argument("--ablation", choices=("size", "encoder", "records"), action="append", default=[],
                   help="train and evaluate an ablation: the paper's two (training-set size, text "
                        "encoder), or ours and Mem with and without object records")
    p.add_argument("--sizes", type=_size_list, default=None, metavar="LIST",
                   help="training-set sizes of the size ablation (default 2000,6000,10000,18000)")
    p.add_argument("--epochs", type=int, default=None, help="epochs for models trained here")
    p.add_argument("--train-size", type=int, default=None,
                   help="training samples for models trained here (a smaller budget, the same for all)")
    p.add_argument("--draws", type=int, default=0, metavar="N",
                   help="also score the unseen-ingredient split on N more test draws (datasets of "
                        "the next N seeds) for every model evaluated, and their mean")
    p.add_argument("--save", action="store_true", help="also write data/results/evaluate.json")
    p.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    p.set_defaults(run=run)


def _table(models: dict) -> str:
    """Table I's analogue: FOON (its unseen ingredients), FOON recipes never trained on,
    Unseen (unseen recipes), Pseudo (the hand-checked unseen recipes, before and after
    retraining on pseudo-data), and the paper's Average of FOON, Unseen and Pseudo: of each
    model before retraining, and after it where it was retrained."""
    lines = ["| model | unseen ingredients | FOON | FOON held out | Unseen | Pseudo before | Pseudo after "
             "| Average before | Average after |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key, label in ROWS:
        if key in models:
            m = models[key]
            after = m.get("after", {})
            cells = [m["unseen_ingredients"], m.get("foon_unseen_ingredients"), m.get("foon_held_out"),
                     m["unseen_recipes"], m.get("pseudo"), after.get("pseudo"), _average(m),
                     _average(after) if after else None]
            lines.append(f"| {label} | " + " | ".join("–" if c is None else f"{c:.1%}" for c in cells) + " |")
    return "\n".join(lines)


def _average(row: dict) -> float | None:
    """The paper's Average column: the mean of FOON, Unseen and Pseudo, where all three were measured."""
    columns = [row.get("foon_unseen_ingredients"), row.get("unseen_recipes"), row.get("pseudo")]
    return None if None in columns else sum(columns) / 3


def run(args: argparse.Namespace) -> int:
    torch.set_num_threads(args.threads)  # two threads on a shared machine ran many times slower
    if args.pseudo_dir is not None and not args.all_models:
        raise InvalidInputError("--pseudo-dir needs --all-models (the shipped models' Pseudo "
                                "figures need no folder)")
    if args.pseudo_dir is not None and not Path(args.pseudo_dir).is_dir():
        raise InvalidInputError(f"--pseudo-dir {args.pseudo_dir}: no such folder")
    for flag, path in (("--before", args.before), ("--after", args.after)):
        if not Path(path).is_file():
            raise InvalidInputError(f"{flag} {path}: no checkpoint there")
    if not 0 <= args.draws <= 20:
        raise InvalidInputError(f"--draws {args.draws}: give 0 to 20 more test draws")
    ckpt = load_checkpoint(args.model or DEFAULT_CHECKPOINT)
    proposer = Proposer(ckpt)
    before, after = _pseudo_pair(args, proposer)
    if args.no_line_memory:
        for loaded in (proposer, before, after):
            loaded.memory = None
    options = _train_options(ckpt.meta, args.epochs, args.train_size, args.resume)
    borrowed = args.all_models and args.models and ckpt.model.config.kind not in args.models
    if borrowed:
        _check_same_budget(ckpt.meta, options)
        if args.pseudo_dir is not None:  # its row after retraining is then --after's
            _check_retrained_from(args.after, after.meta, args.model or DEFAULT_CHECKPOINT)
    recipes, roles, held_out = cooking_knowledge()
    data_options = DatasetOptions(**{k: v for k, v in ckpt.meta.get("dataset", {}).items()
                                     if k in DatasetOptions.__dataclass_fields__})
    if args.foon_dir is not None and not Path(args.foon_dir).is_dir():
        raise InvalidInputError(f"--foon-dir {args.foon_dir}: no such folder")
    # with FOON, the dataset also holds the develop part's draws: its foon-test split is
    # FOON's unseen ingredients, and the project's splits stay what they were
    foon, skipped = (read_foon(args.foon_dir, NameResolver().similarities) if args.foon_dir is not None
                     else ([], []))
    dataset = build_dataset(recipes, roles, held_out, data_options, foon)
    result = evaluate(proposer, dataset, score, ckpt.model.config.kind)
    result["line_memory"] = proposer.memory is not None  # false: the decoder alone
    if args.foon_dir is not None:
        result["foon"] = evaluate_foon(proposer, foon, skipped, score)
    result["pseudo"] = _pseudo(proposer, before, after)
    command = _command(args)
    if args.all_models:
        more = _more_figures(foon, skipped)
        kept = {ckpt.model.config.kind: _borrowed_row(result, ckpt.meta)} if borrowed else {}
        if borrowed and args.pseudo_dir is not None:
            kept[ckpt.model.config.kind]["after"] = model_row(after, dataset, score, ckpt.model.config.kind,
                                                              more)
        trained = args.models or [key for key, _ in ROWS]
        result["models"] = {**compare_models(options, dataset, score, models=trained, more=more,
                                             retrain=_retraining(args.pseudo_dir, dataset)), **kept}
        save_results("table1", result["models"], command)
    for kind in args.ablation:
        if kind == "size":
            sizes = {"sizes": args.sizes} if args.sizes else {}
            result["ablation_size"] = size_ablation(options, dataset, score, **sizes)
        elif kind == "encoder":
            result["ablation_encoder"] = encoder_ablation(options, dataset, score,
                                                          known=_own_row(result, ckpt, options, ckpt.encoder))
        else:
            variant = {v: name for name, v in RECORDS_VARIANTS.items()}.get(
                (ckpt.model.config.kind, ckpt.model.config.object_records))
            known = _own_row(result, ckpt, replace(options, model=ckpt.model.config.kind), variant)
            result["ablation_records"] = records_ablation(options, dataset, score, known=known)
        save_results(f"ablation_{kind}", result[f"ablation_{kind}"], command)
    if args.draws:
        result["draws"] = _draws(args, proposer, ckpt.model.config.kind, result, dataset,
                                 (recipes, roles, held_out))
        if args.all_models or args.ablation or args.save:  # beside the tables, or the evaluation saved
            save_results("draws", result["draws"], command)
    if args.save:
        save_results("evaluate", result, command)
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(json.dumps({k: v for k, v in result.items() if k != "models"}, indent=1))
        if "models" in result:
            print(_table(result["models"]))
    return 0


def _more_figures(foon: list, skipped: list):
    """Each Table I model's figures beyond the project's splits: the hand-checked unseen
    recipes (Pseudo) and, with FOON, the FOON recipes never trained on."""
    from hybridplan.checked import score_checked

    def more(proposer: Proposer) -> dict:
        figures = {"pseudo": score_checked(proposer)["success"]}
        if foon:
            parts = evaluate_foon(proposer, foon, skipped, score)["parts"]
            figures["foon_held_out"] = parts[HELD_OUT]["success"]
        return figures

    return more


def _retraining(folder: Path | None, dataset) -> Retraining | None:
    """Table I's retraining on pseudo-data, under the shipped model's budget; None without a folder."""
    if folder is None:
        return None
    from hybridplan.pseudo_samples import PseudoBudget, add_pseudo

    budget = PseudoBudget()
    return Retraining(add_pseudo(dataset, folder, budget.per_recipe), budget.epochs, budget.replay)


def _pseudo_pair(args: argparse.Namespace, evaluated: Proposer) -> tuple[Proposer, Proposer]:
    """The Pseudo figures' models before and after retraining (--before, --after), each
    checkpoint loaded once: the evaluated one where it is either."""
    before, after = Path(args.before).resolve(), Path(args.after).resolve()
    loaded = {Path(args.model or DEFAULT_CHECKPOINT).resolve(): evaluated}
    for path in (before, after):
        if path not in loaded:
            loaded[path] = load_proposer(path)
    return loaded[before], loaded[after]


def _pseudo(evaluated: Proposer, before: Proposer, after: Proposer) -> dict:
    """The hand-checked unseen recipes (they ship in data/), scored by the models before and
    after retraining on pseudo-data, and by the evaluated one ("model"; scored again only
    where it is neither)."""
    from hybridplan.checked import pseudo_column, score_checked

    figures = pseudo_column(before, after)
    if evaluated is before or evaluated is after:
        figures["model"] = figures["before" if evaluated is before else "after"]
    else:
        figures["model"] = score_checked(evaluated)["success"]
    return figures


def _draws(args: argparse.Namespace, proposer: Proposer, kind: str, result: dict, dataset,
           knowledge: tuple) -> dict:
    """The evaluated model's, and every model trained here for Table I or the records
    ablation, success on the test split and on `args.draws` more test draws (the datasets
    of the next seeds)."""
    seeds = [dataset.options.seed + k for k in range(args.draws + 1)]
    draws = [dataset.splits["test"]] + [
        build_dataset(*knowledge, replace(dataset.options, seed=seed)).splits["test"] for seed in seeds[1:]]
    rows = {**result.get("models", {}), **result.get("ablation_records", {})}
    trained = [name for name, row in rows.items() if not row.get("checkpoint")]
    proposers = {kind: proposer, **{name: load_proposer(CHECKPOINTS / f"{name}.pt") for name in trained}}
    rates = evaluate_draws(proposers, draws, score)
    return {"seeds": seeds, "samples": [len(d) for d in draws], "unseen_ingredients": rates,
            "mean": {name: sum(r) / len(r) for name, r in rates.items()}}


def _model_list(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in dict(ROWS)]
    if not names or unknown:
        raise argparse.ArgumentTypeError(f"{text!r}: choose from {', '.join(k for k, _ in ROWS)}")
    return names


def _size_list(text: str) -> list[int]:
    try:
        sizes = [int(n) for n in text.split(",") if n.strip()]
    except ValueError:
        sizes = []
    if not sizes or min(sizes) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: give positive sample counts, e.g. 2000,6000")
    return sizes


BUDGET = ("epochs", "batch_size", "lr", "seed", "samples_per_recipe", "encoder", "train_size")


def _check_same_budget(meta: dict, options: TrainOptions) -> None:
    """The evaluated checkpoint may stand in Table I for a retrained copy only if it was
    trained under the comparison's budget."""
    if meta.get("options", {}).get("init", "None") != "None":  # fine-tuned: no budget to share
        raise InvalidInputError("the evaluated checkpoint was fine-tuned from another (train --init); "
                                "add its model to --models")
    trained = _train_options(meta, None, None)
    saved_size = meta.get("options", {}).get("train_size", "None")
    differ = [k for k in BUDGET if k != "train_size" and getattr(trained, k) != getattr(options, k)]
    if saved_size != str(options.train_size):
        differ.append("train_size")
    if differ:
        raise InvalidInputError(f"the evaluated checkpoint was trained with other {', '.join(differ)} "
                                f"than this comparison; add its model to --models")


def _own_row(result: dict, ckpt: Checkpoint, options: TrainOptions, row: str | None) -> dict[str, dict]:
    """The evaluated checkpoint as the ablation's row `row`, when it is a model of the
    ablation's kind trained under its budget (the shipped model is the encoder ablation's
    MiniLM CLS row and the records ablation's ours row); else nothing."""
    if row is None or ckpt.model.config.kind != options.model:
        return {}
    try:
        _check_same_budget(ckpt.meta, options)
    except InvalidInputError:
        return {}
    return {row: _checkpoint_row(result, ckpt.meta)}


def _checkpoint_row(result: dict, meta: dict) -> dict:
    row = {k: v for k, v in result.items() if k not in ("models", "foon", "pseudo")}
    return {**row, "train_seconds": round(float(meta.get("train_seconds", 0.0)), 1), "checkpoint": True}


def _check_retrained_from(after: Path, after_meta: dict, before: Path) -> None:
    """The --after checkpoint (at `after`, with `after_meta`) may stand as a borrowed row's
    model after retraining only if it was fine-tuned from that row's checkpoint (`before`)
    under the Pseudo budget (`PseudoBudget`)."""
    from hybridplan.pseudo_samples import PseudoBudget

    saved = after_meta.get("options", {})
    budget = PseudoBudget()
    init = saved.get("init", "None")  # a relative path was given from the repository's root
    same_start = init != "None" and (ROOT / init).resolve() == Path(before).resolve()
    same_budget = saved.get("epochs") == str(budget.epochs) and saved.get("replay") == str(budget.replay)
    if not (same_start and same_budget):
        raise InvalidInputError(f"--after {after} was not retrained from {before} under the Pseudo "
                                f"budget ({budget.epochs} epochs, a replay of {budget.replay}); "
                                "add its model to --models")


def _borrowed_row(result: dict, meta: dict) -> dict:
    """The evaluated checkpoint as a Table I row, with the figures `_more_figures` gives a
    model trained there, taken from what was measured on it already."""
    row = {**_checkpoint_row(result, meta), "pseudo": result["pseudo"]["model"]}
    if "foon" in result:
        row["foon_held_out"] = result["foon"]["parts"][HELD_OUT]["success"]
    return row


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces these results, for the results file."""
    words = ["hybridplan", "evaluate"]
    before = None if args.before == DEFAULT_CHECKPOINT else args.before
    after = None if args.after == PSEUDO_CHECKPOINT else args.after
    for flag, value in (("--model", args.model), ("--before", before), ("--after", after),
                        ("--foon-dir", args.foon_dir),
                        ("--pseudo-dir", args.pseudo_dir),
                        ("--epochs", args.epochs),
                        ("--train-size", args.train_size)):
        if value is not None:
            words += [flag, str(value)]
    if args.models:
        words += ["--models", ",".join(args.models)]
    if args.sizes:
        words += ["--sizes", ",".join(map(str, args.sizes))]
    if args.draws:
        words += ["--draws", str(args.draws)]
    words += ["--all-models"] * args.all_models + ["--resume"] * args.resume + ["--save"] * args.save
    words += [w for kind in args.ablation for w in ("--ablation", kind)]
    return shlex.join(words)


def _train_options(meta: dict, epochs: int | None, train_size: int | None,
                   resume: bool = False) -> TrainOptions:
    """The shipped model's training options, so comparisons run under the same budget."""
    saved = meta.get("options", {})
    base = TrainOptions()
    return TrainOptions(epochs=epochs or int(saved.get("epochs", base.epochs)),
                        batch_size=int(saved.get("batch_size", base.batch_size)),
                        lr=float(saved.get("lr", base.lr)), seed=int(saved.get("seed", base.seed)),
                        samples_per_recipe=int(saved.get("samples_per_recipe", base.samples_per_recipe)),
                        encoder=saved.get("encoder", base.encoder), train_size=train_size, progress=False,
                        resume=resume)
