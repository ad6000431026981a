"""The hand-checked unseen-recipe sets, and a proposer's success on them (Table I's Pseudo).

Two sets, each a request (a recipe title and its ingredients) with a gold subgoal sequence
that a person checked:

- `authored`: the 12 texts of `data/recipes-text/`, written for the project; each describes
  one of its FOON recipes, whose structure (authored by hand) is the gold. Six are unseen
  recipes (never trained on) and six training recipes; only the unseen six count as
  unseen recipes, the other six are a seen-recipe reference.
- `web`: the gold FOON files of `data/recipes-checked/`, web recipes of
  `../shared/recipes-web/recipes.jsonl` converted by the rules converter and corrected by
  hand (docs/pseudo.md). A file names its row only by number and the SHA-256 of its title;
  the title, which the proposer is asked with, is read back from `../shared` at run time
  (and checked against the hash), so that set is skipped, with a message, where it is absent.

`score_checked(proposer)` generates each request's subgoals greedily and scores them with
the project's success metric (`verify.metrics.score`: progress-line alignment against the
gold) over the unseen recipes of both sets together.
"""

from __future__ import annotations

import random
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from domains.cooking.equipment import missing_equipment
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.recipes import get_recipe, read_recipe
from domains.cooking.render import steps_of
from domains.core import Subgoal
from domains.errors import FoonFormatError, HybridPlanError
from domains.pddl.compile import compile_recipe
from domains.recipe import TRAIN, Recipe
from domains.steps import ConversionTask, format_steps
from hybridplan.intake import RecipeText, read_recipe_texts
from hybridplan.learning import judge, verbs
from hybridplan.pseudo import (
    DEVELOPMENT_ROWS,
    FOON_DIR,
    ROOT,
    WEB_FILE,
    PseudoOptions,
    read_web_rows,
    select_rows,
    title_hash,
)
from hybridplan.resolve import NameResolver
from learned.dataset import Sample
from learned.decode import Proposer
from learned.evaluate import generate
from learned.foon_data import defined_names
from verify.metrics import score
from verify.sense import check_sense
from verify.symbolic import validate

CHECKED_DIR = ROOT / "data" / "recipes-checked"
AUTHORED_DIR = ROOT / "data" / "recipes-text"
SEED = 0  # the shuffle of each request's ingredients, as the dataset shuffles its samples
_ROW = re.compile(r"#\s*source\s*:\s*recipes\.jsonl row (\d+)\s*$")
_HASH = re.compile(r"#\s*title-sha256\s*:\s*([0-9a-f]{64})\s*$")


@dataclass(frozen=True)
class GoldRecipe:
    """A hand-checked web recipe: its row of recipes.jsonl, its title's hash, its structure."""

    row: int
    title_sha256: str
    recipe: Recipe
    path: Path


def read_gold(path: Path) -> GoldRecipe:
    """A gold file of `data/recipes-checked/`; FoonFormatError naming it when its header
    lacks the row or the title's hash."""
    recipe = read_recipe(path)
    rows = [int(m.group(1)) for c in recipe.subgraph.comments if (m := _ROW.match(c))]
    hashes = [m.group(1) for c in recipe.subgraph.comments if (m := _HASH.match(c))]
    if len(rows) != 1 or len(hashes) != 1:
        raise FoonFormatError(str(path), 1, "a gold file's header names one "
                                            "'# source: recipes.jsonl row N' and one '# title-sha256: HEX'")
    return GoldRecipe(rows[0], hashes[0], recipe, Path(path))


def gold_recipes(folder: Path = CHECKED_DIR) -> list[GoldRecipe]:
    """Every gold file, by row."""
    return sorted((read_gold(p) for p in Path(folder).glob("*.txt")), key=lambda g: g.row)


def checked_rows(folder: Path = CHECKED_DIR) -> tuple[int, ...]:
    """The rows of recipes.jsonl the hand-checked set holds: never pseudo-data."""
    return tuple(g.row for g in gold_recipes(folder))


