"""Step lines: the small text grammar in which a recipe's method is written for the robot.

A language model (or the rule-based converter) turns a recipe's instructions into step
lines; `domains.cooking.lift` turns step lines into FOON functional units. One line is one
action a cook would name:

    verb | object[, object ...] | relation | target [=> product]

    crack | egg | in | mixing bowl
    sprinkle | salt, pepper | in | mixing bowl
    whisk | egg, salt, pepper | in | mixing bowl => beaten egg
    cut | onion | on | cutting board
    heat | beaten egg | in | frying pan => omelette
    place | omelette | on | plate

`verb` is a cooking verb of `domains.motions` (its lexicon, a skill name or a wait such
as "chill"); `relation` is "in" or "on"; the names are ingredients, kitchen objects or
products an earlier line made. `=> product` names what the step makes when it makes a
new thing (a mixture, a dish); without it the objects keep their names.

The grammar is deliberately this small: a 135M-parameter model can be held to it field by
field (`learned.convert`), and a line maps onto one FOON unit.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from domains.core import RELATIONS
from domains.errors import InvalidInputError

FIELD_SEPARATOR = " | "
PRODUCT_MARK = " => "
OBJECT_SEPARATOR = ", "
# A name: lower-case words, digits, hyphens and apostrophes, single spaces between words.
_NAME = re.compile(r"^[a-z0-9][a-z0-9'\-]*(?: [a-z0-9'\-]+)*$")
MAX_NAME_CHARS = 60
MAX_OBJECTS = 12


@dataclass(frozen=True)
class StepLine:
    """One parsed step: `verb` the `objects` `relation` `target`, making `product` if set."""

    verb: str
    objects: tuple[str, ...]
    relation: str
    target: str
    product: str | None = None

    def __str__(self) -> str:
        text = FIELD_SEPARATOR.join((self.verb, OBJECT_SEPARATOR.join(self.objects),
                                     self.relation, self.target))
        return text + (PRODUCT_MARK + self.product if self.product else "")

    def names(self) -> tuple[str, ...]:
        """Every object name the line mentions, in order (the verb excluded)."""
        return self.objects + (self.target,) + ((self.product,) if self.product else ())


def normal_name(text: str) -> str:
    """A name as the grammar spells it: lower case, single spaces, no surrounding blanks."""
    return " ".join(text.lower().split())


def parse_step(text: str, line_number: int = 1) -> StepLine:
    """One step line; InvalidInputError naming the line and what is wrong with it."""
    where = f"step line {line_number} ({text.strip()[:80]!r})"
    body, _, product_text = text.partition(PRODUCT_MARK.strip())
    fields = [normal_name(f) for f in body.split(FIELD_SEPARATOR.strip())]
    if len(fields) != 4:
        raise InvalidInputError(f"{where}: expected 'verb | objects | relation | target', "
                                f"got {len(fields)} field(s)")
    verb, objects_text, relation, target = fields
    objects = tuple(normal_name(o) for o in objects_text.split(OBJECT_SEPARATOR.strip()))
    product = normal_name(product_text) or None
    if relation not in RELATIONS:
        raise InvalidInputError(f"{where}: relation must be one of {RELATIONS}, not {relation!r}")
    if not re.fullmatch(r"[a-z][a-z\- ]*", verb):
        raise InvalidInputError(f"{where}: the verb {verb!r} is not a word")
    if len(objects) > MAX_OBJECTS:
        raise InvalidInputError(f"{where}: more than {MAX_OBJECTS} objects")
    for name in objects + (target,) + ((product,) if product else ()):
        _check_name(name, where)
    if len(set(objects)) != len(objects):
        raise InvalidInputError(f"{where}: an object is named twice")
    return StepLine(verb, objects, relation, target, product)


def _check_name(name: str, where: str) -> None:
    if not name:
        raise InvalidInputError(f"{where}: an empty name")
    if len(name) > MAX_NAME_CHARS or not _NAME.match(name):
        raise InvalidInputError(f"{where}: {name!r} is not a name (lower-case words only)")


def parse_steps(text: str) -> tuple[StepLine, ...]:
    """Every step line of `text`; blank lines and lines starting with '#' are skipped.

    A leading list marker ("1.", "2)", "-", "*") is tolerated, since models write one.
    InvalidInputError names the first bad line; an input without any step line is one too.
    """
    steps: list[StepLine] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = re.sub(r"^\s*(?:\d+[.)]|[-*])\s*", "", raw).strip()
        if not line or line.startswith("#"):
            continue
        steps.append(parse_step(line, number))
    if not steps:
        raise InvalidInputError("no step lines: expected lines like 'verb | object | in | target'")
    return tuple(steps)


def format_steps(steps: tuple[StepLine, ...] | list[StepLine]) -> str:
    """Step lines as text, one a line, that `parse_steps` reads back unchanged."""
    return "".join(f"{step}\n" for step in steps)


@dataclass(frozen=True)
class WorkedExample:
    """A recipe whose step lines are known, shown to a converter as an example."""

    title: str
    ingredients: tuple[str, ...]
    steps: tuple[StepLine, ...]
    instructions: tuple[str, ...] = ()


@dataclass(frozen=True)
class ConversionTask:
    """What a converter is asked: write the step lines of one recipe given as text.

    `ingredients` are catalogue-matched names (the names step lines must use); `kitchen`
    the kitchen's objects; `verbs` the verbs allowed; `instructions` the recipe's steps as
    the cook wrote them; `examples` worked examples, most similar title first; `typed_as`,
    when given, the catalogue entry each ingredient is typed as, in the order of
    `ingredients` (the filter checks what a step does to an ingredient by that entry's
    affordances: a converter that knows it writes only moves the ingredient allows);
    `notes`, when given, what the ingredient list says of each ingredient beside its name
    ("diced", "softened", "" for nothing), in the order of `ingredients`: work the steps
    then take for done.
    """

    title: str
    ingredients: tuple[str, ...]
    instructions: tuple[str, ...]
    kitchen: tuple[str, ...]
    verbs: tuple[str, ...]
    examples: tuple[WorkedExample, ...] = ()
    typed_as: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def typing(self) -> dict[str, str]:
        """Each ingredient's catalogue entry, where `typed_as` gives one (it gives one for
        every ingredient or none)."""
        return dict(zip(self.ingredients, self.typed_as, strict=True)) if self.typed_as else {}

    def noted(self) -> dict[str, str]:
        """Each ingredient's note, where `notes` gives them (for every ingredient or none)."""
        return dict(zip(self.ingredients, self.notes, strict=True)) if self.notes else {}

    def allowed_names(self) -> tuple[str, ...]:
        """Names a step may use before it defines products: ingredients and kitchen objects."""
        return self.ingredients + tuple(k for k in self.kitchen if k not in self.ingredients)
