"""Learning a recipe from its text: convert, then keep only what the verifier accepts.

The paper's filter (section III-C), made sound. A converter (`learned.convert`) writes the
recipe's step lines; each output is

    parsed (the step-line grammar)  ->  lifted into FOON units (names, products, every
    ingredient used)  ->  compiled  ->  its own subgoal sequence validated against the
    world it implies  ->  sense-checked (nothing done twice, nothing used once it is gone)

and discarded at the first stage that objects, with that stage's reason; the converter is
then asked again (the next attempt samples), up to `LearnOptions.attempts`. Every attempt
is kept in the result. A recipe whose text calls for equipment the kitchen lacks is refused
before any conversion.
"""

from __future__ import annotations

import functools
import re
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from domains.cooking.catalogue import CATALOGUE, Ingredient
from domains.cooking.equipment import missing_equipment
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.lift import lift_recipe
from domains.cooking.pantry import Typing, catalogue_typing
from domains.cooking.recipes import load_recipes, motion_vocabulary, read_recipe
from domains.cooking.render import steps_of
from domains.errors import HybridPlanError
from domains.foon.format import write_subgraph
from domains.motions import LEXICON, WAITS
from domains.pddl.compile import compile_recipe
from domains.recipe import UNSEEN, Recipe
from domains.steps import ConversionTask, StepLine, WorkedExample, normal_name, parse_steps
from hybridplan.ingredient_match import IngredientMatch, IngredientMatcher
from hybridplan.intake import RecipeText, parse_recipe_text
from hybridplan.resolve import NameResolver
from learned.convert import Converter
from verify.sense import check_sense
from verify.symbolic import validate

ACCEPTED, REFUSED, FAILED = "accepted", "refused", "failed"


@functools.cache
def verbs() -> tuple[str, ...]:
    """The verbs a step line may use: the cooking lexicon, the waits, and the motion names
    the project's own recipes use ("halve", "scramble", "turn on": a converter that may not
    write them writes another verb of the same skill, "break" for a halving). Read from the
    recipes on first use, not when the module loads."""
    return tuple(sorted({*LEXICON, *WAITS, *motion_vocabulary()}))


@dataclass(frozen=True)
class LearnOptions:
    """How hard to try. `attempts` bounds the converter calls; `time_limit` (seconds) the
    whole recipe, checked between attempts; `examples` worked examples go in each prompt."""

    attempts: int = 5
    time_limit: float = 300.0
    examples: int = 2
    kitchen: Kitchen = DEFAULT_KITCHEN


@dataclass(frozen=True)
class Attempt:
    """One converter output and what the filter made of it (`reason` None: accepted)."""

    number: int
    output: str
    reason: str | None
    seconds: float

    def to_dict(self) -> dict:
        return {"attempt": self.number, "reason": self.reason, "seconds": round(self.seconds, 3),
                "output": self.output}


@dataclass(frozen=True)
class Learned:
    """The outcome for one recipe: `recipe` and `steps` are set when it was accepted."""

    title: str
    status: str
    reason: str | None
    backend: str
    attempts: tuple[Attempt, ...] = ()
    recipe: Recipe | None = None
    steps: tuple[StepLine, ...] = ()
    file: Path | None = field(default=None, compare=False)
    # ingredient outside the catalogue -> the entry it was typed as (its affordances)
    typed_as: dict[str, str] = field(default_factory=dict, compare=False)

    def summary(self) -> dict:
        """The result without the outputs themselves: for a plan report."""
        return {"backend": self.backend, "status": self.status, "reason": self.reason,
                "attempts": len(self.attempts)}

    def to_dict(self) -> dict:
        return {"title": self.title, "status": self.status, "reason": self.reason,
                "attempts": len(self.attempts), "file": str(self.file) if self.file else None,
                "tries": [a.to_dict() for a in self.attempts]}


