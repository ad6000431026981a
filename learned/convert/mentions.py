"""What one of the cook's instructions talks about: its verbs and the names it mentions.

The local backend holds the step lines it writes under an instruction to these
(`constrained`), so that the model chooses the structure (which thing moves where, what
is made and its name, how many lines) among what the sentence names, not among every
name of the recipe. The reading is the rule-based converter's: clauses and their verbs
(`clauses`), noun phrases matched to ingredients and kitchen objects (`names`).

Besides the verbs it says, an instruction allows the moves its work needs unsaid, by
kitchen facts: mixing or adding a thing moves it first (poured, sprinkled, cracked or
placed, as `names.add_verb` reads the thing), cutting places it on the board, heating
sets the pan on the stove and switches the stove on. Its kitchen objects are those it
names and the default vessel of each kind of work it does (a frying pan to fry, a bowl to
mix) where it names none, with the appliance that heats that vessel.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from domains.motions import read_motion
from domains.steps import ConversionTask
from learned.convert.clauses import Clause, split_sentence
from learned.convert.kitchen_words import HEATED_IN_OVEN, HEATED_ON_STOVE, category
from learned.convert.names import PRODUCT_WORDS, add_verb, best_name, kitchen_object
from learned.convert.rules import DEFAULT_VESSEL, HEAT_DEFAULT
from learned.convert.words import name_words, sentences

# Words that end one noun phrase of a clause and start the next.
_PHRASE_ENDS = frozenset({",", "and", "or", ";", ":", "into", "in", "to", "onto", "on", "over",
                          "with", "from", "off", "using", "until", "through", "inside", "under"})
_PRONOUNS = frozenset({"it", "them", "this", "these", "everything", "mixture", "all"})
# Used when an instruction names no verb the task allows ("Enjoy!").
GENERIC_VERBS = ("place", "pour", "stir", "serve")


@dataclass(frozen=True)
class Mentions:
    """`verbs`: the task's verbs the instruction says or its work needs; `own`: those it
    says; `foods`: ingredients it names; `kitchen`: kitchen objects it names or needs;
    `refers_back`: it names something made or moved before ("it", "the batter");
    `product_words`: the words it calls a product by ("dough", "sauce")."""

    verbs: tuple[str, ...]
    own: tuple[str, ...]
    foods: tuple[str, ...]
    kitchen: tuple[str, ...]
    refers_back: bool
    product_words: tuple[str, ...]


def skills_of(verb: str) -> tuple[str, ...]:
    reading = read_motion(verb)
    return reading.skills if reading is not None else ()


def as_allowed(verb: str, allowed: Iterable[str]) -> str | None:
    """`verb` as the task allows it: itself, else the first allowed verb of its skills."""
    allowed = list(allowed)
    if verb in allowed:
        return verb
    reading = read_motion(verb)
    if reading is None:
        return None
    return next((a for a in allowed if (r := read_motion(a)) is not None
                 and (r.skills, r.wait) == (reading.skills, reading.wait)), None)


def _phrases(words: tuple[str, ...]) -> list[list[str]]:
    found: list[list[str]] = [[]]
    for word in words:
        if word in _PHRASE_ENDS:
            found.append([])
        else:
            found[-1].append(word)
    return [p for p in found if p]


def read_instruction(text: str, task: ConversionTask) -> Mentions:
    """The verbs, ingredients and kitchen objects of one instruction (see the module)."""
    allowed, kitchen = list(task.verbs), list(task.kitchen)
    clauses = [c for s in sentences((text,)) for c in split_sentence(s)]
    foods: list[str] = []
    places: list[str] = []
    refers_back = False
    product_words: list[str] = []
    for clause in clauses:
        for phrase in _phrases(clause.words):
            content = list(name_words(" ".join(phrase)))
            found = best_name(content, task.ingredients, set(foods)) if content else None
            place = kitchen_object(phrase, kitchen)
            if place is not None and (found is None or found[1] < 100):
                places.append(place[0])
            elif found is not None:
                foods.append(found[0])
            if set(phrase) & _PRONOUNS or set(content) & PRODUCT_WORDS:
                refers_back = True
        product_words += [w for w in name_words(" ".join(clause.words + clause.tail))
                          if w in PRODUCT_WORDS]
    own = [v for c in clauses if (v := as_allowed(c.verb, allowed))]
    needed = _needed_verbs(clauses, foods, allowed)
    verbs = list(dict.fromkeys(own + needed)) or [v for v in GENERIC_VERBS if v in allowed]
    return Mentions(tuple(verbs), tuple(dict.fromkeys(own)), tuple(dict.fromkeys(foods)),
                    tuple(dict.fromkeys(places + _needed_kitchen(clauses, places, kitchen))),
                    refers_back, tuple(dict.fromkeys(product_words)))


def _needed_verbs(clauses: list[Clause], foods: list[str], allowed: list[str]) -> list[str]:
    """The moves the clauses' work needs unsaid (see the module's docstring)."""
    found: list[str] = []
    for clause in clauses:
        skills = skills_of(clause.verb)
        if "mix" in skills or clause.verb in ("add", "combine") or "heat" in skills:
            found += [add_verb(f, False, False) for f in foods]
        if "cut" in skills or "heat" in skills:
            found.append("place")
        if "heat" in skills or clause.verb in ("preheat", "turn on"):
            found += [v for v in allowed if skills_of(v) == ("switch",)]
    return [v for v in dict.fromkeys(found) if v in allowed]


def _needed_kitchen(clauses: list[Clause], named: list[str], kitchen: list[str]) -> list[str]:
    """The default vessel of each kind of work the clauses do where they name none of its
    kind, and the appliance that heats a heated vessel."""
    found: list[str] = []
    for clause in clauses:
        skills = skills_of(clause.verb)
        kind = ("cut" if "cut" in skills else "mix" if "mix" in skills else
                HEAT_DEFAULT.get(clause.verb, "fry") if "heat" in skills else
                "serve" if clause.verb == "serve" else None)
        if kind is None:
            continue
        defaults = [k for k in DEFAULT_VESSEL.get(kind, ()) if k in kitchen]
        if defaults and not {category(k) for k in named} & {category(d) for d in defaults}:
            found.append(defaults[0])
    heated = {category(k) for k in [*named, *found]}
    if heated & HEATED_ON_STOVE and "stove" in kitchen:
        found.append("stove")
    if heated & HEATED_IN_OVEN and "oven" in kitchen:
        found.append("oven")
    return found


# Kitchen objects every recipe may want: a bowl to mix in, a board to cut on, a plate.
BASIC_KITCHEN = ("mixing bowl", "cutting board", "plate")


def focus(task: ConversionTask) -> ConversionTask:
    """`task` held to what its text needs: the verbs its instructions say or need (and the
    ways each ingredient is added), the kitchen objects they name or need and the basic
    ones, and the worked example with the fewest lines of those most like it."""
    read = [read_instruction(text, task) for text in task.instructions]
    verbs = [v for m in read for v in m.verbs] + [add_verb(i, False, False) for i in task.ingredients]
    needed = {k for m in read for k in m.kitchen} | set(BASIC_KITCHEN)
    examples = sorted(task.examples, key=lambda e: len(e.steps))[:1]
    return replace(task, verbs=tuple(v for v in dict.fromkeys(verbs) if v in task.verbs) or task.verbs,
                   kitchen=tuple(k for k in task.kitchen if k in needed) or task.kitchen,
                   examples=tuple(examples))
