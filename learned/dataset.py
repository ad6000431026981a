"""The proposer's data: (recipe, ingredients, subgoal sequence) samples, split three ways.

- train: object and order replacement over the training recipes, never holding a held-out
  substitute;
- test ("unseen ingredients"): the same recipes, every sample holding at least one held-out
  substitute (about one sample in ten, the paper's 18k/2k);
- unseen ("unseen recipes"): recipes never trained on, with their own ingredients plus a
  few substitutions;
- foon-test (FOON unseen ingredients): with FOON recipes (learned/foon_data.py), draws of
  the DEVELOP part's recipes are added to train the same way, and those holding a held-out
  substitute form this split; the HELD_OUT part's recipes are never drawn.
Every sample's ingredient list is shuffled so the model cannot lean on positions.
Everything is a pure function of the inputs and the seed.
"""

from __future__ import annotations

import json
import random
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Protocol

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.foon.split import DEVELOP
from domains.skills import SKILLS
from learned.augment import ALTERNATIVES, choose_replacements, rename, swap_orders

ROOT = Path(__file__).resolve().parents[1]
CACHE_ROOT = ROOT / "data" / "cache" / "datasets"
CARD_PATH = ROOT / "data" / "datasets" / "DATASET.md"
BASE_RELATIONS = ("in", "on", "off", "open", "closed")
TRAIN, FOON_TEST = "train", "foon-test"
SPLITS = (TRAIN, "test", "unseen", FOON_TEST)


class RecipeLike(Protocol):
    name: str
    split: str
    category: str
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]


SubstitutionRoles = Mapping[str, Mapping[str, Sequence[str]]]


class FoonLike(Protocol):
    """A FOON recipe as learned/foon_data.py reads it."""

    name: str
    file: str
    part: str
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]
    defined: tuple[str, ...]
    roles: Mapping[str, Sequence[str]]


@dataclass(frozen=True)
class Sample:
    recipe: str
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]
    split: str
    substitutions: tuple[tuple[str, str], ...] = ()
    defined: tuple[str, ...] = ()  # names the recipe's reading defines (a FOON recipe's products, places)

    def to_json(self) -> str:
        return json.dumps({"recipe": self.recipe, "ingredients": list(self.ingredients),
                           "subgoals": [s.to_dict() for s in self.subgoals], "split": self.split,
                           "substitutions": [list(p) for p in self.substitutions],
                           "defined": list(self.defined)})

    @classmethod
    def from_json(cls, line: str) -> Sample:
        d = json.loads(line)
        return cls(d["recipe"], tuple(d["ingredients"]),
                   tuple(Subgoal.from_dict(s) for s in d["subgoals"]), d["split"],
                   tuple(tuple(p) for p in d.get("substitutions", ())), tuple(d.get("defined", ())))


@dataclass(frozen=True)
class DatasetOptions:
    seed: int = 0
    samples_per_recipe: int = 1000
    test_fraction: float = 0.1
    unseen_per_recipe: int = 20
    swap_tries: int = 6
    foon_per_recipe: int = 80  # draws per DEVELOP FOON recipe, where FOON recipes are given


@dataclass(frozen=True)
class Vocab:
    """What the model can name: skills, action sets, relations, and the fixed candidates
    (kitchen objects, products and packages seen in training) beside each sample's own
    ingredients and the names its recipe defines."""

    skills: tuple[str, ...]
    action_sets: tuple[tuple[str, ...], ...]
    relations: tuple[str, ...]
    fixed: tuple[str, ...]

    def to_dict(self) -> dict:
        return {k: [list(x) if isinstance(x, tuple) else x for x in v] for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, d: dict) -> Vocab:
        return cls(tuple(d["skills"]), tuple(tuple(a) for a in d["action_sets"]),
                   tuple(d["relations"]), tuple(d["fixed"]))


@dataclass
class Dataset:
    options: DatasetOptions
    vocab: Vocab
    splits: dict[str, list[Sample]] = field(default_factory=dict)

    def phrases(self) -> list[str]:
        """Every name any sample or the vocabulary holds, for the embedding cache."""
        names = set(self.vocab.fixed)
        for samples in self.splits.values():
            for s in samples:
                names.update(s.ingredients)
                names.update(s.defined)
                names.add(s.recipe)
        return sorted(names)