def learn_recipe(text: RecipeText, converter: Converter, options: LearnOptions = LearnOptions(),
                 resolver: NameResolver | None = None) -> Learned:
    """Convert `text` with `converter` until an output passes the filter or the attempts
    or the time run out."""
    kitchen = options.kitchen
    lacking = missing_equipment(text.instructions, kitchen)
    if lacking:
        return Learned(text.title, REFUSED, f"the recipe needs a {' and a '.join(lacking)}, "
                       "which the kitchen does not have", converter.name)
    matcher = IngredientMatcher(resolver)
    matches = matcher.match_lines(text.ingredients)
    if not matches:
        return Learned(text.title, REFUSED, "no ingredient line names an ingredient", converter.name)
    task = conversion_task(text, matches, kitchen, matcher.resolver, options.examples,
                           matcher.notes(text.ingredients))
    typing = _typing(task.typing())
    deadline = time.perf_counter() + options.time_limit
    attempts: list[Attempt] = []
    judged: dict[str, int] = {}  # output -> the attempt that gave it first
    objection = "no attempt was made"  # the last judgement against an output
    for number in range(options.attempts):
        if attempts and time.perf_counter() > deadline:
            break
        start = time.perf_counter()
        try:
            output = converter.write_steps(task, number)
        except HybridPlanError as error:
            objection = f"the converter failed: {error}"
            attempts.append(Attempt(number, "", objection, time.perf_counter() - start))
            continue
        if output in judged:  # a deterministic converter: asking again gains nothing
            attempts.append(Attempt(number, output, f"the same output as attempt {judged[output]}",
                                    time.perf_counter() - start))
            break
        judged[output] = number
        recipe, steps, reason = judge(task, output, kitchen, typing)
        attempts.append(Attempt(number, output, reason, time.perf_counter() - start))
        if reason is None:
            typed = {n: e for n, e in task.typing().items() if n != e and n in recipe.ingredients}
            accepted = Learned(text.title, ACCEPTED, None, converter.name, tuple(attempts), recipe, steps,
                               typed_as=typed)
            return replace(accepted, recipe=with_header(accepted))
        objection = reason
    return Learned(text.title, FAILED, f"no output of {len(attempts)} passed the filter; "
                   f"the last: {objection}", converter.name, tuple(attempts))


def judge(task: ConversionTask, output: str, kitchen: Kitchen, typing: Typing = catalogue_typing
          ) -> tuple[Recipe | None, tuple[StepLine, ...], str | None]:
    """The filter: the lifted recipe and its steps, or the first stage's objection.
    Ingredients the output declares unused (a line `# unused: name, name`) may go unused."""
    try:
        steps = parse_steps(output)
        recipe = lift_recipe(task.title, task.ingredients, steps, kitchen, typing=typing,
                             unused=declared_unused(output))
        compiled = compile_recipe(recipe, kitchen, lambda name: typing(name).affordances)
    except HybridPlanError as error:
        return None, (), str(error)
    verdict = validate(compiled, recipe.subgoals)
    if not verdict.valid:
        return None, steps, f"its own steps do not validate: {verdict.reason}"
    allowed = {*task.ingredients, *kitchen.names()}
    # Without a gold sequence nothing counts as the recipe's own repeat: the converter's
    # steps are what is being judged, so a dish cooked twice is refused, not excused.
    sense = check_sense(compiled.world, recipe.subgoals, allowed)
    if not sense.ok:
        return None, steps, f"the sense check objects: {sense.findings[0].message}"
    return recipe, steps, None


_UNUSED = re.compile(r"^\s*#\s*unused\s*:\s*(.+)$", re.MULTILINE | re.IGNORECASE)


def declared_unused(output: str) -> tuple[str, ...]:
    """The ingredients an output says the recipe does not need (`# unused: a, b`)."""
    return tuple(normal_name(n) for line in _UNUSED.findall(output) for n in line.split(",") if n.strip())


def _typing(entries: dict[str, str]) -> Typing:
    """What each ingredient is: the catalogue's entry, else the entry the task types it as
    (`ConversionTask.typing`), renamed: the converter and the filter read one typing."""
    def typing(name: str) -> Ingredient:
        if name in CATALOGUE or name not in entries:
            return catalogue_typing(name)
        return replace(CATALOGUE[entries[name]], name=name)
    return typing


def conversion_task(text: RecipeText, matches: Sequence[IngredientMatch], kitchen: Kitchen,
                    resolver: NameResolver, examples: int, notes: Mapping[str, str] | None = None
                    ) -> ConversionTask:
    """What the converter is asked: the ingredient names step lines must use, the kitchen,
    the verbs, the known recipes with the most similar titles as worked examples, and what
    the ingredient list notes of each ingredient (`notes`: step name -> "diced")."""
    known = load_recipes()
    ranked = resolver.similarities([text.title], [r.name for r in known])[0].argsort(descending=True)
    shown = tuple(_example(known[int(i)]) for i in ranked[:examples])
    return ConversionTask(text.title, tuple(m.step_name for m in matches), text.instructions,
                          kitchen.names(), verbs(), shown, tuple(_typed_as(m) for m in matches),
                          tuple(notes.get(m.step_name, "") for m in matches) if notes else ())


