"""Pseudo-data: web recipes unlike the training recipes, converted and kept where verified.

The paper's procedure (section III-C), on `../shared/recipes-web/recipes.jsonl`:

1. **Select.** A row is kept when the cosine similarity of its title to the nearest
   training recipe title is below `threshold` (default 0.6), in the resolver's frozen text
   encoder (mean-pooled MiniLM, `hybridplan.resolve`). The training titles are the
   project's training recipes and, when the FOON folder is there, the FOON-111 recipes the
   proposer is trained on. The rows of the hand-checked web set (`data/recipes-checked/`)
   are dropped, and so is a row whose title is as close to an evaluation title (the
   project's unseen recipes, the hand-checked rows): no evaluation recipe may leak into
   training under another row. With `checked_texts` (the paper's setting, whose evaluation
   sets are its pseudo-data re-labelled by hand) the hand-checked rows' own texts are
   converted too; their hand-corrected gold files are never read, and every other row is
   chosen as without it.
2. **Convert** each kept row with a converter (`hybridplan.learning.learn_each`, the
   default `rules` backend), up to `attempts` outputs, and keep only structures the filter
   accepts (parsed, lifted, compiled, validated, sense-checked).
3. **Write** each accepted recipe as a FOON file (`r<row>-<title hash>.txt`, the header
   `learn` writes) into a folder outside the repository, with `manifest.json`: the seed,
   the threshold, the selection rule, the titles compared against (by count and hash) and
   per row its number, the SHA-256 of its title, its status and the reason. The manifest
   holds no title or text of a row.

    python -m hybridplan.pseudo [--threshold 0.6] [--out DIR] [--limit N] [--seed 0] [--with-checked-texts]

The samples for training are made from the folder by `hybridplan.pseudo_samples`.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from domains.cooking.recipes import load_recipes
from domains.errors import InvalidInputError
from domains.foon.format import write_subgraph
from domains.recipe import TRAIN
from hybridplan.intake import RecipeText, read_recipe_texts
from hybridplan.learning import Learned, LearnOptions, learn_each, with_header
from hybridplan.resolve import NameResolver
from hybridplan.suite import write_atomic

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
WEB_FILE = SHARED / "recipes-web" / "recipes.jsonl"
FOON_DIR = SHARED / "foon"
# Below this cosine a web title is "unseen": no training title means the same dish. At
# 0.6 a title shares at most a word or two with its nearest training title ("lemon
# chicken" against "chicken noodle soup" is 0.55); see docs/pseudo.md for the counts.
THRESHOLD = 0.6
REPORTED_THRESHOLDS = (0.4, 0.5, 0.6, 0.7, 0.8)
# Rows 1 to 342 (file order) are the converter's development half; 343 on its held-out one.
DEVELOPMENT_ROWS = 342
MANIFEST = "manifest.json"
SELECTION_RULE = ("rows of recipes.jsonl whose title's cosine similarity (mean-pooled MiniLM) to "
                  "the nearest training recipe title, and to the nearest evaluation title (unseen "
                  "project recipes, hand-checked rows), is below the threshold; less the hand-checked rows")
# Statuses of a row that was not converted.
SIMILAR, NEAR_EVALUATION, CHECKED, NOT_DRAWN = "similar", "near evaluation", "checked", "not drawn"


def title_hash(title: str) -> str:
    """The SHA-256 of a title (UTF-8): how the repository names a web row without its text."""
    return hashlib.sha256(title.encode("utf-8")).hexdigest()


def read_web_rows(path: Path = WEB_FILE) -> list[RecipeText]:
    """The web recipes in file order (row n is element n - 1); InvalidInputError naming
    the file when it is absent."""
    if not Path(path).is_file():
        raise InvalidInputError(f"{path}: no such file (the web recipes live in ../shared/recipes-web)")
    return read_recipe_texts(path)


def training_titles(foon_dir: Path | None = FOON_DIR) -> tuple[str, ...]:
    """The titles the proposer is trained on: the project's training recipes, and the
    FOON-111 recipes when `foon_dir` is a folder (the FOON column trains on them)."""
    titles = [r.name for r in load_recipes() if r.split == TRAIN]
    if foon_dir is not None and Path(foon_dir).is_dir():
        from domains.foon.format import read_subgraph
        from learned.foon_data import foon_recipe_name, subgraph_files

        titles += [foon_recipe_name(read_subgraph(path).name) for path in subgraph_files(foon_dir)]
    return tuple(sorted({t for t in titles if t}))


def evaluation_titles() -> tuple[str, ...]:
    """The project's unseen recipes: the evaluation titles no pseudo recipe may resemble."""
    return tuple(r.name for r in load_recipes() if r.split != TRAIN)


