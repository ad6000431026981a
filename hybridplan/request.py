"""A request as people type it, checked and brought to the catalogue's spelling.

Its limits (beams, seconds) must be in range. Its names are refused when no spelling could
make them sense (control characters, blank, too long) and otherwise normalised: a name
dressed as on a shopping list is read for its ingredient ("2 cups flour, sifted" -> "flour",
`hybridplan.ingredient_lines`), then lower case, single spaces, and a simple plural or
singular where only that form is in the catalogue ("tomatoes" -> "tomato", "olive" ->
"olives"). Two names that normalise to one
ingredient are an error, as two identical names are: the request is ambiguous about how
much was meant, and guessing would hide a typo. A shopping list is what is at hand, so its
repeats ("tomatoes", "1 can diced tomatoes") are read once, with a notice (`merge_repeats`).
Torch-free, so the command line can check a request before loading any model.
"""

from __future__ import annotations

import math
import re
import unicodedata
from collections.abc import Collection, Sequence
from dataclasses import dataclass

from domains.cooking.catalogue import CATALOGUE
from domains.core import MAX_INGREDIENTS
from domains.errors import InvalidInputError
from hybridplan.ingredient_lines import describes_only, parse_ingredient_line, shopping_list_name

# Error messages echo at most this many characters of a name, so a pasted paragraph
# cannot flood the terminal.
MAX_ECHO = 80
# The catalogue's longest name is under 30 characters; a name past this is not a name.
MAX_NAME_LENGTH = 100
# More beams than this found no better plan on the suite and each costs a validation;
# --beams 1000 ran for minutes.
MAX_BEAMS = 16
LIMIT_NAMES = ("beams", "time_limit", "planner_seconds")  # as plan_and_verify calls them
_AND = re.compile(r"\s+and\s+|\s*[&+/]\s*", re.IGNORECASE)  # "salt and pepper", "salt/pepper"


def shown(name: object) -> str:
    """`name` quoted for an error message, cut to MAX_ECHO characters of it with an
    ellipsis; anything but text as its repr, cut alike."""
    if not isinstance(name, str):
        text = repr(name)
        return text if len(text) <= MAX_ECHO else text[:MAX_ECHO - 1] + "…"
    if len(name) <= MAX_ECHO:
        return repr(name)
    return repr(name[:MAX_ECHO - 1]) + "…"


def check_name(name: object, what: str) -> str:
    """`name` itself when it can be a name; InvalidInputError naming it otherwise.
    `what` says which input it is ("ingredient", "recipe name")."""
    if not isinstance(name, str):
        raise InvalidInputError(f"{what} {shown(name)} is not a string")
    control = next((c for c in name if unicodedata.category(c) == "Cc"), None)
    if control is not None:
        raise InvalidInputError(f"{what} {shown(name)} contains a control character "
                                f"({_control_name(control)}); give names on one line")
    if not name.strip():
        raise InvalidInputError(f"{what} {shown(name)} is blank")
    if len(name) > MAX_NAME_LENGTH:
        raise InvalidInputError(f"{what} {shown(name)} is {len(name)} characters long, "
                                f"at most {MAX_NAME_LENGTH}")
    return name


def _control_name(char: str) -> str:
    return {"\n": "a newline", "\r": "a carriage return", "\t": "a tab", "\0": "NUL"}.get(
        char, f"U+{ord(char):04X}")


def normal_name(name: str, known: Collection[str] = CATALOGUE) -> str:
    """Lower case, single spaces, and the singular or plural that `known` holds when it
    holds only that one."""
    text = " ".join(name.lower().split())
    if text in known:
        return text
    return next((form for form in _number_forms(text) if form in known), text)


def _number_forms(text: str) -> tuple[str, ...]:
    """The simple English singulars of `text`, then its plural ("berries" -> "berry",
    "tomatoes" -> "tomato", "eggs" -> "egg"; "olive" -> "olives")."""
    forms = []
    if text.endswith("ies"):
        forms.append(text[:-3] + "y")
    if text.endswith("es"):
        forms.append(text[:-2])
    if text.endswith("s") and not text.endswith("ss"):
        forms.append(text[:-1])
    forms.append(text + "s")
    return tuple(forms)


def split_names(names: Sequence[str]) -> tuple[list[str], list[str]]:
    """Each name split into the ingredients it lists, and a notice for each one split:
    `-i "bread, turkey, ham"` is three ingredients, not one, and "salt & pepper" two. A part
    after a comma that only describes the one before it stays with it ("flour, sifted" is one
    ingredient), as do commas in parentheses. A name "and" joins is split only where both
    halves are catalogue names and the whole is not ("half and half" stays whole)."""
    parts: list[str] = []
    notices: list[str] = []
    for name in names:
        pieces = _with_their_notes(_outer_commas(name)) if "," in name else [name]
        kept = [part for piece in pieces for part in _pair(piece)]
        if len(kept) > 1:
            notices.append(f"{shown(name)} read as {len(kept)} ingredients: {', '.join(map(repr, kept))}")
        parts.extend(kept)
    return parts, notices