def checked_selection(rows: Sequence[RecipeText], count: int, foon_dir: Path | None = FOON_DIR,
                      resolver: NameResolver | None = None) -> list[tuple[int, str | None]]:
    """The rule that chose the web golds: among rows 1 to 342 (the rules converter's
    development half; the held-out half stays unread), those the pseudo-data selection
    takes (titles below the threshold to every training and unseen title), ordered by the
    SHA-256 of their title; each (row, None), or (row, the equipment it needs) for a row
    the kitchen cannot cook and that was passed over, until `count` rows are taken."""
    choices = select_rows(rows[:DEVELOPMENT_ROWS], PseudoOptions(foon_dir=foon_dir), resolver)
    taken = sorted((c for c in choices if c.status is None), key=lambda c: title_hash(c.text.title))
    picked: list[tuple[int, str | None]] = []
    for choice in taken:
        if sum(reason is None for _, reason in picked) == count:
            break
        lacking = missing_equipment(choice.text.instructions, DEFAULT_KITCHEN)
        picked.append((choice.row, ", ".join(lacking) if lacking else None))
    return picked


def check_plan(recipe: Recipe, subgoals: Sequence[Subgoal], kitchen: Kitchen = DEFAULT_KITCHEN) -> str | None:
    """Why `subgoals` do not make `recipe` in its own world (the validator's reason, else
    the sense check's first finding), or None when they do."""
    compiled = compile_recipe(recipe, kitchen)
    verdict = validate(compiled, subgoals)
    if not verdict.valid:
        return f"does not validate: {verdict.reason}"
    sense = check_sense(compiled.world, subgoals, {*recipe.ingredients, *kitchen.names()})
    return None if sense.ok else f"the sense check objects: {sense.findings[0].message}"


def check_gold(recipe: Recipe, kitchen: Kitchen = DEFAULT_KITCHEN) -> str | None:
    """The learn filter's checks on a gold recipe: written back as step lines and judged
    as a converter's output would be (lifted, compiled, validated, sense-checked), it must
    pass and give the file's own subgoals; and those validate and make sense in its world."""
    task = ConversionTask(recipe.name, recipe.ingredients, (), kitchen.names(), verbs())
    try:
        lifted, _, reason = judge(task, format_steps(steps_of(recipe)), kitchen)
        if reason is not None:
            return f"the filter objects: {reason}"
        if lifted is None or lifted.subgoals != recipe.subgoals:
            return "its steps, lifted again, give other subgoals than the file's"
        return check_plan(recipe, recipe.subgoals, kitchen)
    except HybridPlanError as error:
        return str(error)


def _request(title: str, recipe: Recipe, rng: random.Random) -> Sample:
    """The request: the title and the recipe's ingredients, shuffled, with the names its
    reading defines as candidates, as for a FOON recipe (`learned.foon_data`): a recipe
    learned from its text defines them the same way."""
    ingredients = list(recipe.ingredients)
    rng.shuffle(ingredients)
    return Sample(title, tuple(ingredients), recipe.subgoals, "checked",
                  defined=defined_names(recipe, ingredients))


def authored_samples(folder: Path = AUTHORED_DIR, unseen_only: bool = True) -> list[Sample]:
    """A request per authored text (its own title, its recipe's ingredients) with the
    project recipe's gold; with `unseen_only`, only the texts of unseen recipes."""
    rng = random.Random(SEED)
    samples = []
    for path in sorted(Path(folder).glob("*.txt")):
        recipe = get_recipe(path.stem.replace("_", " "))
        if unseen_only and recipe.split == TRAIN:
            continue
        title = read_recipe_texts(path)[0].title
        samples.append(_request(title, recipe, rng))
    return samples


def web_samples(web_file: Path = WEB_FILE, folder: Path = CHECKED_DIR) -> list[Sample]:
    """A request per gold web recipe, titled as its row of `web_file` (InvalidInputError
    when the file is absent; FoonFormatError when a row's title no longer has the hash)."""
    rows = read_web_rows(web_file)
    rng = random.Random(SEED)
    samples = []
    for gold in gold_recipes(folder):
        title = rows[gold.row - 1].title if gold.row <= len(rows) else ""
        if title_hash(title) != gold.title_sha256:
            raise FoonFormatError(str(gold.path), 1, f"row {gold.row} of {web_file} is not the recipe "
                                                     "this file was checked for (its title's hash differs)")
        samples.append(_request(title, gold.recipe, rng))
    return samples