def _check_recipes(recipes: Sequence[RecipeLike]) -> None:
    if not recipes:
        raise InvalidInputError("recipes: the list is empty")
    names = [r.name for r in recipes]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise InvalidInputError(f"recipes: names given twice: {dupes}")
    for r in recipes:
        if r.split not in ("train", "unseen"):
            raise InvalidInputError(f"recipe {r.name!r}: split must be train or unseen, not {r.split!r}")
        if not r.subgoals:
            raise InvalidInputError(f"recipe {r.name!r} has no subgoals")


def _sample(recipe: RecipeLike | FoonLike, mapping: dict[str, str], split: str, rng: random.Random,
            swap_tries: int, defined: tuple[str, ...] = ()) -> Sample:
    ingredients = [mapping.get(i, i) for i in recipe.ingredients]
    rng.shuffle(ingredients)
    subgoals = swap_orders(rename(recipe.subgoals, mapping), rng, swap_tries)
    return Sample(recipe.name, tuple(ingredients), subgoals, split, tuple(sorted(mapping.items())), defined)


def _train_samples(recipe: RecipeLike, roles: SubstitutionRoles, held_out: frozenset[str],
                   options: DatasetOptions, rng: random.Random) -> Iterable[Sample]:
    table = roles.get(recipe.name, {})
    for _ in range(options.samples_per_recipe):
        test = rng.random() < options.test_fraction
        mapping = choose_replacements(table, set(recipe.ingredients), held_out, rng, test)
        holds = any(a in held_out for a in mapping.values())
        yield _sample(recipe, mapping, "test" if holds else "train", rng, options.swap_tries)


def _unseen_samples(recipe: RecipeLike, roles: SubstitutionRoles, held_out: frozenset[str],
                    options: DatasetOptions, rng: random.Random) -> Iterable[Sample]:
    table = roles.get(recipe.name, {})
    for k in range(options.unseen_per_recipe):
        mapping = {} if k == 0 else choose_replacements(table, set(recipe.ingredients), frozenset(),
                                                        rng, False)
        mapping = dict(list(mapping.items())[:2])  # a few substitutions, not many
        yield _sample(recipe, mapping, "unseen", rng, options.swap_tries)


def _foon_samples(recipe: FoonLike, held_out: frozenset[str], options: DatasetOptions,
                  rng: random.Random) -> Iterable[Sample]:
    """Draws of a DEVELOP FOON recipe, as `_train_samples` draws a project recipe's, its
    roles from the catalogue. An ingredient the recipe itself holds that is held out is
    replaced, where its role allows, in the training draws; a draw still holding a held-out
    name is a FOON_TEST sample, so training never sees one."""
    for _ in range(options.foon_per_recipe):
        test = rng.random() < options.test_fraction
        mapping = choose_replacements(recipe.roles, set(recipe.ingredients), held_out, rng, test)
        if not test:
            _replace_held_out(recipe, mapping, held_out, rng)
        holds = any(mapping.get(i, i) in held_out for i in recipe.ingredients)
        yield _sample(recipe, mapping, FOON_TEST if holds else TRAIN, rng, options.swap_tries, recipe.defined)


def foon_draws(foon: Sequence[FoonLike], held_out: frozenset[str], options: DatasetOptions,
               rng: random.Random) -> Iterable[Sample]:
    """The draws of every DEVELOP recipe of `foon`, in file order: `foon_per_recipe` each,
    TRAIN or FOON_TEST (a draw holding a held-out name). A pseudo recipe is drawn the same
    way: it too names products of its own and takes its roles from the catalogue."""
    for recipe in sorted(foon, key=lambda r: r.file):
        if recipe.part == DEVELOP:
            yield from _foon_samples(recipe, held_out, options, rng)