def nearest_similarity(titles: Sequence[str], reference: Sequence[str],
                       resolver: NameResolver | None = None) -> list[float]:
    """Each title's cosine similarity to its nearest `reference` title."""
    if not titles:
        return []
    scores = (resolver or NameResolver()).similarities(list(titles), list(reference))
    return [float(s) for s in scores.max(dim=1).values]


def threshold_counts(similarities: Sequence[float],
                     thresholds: Sequence[float] = REPORTED_THRESHOLDS) -> dict[str, int]:
    """How many rows each threshold keeps (similarity strictly below it)."""
    return {f"{t:.2f}": sum(s < t for s in similarities) for t in thresholds}


@dataclass(frozen=True)
class PseudoOptions:
    """`limit` converts only that many selected rows (a seeded draw); `attempts` bounds the
    converter's outputs a row; `foon_dir` adds FOON-111's titles to the training titles;
    `checked_texts` converts the texts of the hand-checked `excluded_rows` too."""

    threshold: float = THRESHOLD
    seed: int = 0
    attempts: int = 5
    limit: int | None = None
    backend: str = "rules"
    foon_dir: Path | None = FOON_DIR
    web_file: Path = WEB_FILE
    excluded_rows: frozenset[int] = field(default_factory=frozenset)
    checked_texts: bool = False

    def check(self) -> None:
        if not 0.0 < self.threshold <= 1.0:
            raise InvalidInputError(f"--threshold {self.threshold}: give a cosine in (0, 1]")
        if not 1 <= self.attempts <= 20:
            raise InvalidInputError(f"--attempts {self.attempts}: must be 1 to 20")
        if self.limit is not None and self.limit < 1:
            raise InvalidInputError(f"--limit {self.limit}: must be at least 1")


@dataclass(frozen=True)
class RowChoice:
    """One web row and whether the selection takes it (`status` None) or why not."""

    row: int
    text: RecipeText
    similarity: float
    status: str | None


def select_rows(rows: Sequence[RecipeText], options: PseudoOptions,
                resolver: NameResolver | None = None) -> list[RowChoice]:
    """Every row with the selection's verdict (see the module's docstring), in file order."""
    resolver = resolver or NameResolver()
    titles = [r.title for r in rows]
    near_train = nearest_similarity(titles, training_titles(options.foon_dir), resolver)
    checked = [titles[n - 1] for n in sorted(options.excluded_rows) if n <= len(rows)]
    held_out = [*evaluation_titles(), *checked]
    near_eval = nearest_similarity(titles, held_out, resolver)
    choices = []
    for number, (text, train, held) in enumerate(zip(rows, near_train, near_eval, strict=True), start=1):
        is_checked = number in options.excluded_rows
        status = (CHECKED if is_checked and not options.checked_texts else
                  SIMILAR if train >= options.threshold else
                  # a checked row is its own nearest evaluation title
                  NEAR_EVALUATION if held >= options.threshold and not is_checked else None)
        choices.append(RowChoice(number, text, train, status))
    if options.limit is not None:
        taken = [c for c in choices if c.status is None]
        drawn = {c.row for c in random.Random(options.seed).sample(taken, min(options.limit, len(taken)))}
        choices = [c if c.status is not None or c.row in drawn else
                   RowChoice(c.row, c.text, c.similarity, NOT_DRAWN) for c in choices]
    return choices


def file_name(row: int, title: str) -> str:
    """A pseudo recipe's file: its row and the first 12 hex digits of its title's hash."""
    return f"r{row:04d}-{title_hash(title)[:12]}.txt"


def generate(options: PseudoOptions, out: Path, progress: bool = True) -> dict:
    """Select, convert and write (see the module's docstring); returns the manifest, which
    is also written to `out/manifest.json` once every recipe file is in place."""
    options.check()
    from hybridplan.checked import checked_rows
    from learned.convert.backends import make_converter

    if not options.excluded_rows:
        options = replace(options, excluded_rows=frozenset(checked_rows()))
    out.mkdir(parents=True, exist_ok=True)
    resolver = NameResolver()
    choices = select_rows(read_web_rows(options.web_file), options, resolver)
    chosen = [c for c in choices if c.status is None]
    learn = LearnOptions(attempts=options.attempts)
    results: dict[int, Learned] = {}
    converter = make_converter(options.backend)
    learned_each = learn_each([c.text for c in chosen], converter, learn, None, resolver)
    for index, (choice, learned) in enumerate(zip(chosen, learned_each, strict=True), start=1):
        if learned.recipe is not None:
            write_subgraph(with_header(learned, f"recipes.jsonl row {choice.row}").subgraph,
                           out / file_name(choice.row, choice.text.title))
        results[choice.row] = learned
        if progress:
            print(f"\r[{index}/{len(chosen)}] row {choice.row}: {learned.status:8s}", end="", file=sys.stderr)
    if progress and chosen:
        print(file=sys.stderr)
    manifest = _manifest(options, choices, results)
    _drop_stale(out, {r["file"] for r in manifest["rows"] if "file" in r})
    write_atomic(out / MANIFEST, json.dumps(manifest, indent=1) + "\n")
    return manifest