def _outer_commas(name: str) -> list[str]:
    """`name` split at its commas outside parentheses: "corn (canned, or fresh)" is one
    aside. A parenthesis never closed says nothing of where asides end: every comma splits."""
    pieces, depth, start = [], 0, 0
    for i, char in enumerate(name):
        depth += (char in "([") - (char in ")]" and depth > 0)
        if char == "," and depth == 0:
            pieces.append(name[start:i])
            start = i + 1
    return [*pieces, name[start:]] if depth == 0 else name.split(",")


def _with_their_notes(pieces: Sequence[str]) -> list[str]:
    joined: list[str] = []
    for piece in (p.strip() for p in pieces):
        if joined and describes_only(piece):
            joined[-1] = f"{joined[-1]}, {piece}"
        elif piece:
            joined.append(piece)
    return joined


def _pair(piece: str) -> list[str]:
    """"salt and pepper" as its two ingredients; any other piece as itself."""
    halves = [h.strip() for h in _AND.split(piece, maxsplit=1)]
    if len(halves) != 2 or not all(halves) or _normal_ingredient(piece, CATALOGUE) in CATALOGUE:
        return [piece]
    known = all(_normal_ingredient(half, CATALOGUE) in CATALOGUE for half in halves)
    return halves if known else [piece]


def merge_repeats(names: Sequence[str], start: int = 0) -> tuple[list[str], list[str]]:
    """`names` without each one from index `start` on that is the same ingredient as an
    earlier one, and a notice for each: a shopping list that has "tomatoes" and "1 can diced
    tomatoes" has tomatoes, once. Names before `start` (given one by one) are left to
    `normal_request`, which refuses their repeats; a name that is no name at all is kept for
    it to refuse."""
    kept: list[str] = []
    notices: list[str] = []
    first: dict[str, str] = {}
    for index, name in enumerate(names):
        try:
            normal = _normal_ingredient(check_name(name, "ingredient"), CATALOGUE)
        except InvalidInputError:
            kept.append(name)
            continue
        if index >= start and normal in first:
            notices.append(f"{shown(name)} is {shown(normal)} again (as {shown(first[normal])}): read once")
            continue
        first.setdefault(normal, name)
        kept.append(name)
    return kept, notices


@dataclass(frozen=True)
class NormalRequest:
    recipe: str
    ingredients: tuple[str, ...]
    renamed: dict[str, str]  # a given name -> its normal form, where the two differ


def normal_request(recipe: object, ingredients: object, known: Collection[str] = CATALOGUE) -> NormalRequest:
    """The request with every name checked and normalised towards `known` (the catalogue,
    and a recipe file's own names where one is planned: its "raisin" stays "raisin"), with
    the same bounds as `learned.decode.check_request`, which checks what reaches the
    proposer directly; InvalidInputError naming the first bad name, or the two that became
    one ingredient."""
    recipe = check_name(recipe, "recipe name")
    if isinstance(ingredients, (str, bytes)) or not isinstance(ingredients, Sequence):
        raise InvalidInputError(f"ingredients must be a list of names, got {shown(ingredients)}")
    if not ingredients:
        raise InvalidInputError("ingredients: the list is empty")
    if len(ingredients) > MAX_INGREDIENTS:
        raise InvalidInputError(f"ingredients: {len(ingredients)} given, at most {MAX_INGREDIENTS}")
    first_spelling: dict[str, str] = {}
    renamed: dict[str, str] = {}
    for given in ingredients:
        name = _normal_ingredient(check_name(given, "ingredient"), known)
        if name in first_spelling:
            earlier = first_spelling[name]
            spellings = f" (as {shown(earlier)} and {shown(given)})" if earlier != given else ""
            raise InvalidInputError(f"ingredient {shown(name)} is given twice{spellings}")
        first_spelling[name] = given
        if name != given:
            renamed[given] = name
    return NormalRequest(" ".join(recipe.lower().split()), tuple(first_spelling), renamed)


def _normal_ingredient(given: str, known: Collection[str]) -> str:
    plain = " ".join(given.lower().split())
    if plain in known:
        return plain  # a known name is never read as a shopping-list line
    name = normal_name(shopping_list_name(given) or given, known)
    if name not in known and "," not in given:  # "salt, pepper" names two: neither is all it says
        # "shredded cheddar cheese" is cheddar cheese where only that is known: the words
        # the line reader sets aside describe it
        read = normal_name(parse_ingredient_line(given).name, known)
        return read if read in known else name
    return name


def check_limits(beams: object, time_limit: object, planner_seconds: object,
                 names: tuple[str, str, str] = LIMIT_NAMES) -> None:
    """InvalidInputError, naming the input by `names`, for beams outside 1..MAX_BEAMS, a
    time limit that is not a positive number of seconds or planner seconds below zero
    (NaN and infinity are refused: NaN compares false with every bound)."""
    if not isinstance(beams, int) or isinstance(beams, bool) or not 1 <= beams <= MAX_BEAMS:
        raise InvalidInputError(f"{names[0]} {beams!r}: give 1 to {MAX_BEAMS} candidate plans")
    for name, value, positive in ((names[1], time_limit, True), (names[2], planner_seconds, False)):
        seconds = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) \
            and (value > 0 or (value == 0 and not positive))
        if not seconds:
            wanted = "a positive number of seconds" if positive else "zero or more seconds"
            raise InvalidInputError(f"{name} {value!r}: give {wanted}")