def _typed_as(match: IngredientMatch) -> str:
    """The catalogue entry an ingredient is typed as: its own, else its nearest."""
    return match.step_name if match.step_name in CATALOGUE else match.catalogue.name


def _example(recipe: Recipe) -> WorkedExample:
    return WorkedExample(recipe.name, recipe.ingredients, steps_of(recipe))


LEARNED_TAG = "learned"
TYPED_TAG = "typed"  # a header line "# typed: NAME as ENTRY": the catalogue entry NAME is typed as


def with_header(learned: Learned, source: str = "") -> Recipe:
    """The accepted recipe with the project's recipe header, saying how it was learned."""
    if learned.recipe is None:
        raise ValueError(f"{learned.title!r} was not accepted: it has no recipe")
    note = f"by the {learned.backend} converter, attempt {len(learned.attempts)}"
    header = (f"# recipe: {learned.title}", f"# split: {UNSEEN}", f"# category: {LEARNED_TAG}",
              f"# {LEARNED_TAG}: {note}" + (f", from {source}" if source else ""),
              *(f"# {TYPED_TAG}: {name} as {entry}" for name, entry in learned.typed_as.items()))
    return replace(learned.recipe, subgraph=replace(learned.recipe.subgraph, comments=header))


def save_learned(learned: Learned, folder: Path, source: str = "") -> Path:
    """Write an accepted recipe as a FOON file that `plan --recipe-file` reads back."""
    path = folder / f"{_slug(learned.title)}.txt"
    write_subgraph(with_header(learned, source).subgraph, path)
    return path


def is_recipe_file(path: Path) -> bool:
    """Whether `path` is a FOON recipe file (a learned one, or one of the project's), not
    a recipe as text: its first line is the project's recipe header."""
    try:
        with path.open(encoding="utf-8", errors="replace") as handle:
            first = handle.readline()
    except OSError:
        return False
    return re.match(r"#\s*recipe\s*:", first) is not None


def read_learned(path: Path) -> Recipe:
    """A recipe file `save_learned` wrote (or any recipe file with the project's header)."""
    return read_recipe(path)


def learned_note(recipe: Recipe) -> str | None:
    """How `recipe` was learned, from its header; None for a recipe written by hand."""
    prefix = f"# {LEARNED_TAG}:"
    return next((c[len(prefix):].strip() for c in recipe.subgraph.comments if c.startswith(prefix)), None)


def learned_typing(recipe: Recipe) -> dict[str, str]:
    """The catalogue entries a learned recipe's header types its ingredients as, so that
    planning gives them the affordances the filter judged them by."""
    found = (re.match(rf"#\s*{TYPED_TAG}\s*:\s*(.+?)\s+as\s+(.+?)\s*$", c) for c in recipe.subgraph.comments)
    return {m.group(1): m.group(2) for m in found if m and m.group(2) in CATALOGUE}


def learn_text(text: str, converter: Converter | None = None, kitchen: Kitchen = DEFAULT_KITCHEN,
               options: LearnOptions | None = None) -> Learned:
    """Learn one recipe given as a string (plain text or JSON, as `hybridplan.intake`
    reads), with the default converter unless `converter` says otherwise."""
    if converter is None:
        from learned.convert.backends import DEFAULT_BACKEND, make_converter

        converter = make_converter(DEFAULT_BACKEND)
    return learn_recipe(parse_recipe_text(text), converter, options or LearnOptions(kitchen=kitchen))


def _slug(title: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", title.lower()).strip("_")[:80] or "recipe"


def learn_each(texts: Sequence[RecipeText], converter: Converter, options: LearnOptions,
               folder: Path | None = None, resolver: NameResolver | None = None) -> Iterator[Learned]:
    """`learn_recipe` for each text in turn, with one resolver for all (the titles and
    names it encodes are encoded once), saving the accepted ones in `folder` when given."""
    resolver = resolver or NameResolver()
    for text in texts:
        learned = learn_recipe(text, converter, options, resolver)
        if folder is not None and learned.recipe is not None:
            learned = replace(learned, file=save_learned(learned, folder, text.source))
        yield learned