def _drop_stale(out: Path, kept: set[str]) -> None:
    """Remove pseudo recipes an earlier run left in `out` that this run did not accept
    (another threshold, a --limit draw), so the folder is what its manifest says."""
    for path in out.glob("r[0-9][0-9][0-9][0-9]-*.txt"):
        if path.name not in kept:
            path.unlink()


def _manifest(options: PseudoOptions, choices: Sequence[RowChoice], results: dict[int, Learned]) -> dict:
    reference = training_titles(options.foon_dir)
    rows = []
    for c in choices:
        learned = results.get(c.row)
        status = learned.status if learned is not None else c.status
        reason = learned.reason if learned is not None else _why(c.status, options.threshold)
        row = {"row": c.row, "title_sha256": title_hash(c.text.title), "similarity": round(c.similarity, 4),
               "status": status, "reason": reason}
        if learned is not None:
            row["attempts"] = len(learned.attempts)
            if learned.recipe is not None:
                row["file"] = file_name(c.row, c.text.title)
        rows.append(row)
    similarities = [c.similarity for c in choices]
    options_dict = {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(options).items()
                    if k != "excluded_rows"}
    return {"seed": options.seed, "threshold": options.threshold, "selection_rule": SELECTION_RULE,
            "options": options_dict, "excluded_rows": sorted(options.excluded_rows),
            "training_titles": {"count": len(reference), "sha256": title_hash("\n".join(reference))},
            "rows_kept_by_threshold": threshold_counts(similarities),
            "statuses": dict(Counter(r["status"] for r in rows)), "rows": rows}


def _why(status: str | None, threshold: float) -> str | None:
    return {SIMILAR: f"its title is at cosine {threshold} or more to a training title",
            NEAR_EVALUATION: f"its title is at cosine {threshold} or more to an evaluation title",
            CHECKED: "a row of the hand-checked evaluation set", NOT_DRAWN: "not in the --limit draw"
            }.get(status or "")


def default_folder() -> Path:
    """Where pseudo recipes go unless `--out` says: $HYBRIDPLAN_PSEUDO_DIR, else the user
    cache folder's hybridplan/pseudo (~/.cache/hybridplan/pseudo)."""
    chosen = os.environ.get("HYBRIDPLAN_PSEUDO_DIR")
    if chosen:
        return Path(chosen)
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache) / "hybridplan" / "pseudo"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hybridplan.pseudo", description=__doc__.splitlines()[0])
    parser.add_argument("--threshold", type=float, default=THRESHOLD, help=f"cosine (default {THRESHOLD})")
    parser.add_argument("--seed", type=int, default=0, help="the --limit draw's seed (default 0)")
    parser.add_argument("--attempts", type=int, default=5, help="converter outputs per row (default 5)")
    parser.add_argument("--limit", type=int, default=None, help="convert only N selected rows")
    parser.add_argument("--backend", choices=("rules", "local"), default="rules")
    parser.add_argument("--web-file", type=Path, default=WEB_FILE)
    parser.add_argument("--foon-dir", type=Path, default=FOON_DIR,
                        help="FOON-111, whose titles count as training titles (absent: project's only)")
    parser.add_argument("--out", type=Path, default=None, help=f"folder (default {default_folder()})")
    parser.add_argument("--with-checked-texts", action="store_true",
                        help="convert the hand-checked rows' texts too (the paper's setting; not their gold)")
    args = parser.parse_args(argv)
    import torch

    from domains.errors import HybridPlanError
    from hybridplan.commands.common import writable_folder

    torch.set_num_threads(1)
    try:
        out = writable_folder(args.out or default_folder(), "--out")
        options = PseudoOptions(args.threshold, args.seed, args.attempts, args.limit, args.backend,
                                args.foon_dir, args.web_file, checked_texts=args.with_checked_texts)
        manifest = generate(options, out)
    except HybridPlanError as error:
        print(f"hybridplan.pseudo: error: {error}", file=sys.stderr)
        return 2
    print(json.dumps({k: manifest[k] for k in ("threshold", "rows_kept_by_threshold", "statuses")}))
    print(f"-> {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