def _replace_held_out(recipe: FoonLike, mapping: dict[str, str], held_out: frozenset[str],
                      rng: random.Random) -> None:
    """Map each held-out ingredient of the recipe itself that `mapping` keeps to an
    alternative that is not held out, where its role has one."""
    used = set(recipe.ingredients) | set(mapping.values())
    for name in recipe.ingredients:
        if name in held_out and name not in mapping:
            alternatives = [a for a in recipe.roles.get(name, ()) if a not in held_out and a not in used]
            if alternatives:
                mapping[name] = rng.choice(alternatives)
                used.add(mapping[name])


def build_vocab(train: Sequence[Sample]) -> Vocab:
    action_sets = sorted({s.actions for x in train for s in x.subgoals})
    relations = list(BASE_RELATIONS) + sorted({s.relation for x in train for s in x.subgoals}
                                              - set(BASE_RELATIONS))
    fixed = set(DEFAULT_KITCHEN.names())
    for x in train:
        own = set(x.ingredients) | set(x.defined)  # a recipe's defined names are its own, not fixed
        fixed.update(n for s in x.subgoals for n in (s.object, s.target) if n not in own)
    return Vocab(SKILLS, tuple(action_sets), tuple(relations), tuple(sorted(fixed)))


def build_dataset(recipes: Sequence[RecipeLike], roles: SubstitutionRoles, held_out: Iterable[str],
                  options: DatasetOptions = DatasetOptions(), foon: Sequence[FoonLike] = ()) -> Dataset:
    """Samples for every recipe: train and test from "train" recipes, unseen from the rest;
    then, for the DEVELOP part of `foon`, train and foon-test (drawn after the project's,
    so the project's samples are the same with or without FOON).

    The vocabulary comes from the train split alone, so nothing of the test names leaks.
    """
    _check_recipes(recipes)
    held = frozenset(held_out)
    rng = random.Random(options.seed)
    splits: dict[str, list[Sample]] = {name: [] for name in SPLITS}
    for recipe in sorted(recipes, key=lambda r: r.name):
        make = _train_samples if recipe.split == "train" else _unseen_samples
        for sample in make(recipe, roles, held, options, rng):
            splits[sample.split].append(sample)
    for sample in foon_draws(foon, held, options, rng):
        splits[sample.split].append(sample)
    leaked = [s for s in splits["train"] if held & set(s.ingredients)]
    assert not leaked, "a training sample holds a held-out ingredient"
    return Dataset(options, build_vocab(splits["train"]), splits)


def save_dataset(dataset: Dataset, root: Path = CACHE_ROOT) -> Path:
    """JSON lines per split and meta.json under root/<seed>/."""
    folder = Path(root) / str(dataset.options.seed)
    folder.mkdir(parents=True, exist_ok=True)
    for name, samples in dataset.splits.items():
        (folder / f"{name}.jsonl").write_text("".join(s.to_json() + "\n" for s in samples))
    meta = {"options": asdict(dataset.options), "vocab": dataset.vocab.to_dict(),
            "counts": {k: len(v) for k, v in dataset.splits.items()}}
    (folder / "meta.json").write_text(json.dumps(meta, indent=1))
    return folder


def load_dataset(folder: Path) -> Dataset:
    meta = json.loads((Path(folder) / "meta.json").read_text())
    splits = {name: [Sample.from_json(line) for line in
                     (Path(folder) / f"{name}.jsonl").read_text().splitlines() if line]
              if (Path(folder) / f"{name}.jsonl").is_file() else []  # written before the split existed
              for name in SPLITS}
    return Dataset(DatasetOptions(**meta["options"]), Vocab.from_dict(meta["vocab"]), splits)


def _count_table(dataset: Dataset) -> list[str]:
    rows = ["| split | samples | recipes | distinct ingredients | mean subgoals |", "|---|---|---|---|---|"]
    for name in SPLITS:
        samples = dataset.splits[name]
        recipes = {s.recipe for s in samples}
        ingredients = {i for s in samples for i in s.ingredients}
        mean = sum(len(s.subgoals) for s in samples) / max(1, len(samples))
        rows.append(f"| {name} | {len(samples)} | {len(recipes)} | {len(ingredients)} | {mean:.1f} |")
    return rows