def score_set(proposer: Proposer, samples: Sequence[Sample]) -> dict:
    """{"recipes", "success", "whole_plan_exact"} of greedy proposals against the gold."""
    return _figures(_proposed(proposer, samples))


Pairs = list[tuple[tuple[Subgoal, ...], tuple[Subgoal, ...]]]  # (proposed, gold) per request


def _proposed(proposer: Proposer, samples: Sequence[Sample]) -> Pairs:
    return list(zip(generate(proposer, samples), (s.subgoals for s in samples), strict=True))


def _figures(pairs: Pairs) -> dict:
    result = score(pairs)
    return {"recipes": len(pairs), "success": result.success_rate,
            "whole_plan_exact": result.whole_plan_exact}


def trained_on(proposer: Proposer, samples: Sequence[Sample]) -> int:
    """How many of the requests name a recipe the proposer was trained on: a model retrained
    on the converter's readings of the checked texts (`python -m hybridplan.pseudo
    --with-checked-texts`, the paper's setting) knows their titles; 0 for one without a record."""
    known = proposer.known
    return 0 if known is None else sum(s.recipe in known.trained for s in samples)


def score_checked(proposer: Proposer, web_file: Path = WEB_FILE) -> dict:
    """The proposer on the hand-checked unseen recipes: `recipes` and `success` over the
    authored unseen texts and the web golds together, each set's own figures under `sets`
    (with `trained_on` for the unseen ones, and the six authored training recipes as a seen
    reference), and `skipped` saying why a set was left out. Each request is proposed once,
    for its set and the pooled figures."""
    authored = authored_samples()
    unseen = _proposed(proposer, authored)
    seen = [s for s in authored_samples(unseen_only=False) if s.recipe not in {a.recipe for a in authored}]
    sets = {"authored_unseen": {**_figures(unseen), "trained_on": trained_on(proposer, authored)},
            "authored_seen": score_set(proposer, seen)}
    skipped = {}
    web: Pairs = []
    if Path(web_file).is_file():
        requests = web_samples(web_file)
        web = _proposed(proposer, requests)
        sets["web"] = {**_figures(web), "trained_on": trained_on(proposer, requests)}
    else:
        skipped["web"] = f"{web_file} is absent: the web golds are asked by their titles, read from there"
    overall = _figures(unseen + web)
    return {"recipes": overall["recipes"], "success": overall["success"],
            "whole_plan_exact": overall["whole_plan_exact"], "sets": sets, "skipped": skipped}


def pseudo_column(before: Proposer, after: Proposer, web_file: Path = WEB_FILE) -> dict:
    """Table I's Pseudo column: {"recipes", "before", "after", "sets", "skipped"}, the
    success on the hand-checked unseen recipes of a model trained without pseudo-data
    (`before`) and of one retrained on it (`after`), pooled and per set, with how many of a
    set's titles `after` was trained on (`trained_on_after`)."""
    first = score_checked(before, web_file)
    then = first if after is before else score_checked(after, web_file)
    sets = {}
    for name, figures in then["sets"].items():
        sets[name] = {"before": first["sets"][name]["success"], "after": figures["success"],
                      "recipes": figures["recipes"]}
        if "trained_on" in figures:
            sets[name]["trained_on_after"] = figures["trained_on"]
    return {"recipes": then["recipes"], "before": first["success"], "after": then["success"],
            "sets": sets, "skipped": then["skipped"]}


def main(argv: Sequence[str] | None = None) -> int:
    """`python -m hybridplan.checked [--model CKPT]`: the figures as one JSON object."""
    import argparse
    import json
    import sys

    import torch

    from learned.checkpoint import DEFAULT_CHECKPOINT, load_checkpoint

    parser = argparse.ArgumentParser(prog="python -m hybridplan.checked", description=main.__doc__)
    parser.add_argument("--model", type=Path, default=DEFAULT_CHECKPOINT, help="checkpoint (default shipped)")
    parser.add_argument("--web-file", type=Path, default=WEB_FILE)
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    try:
        result = score_checked(Proposer(load_checkpoint(args.model)), args.web_file)
    except HybridPlanError as error:
        print(f"hybridplan.checked: error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
