"""`hybridplan learn FILE...`: turn recipes given as text into verified FOON recipes.

Each file is a plain-text recipe, schema.org Recipe JSON(-LD), a recipes.jsonl row (`.json`)
or many (`.jsonl`), or a saved HTML page (with `--url`). A converter writes each recipe's
steps; only an output that compiles, validates and passes the sense check is kept, as a
FOON file under `--out` that `hybridplan plan --recipe-file` plans.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.commands.common import writable_file, writable_folder

BACKENDS = ("rules", "local", "openai")
DEFAULT_BACKEND = "rules"  # learned.convert.backends.DEFAULT_BACKEND, without importing it


def default_folder() -> Path:
    """Where learned recipes go unless `--out` says otherwise: $HYBRIDPLAN_HOME/recipes, or
    the XDG data folder's hybridplan/recipes (~/.local/share/hybridplan/recipes)."""
    home = os.environ.get("HYBRIDPLAN_HOME")
    if home:
        return Path(home) / "recipes"
    data = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data) / "hybridplan" / "recipes"


def add_converter_options(p: argparse.ArgumentParser) -> None:
    """The options that choose and bound a converter (`learn` and `plan --recipe-file`)."""
    p.add_argument("--backend", choices=BACKENDS, default=DEFAULT_BACKEND,
                   help="rules: the rule-based converter; local: the packaged SmolLM2 (or "
                        "--llm-model); openai: an OpenAI-compatible server at --llm-url "
                        f"(default {DEFAULT_BACKEND})")
    p.add_argument("--llm-model", metavar="NAME_OR_PATH",
                   help="local: a model folder or .gguf file; openai: the model name")
    p.add_argument("--llm-url", metavar="URL", help="openai: the server's base URL, e.g. "
                                                    "http://127.0.0.1:8080/v1 (key: $HYBRIDPLAN_LLM_API_KEY)")
    p.add_argument("--attempts", type=int, default=5,
                   help="converter outputs to try per recipe before giving up (default 5)")
    p.add_argument("--url", help="the page's address, for a saved HTML page")


MAX_ATTEMPTS = 20


def check_converter_options(args: argparse.Namespace) -> None:
    """Refuse a bad combination of converter options before anything loads."""
    if not 1 <= args.attempts <= MAX_ATTEMPTS:
        raise InvalidInputError(f"--attempts {args.attempts}: must be 1 to {MAX_ATTEMPTS}")
    if args.backend == "openai" and not (args.llm_url and args.llm_model):
        raise InvalidInputError("--backend openai needs --llm-url and --llm-model")
    if args.backend == "rules" and (args.llm_url or args.llm_model):
        raise InvalidInputError("--backend rules takes no --llm-url or --llm-model")


def converter_from(args: argparse.Namespace):
    """The converter the options name (loading a local model takes seconds)."""
    from learned.convert.backends import make_converter

    if args.backend == "openai":
        return make_converter("openai", base_url=args.llm_url, model=args.llm_model)
    if args.backend == "local":
        return make_converter("local", model_path=Path(args.llm_model) if args.llm_model else None)
    return make_converter("rules")


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan learn` to its parser."""
    p.description = __doc__
    p.add_argument("files", nargs="+", type=Path, metavar="FILE", help="recipe files to learn")
    add_converter_options(p)
    p.add_argument("--out", type=Path, default=None,
                   help=f"folder for the learned FOON files (default {default_folder()})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    retraining = p.add_argument_group("retraining the proposer on the learned recipes")
    retraining.add_argument("--retrain", action="store_true",
                            help="then fine-tune the shipped proposer on every recipe in --out, beside a "
                                 "replay of the project's own, into --model-out")
    retraining.add_argument("--model-out", type=Path, default=None, metavar="FILE",
                            help="the retrained checkpoint (default ~/.local/share/hybridplan/models/"
                                 "ours.pt, or $HYBRIDPLAN_HOME/models/ours.pt); plan with it: "
                                 "plan --model FILE")
    retraining.add_argument("--epochs", type=int, default=2, help="retraining epochs (default 2)")
    retraining.add_argument("--replay", type=int, default=2000,
                            help="the project's own samples replayed beside them (default 2000)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from hybridplan.intake import read_recipe_texts

    check_converter_options(args)
    folder = writable_folder(args.out or default_folder(), "--out")
    retraining = _retraining(args)
    texts = [text for path in args.files for text in read_recipe_texts(path, url=args.url)]
    import torch
    from tqdm import tqdm

    from hybridplan.learning import LearnOptions, learn_each

    torch.set_num_threads(1)
    converter = converter_from(args)
    options = LearnOptions(attempts=args.attempts)
    results = list(tqdm(learn_each(texts, converter, options, folder), total=len(texts), desc="learning",
                        unit="recipe", file=sys.stderr, disable=len(texts) < 2))
    summary = {"recipes": len(results), "accepted": sum(r.recipe is not None for r in results),
               "attempts": sum(len(r.attempts) for r in results), "backend": converter.name,
               "results": [r.to_dict() for r in results]}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        for r in results:
            where = f" -> {r.file}" if r.file else ""
            print(f"{r.title}: {r.status} after {len(r.attempts)} attempt(s)"
                  + (f" ({r.reason})" if r.reason else "") + where)
        print(f"{summary['accepted']} of {summary['recipes']} accepted")
    if retraining is not None:
        from hybridplan.retrain import retrain

        out, options = retraining
        path = retrain(folder, out, options, announce=lambda line: print(line, file=sys.stderr))
        print(f"retrained model: {path} (plan with it: hybridplan plan --model {path} ...)", file=sys.stderr)
    return 0 if summary["accepted"] == summary["recipes"] else 1


def _retraining(args: argparse.Namespace):
    """(model out, RetrainOptions) with --retrain, checked before any learning; else None."""
    if not args.retrain:
        if args.model_out is not None:
            raise InvalidInputError("--model-out needs --retrain")
        return None
    from hybridplan.retrain import RetrainOptions, check_model_out, default_model_out

    out = args.model_out or default_model_out()
    check_model_out(out)
    options = RetrainOptions(epochs=args.epochs, replay=args.replay, progress=not args.json)
    options.check()
    writable_file(out, "--model-out")
    return out, options