def _pseudo_rules(pseudo: int, per_recipe: int) -> list[str]:
    """The card's lines on the pseudo-data share, none without it."""
    if not pseudo:
        return []
    return [
        "- pseudo-data (web recipes converted from text and verified, `python -m hybridplan.pseudo`):",
        f"  {per_recipe} draws per recipe ({pseudo} recipes), train split only, with object replacement",
        "  over roles from the catalogue and order replacement; their products are their own names.",
    ]


def _foon_rules(dataset: Dataset, pseudo: frozenset[str]) -> list[str]:
    """The card's lines on the FOON share, none where the dataset has no FOON sample."""
    foon = {s.recipe for s in dataset.splits["train"] + dataset.splits[FOON_TEST] if s.defined} - pseudo
    if not foon:
        return []
    return [
        f"- FOON-111 (`../shared/foon`, read at build time): {dataset.options.foon_per_recipe} draws per",
        f"  recipe of the FOON split's DEVELOP part that compiles ({len(foon)} recipe names), with",
        "  their derived gold subgoals, object replacement over roles from the catalogue (the",
        f"  {ALTERNATIVES} names of the ingredient's kind nearest its own that afford what the recipe does",
        "  to it, as far as it does itself) and order replacement; a draw holding a",
        "  held-out substitute goes to foon-test (FOON unseen ingredients). The HELD_OUT part's",
        "  recipes are never drawn: they measure FOON recipes never trained on.",
    ]


def dataset_card(dataset: Dataset, command: str, pseudo: frozenset[str] = frozenset(),
                 pseudo_per_recipe: int = 0) -> str:
    """The Markdown dataset card, written from the data itself; `pseudo` names the train
    split's pseudo recipes, drawn `pseudo_per_recipe` times each."""
    v = dataset.vocab
    held = sorted({i for s in dataset.splits["test"] for i in s.ingredients}
                  - {i for s in dataset.splits["train"] for i in s.ingredients})
    lines = [
        "# Proposer dataset", "",
        f"Generated by `{command}` (seed {dataset.options.seed}); regenerate rather than edit.",
        "Files: `data/cache/datasets/<seed>/{train,test,unseen,foon-test}.jsonl` and `meta.json`"
        " (git-ignored).", "",
        "## Format", "",
        "One JSON object a line: `recipe` (name), `ingredients` (shuffled list of names), `subgoals`",
        "(list of `{actions, object, relation, target}`), `split`, `substitutions` "
        "(pairs role -> alternative), `defined` (the names a FOON or pseudo recipe's reading",
        "defines, its products and places, choosable beside the fixed candidates; empty for the",
        "project's recipes).", "",
        "## Split rules", "",
        "- train: object replacement (a random subset of each recipe's ingredient roles replaced by",
        "  substitutes) and order replacement (adjacent subgoals with equal actions and relation on",
        "  different, independent objects swapped); no sample holds a held-out substitute.",
        f"- test (unseen ingredients): about {dataset.options.test_fraction:.0%} of the draws per training"
        " recipe; each holds at least one held-out substitute.",
        "- unseen (unseen recipes): recipes whose split is `unseen`, never trained on; their own",
        "  ingredients plus at most two substitutions.",
        f"- {dataset.options.samples_per_recipe} draws per training recipe,"
        f" {dataset.options.unseen_per_recipe} per unseen recipe.",
        *_foon_rules(dataset, pseudo), *_pseudo_rules(len(pseudo), pseudo_per_recipe), "",
        "## Counts", "", *_count_table(dataset), "",
        "## Vocabularies", "",
        f"- skills ({len(v.skills)}): {', '.join(v.skills)}",
        f"- action sets ({len(v.action_sets)}): " + ", ".join("+".join(a) for a in v.action_sets),
        f"- relations ({len(v.relations)}): {', '.join(v.relations)}",
        f"- fixed candidates ({len(v.fixed)}: kitchen objects, products, packages): {', '.join(v.fixed)}",
        f"- test ingredients never in training ({len(held)}): {', '.join(held)}", "",
    ]
    return "\n".join(lines)
