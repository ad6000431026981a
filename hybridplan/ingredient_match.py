"""Ingredient names from recipe text matched to the catalogue, and the name a step line uses.

A cook writes "all-purpose flour", "yellow onion" or "kosher salt"; the kitchen knows
flour, onion and salt. A name is matched in this order:

1. the catalogue's own spelling, singular or plural ("tomatoes" -> tomato);
2. its head noun, once a part word ("breast", "cubes") is set aside: English puts the
   head of a noun phrase last, so a catalogue name that ends the phrase ("granulated
   sugar" -> sugar, "yellow onion" -> onion) is the thing, unless the text encoder finds
   a much nearer entry ("jalapeno pepper" -> jalapeno); and a cook drops a head everyone
   knows ("parmesan" for parmesan cheese, "vanilla" for vanilla extract), so a catalogue
   name that the phrase begins is a candidate too;
3. the nearest catalogue name in the text encoder's space (`NameResolver`), taken when
   it is close ("red pepper flakes" -> chili flakes at 0.81).

A name that matches nothing closely keeps its own cleaned name (singular, in the step
grammar's spelling) and is typed by its nearest entry's kind: "butterscotch candies" is
"butterscotch candy", a dairy-like thing nearest to butter. "salt and pepper" names two
ingredients when each part matches closely and the whole is no catalogue name.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from domains.cooking.catalogue import CATALOGUE
from domains.steps import MAX_NAME_CHARS
from hybridplan.ingredient_lines import IngredientLine, singular_name
from hybridplan.request import normal_name
from hybridplan.resolve import Match, NameResolver

# An encoder match at or above this is the same ingredient. At 0.80 "red pepper flakes" ->
# chili flakes (0.81) and "soya milk" -> soy milk (0.92) pass; "black beans" -> green beans
# (0.78) and "tomato puree" -> crushed tomatoes (0.73) do not.
CLOSE_SIMILARITY = 0.80
# A head-noun match needs only this much encoder agreement ("kosher salt" -> salt, 0.68) ...
HEAD_NOUN_SIMILARITY = 0.55
# ... and loses to an encoder match this much nearer ("jalapeno pepper" -> jalapeno).
HEAD_NOUN_MARGIN = 0.10
# Words that name a part or a piece of an ingredient, not another ingredient: "chicken
# breast" is chicken, "ice cubes" ice, "cod fillets" cod.
PART_WORDS = frozenset("breast thigh leg wing drumstick fillet filet steak chop cutlet loin "
                       "cube chunk floret piece strip slice wedge segment spear crown head "
                       "leaf sprig stalk clove".split())


@dataclass(frozen=True)
class IngredientMatch:
    """One ingredient of a line: its `catalogue` match (nearest entry and similarity),
    whether that match is `close`, the `step_name` step lines use (the catalogue name when
    close, else the cleaned name) and the `kind` of the nearest entry."""

    name: str
    catalogue: Match
    close: bool
    step_name: str
    kind: str


_FirstLine = tuple[IngredientMatch, IngredientLine]


class IngredientMatcher:
    """Matches ingredient names to the catalogue; encodes each distinct name once."""

    def __init__(self, resolver: NameResolver | None = None) -> None:
        self.resolver = resolver or NameResolver()
        self._catalogue = sorted(CATALOGUE)
        self._cache: dict[str, IngredientMatch] = {}

    def match_line(self, line: IngredientLine) -> tuple[IngredientMatch, ...]:
        """The ingredients `line` names: one, two for "salt and pepper", none when the line
        names nothing."""
        if not line.name:
            return ()
        parts = [p for p in re.split(r"\s+and\s+|\s*&\s*", line.name) if p]
        if len(parts) > 1 and normal_name(line.name) not in CATALOGUE:
            matches = tuple(self.match_name(p) for p in parts)
            if all(m.close for m in matches):
                return matches
        return (self.match_name(line.name),)

    def match_lines(self, lines: tuple[IngredientLine, ...]) -> tuple[IngredientMatch, ...]:
        """Every ingredient of `lines`, each step name once, in the order first named."""
        self.warm(line.name for line in lines)
        return tuple(match for match, _ in self._first_lines(lines).values())

    def notes(self, lines: tuple[IngredientLine, ...]) -> dict[str, str]:
        """Step name -> the note of the first line naming it ("diced"; "" for none)."""
        return {name: line.note or "" for name, (_, line) in self._first_lines(lines).items()}

    def _first_lines(self, lines: tuple[IngredientLine, ...]) -> dict[str, _FirstLine]:
        """Step name -> its match and the first line naming it, in the order first named."""
        found: dict[str, _FirstLine] = {}
        for line in lines:
            for match in self.match_line(line):
                found.setdefault(match.step_name, (match, line))
        return found

    def warm(self, names: Iterable[str]) -> None:
        """Encode `names` (and their "and" parts) in one batch: one phrase at a time costs
        a model call each, 2,000 names a batch a fraction of that."""
        phrases = {p for n in names if n for p in (n, *re.split(r"\s+and\s+|\s*&\s*", n)) if p}
        if phrases:
            self.resolver.similarities(sorted(phrases), self._catalogue[:1])

    def match_name(self, name: str) -> IngredientMatch:
        """The catalogue match of one ingredient name (already in the grammar's spelling)."""
        if name not in self._cache:
            self._cache[name] = self._match(name)
        return self._cache[name]

    def _match(self, name: str) -> IngredientMatch:
        known = normal_name(name)
        if known in CATALOGUE:
            return IngredientMatch(name, Match(known, 1.0), True, known, CATALOGUE[known].kind)
        singular = _without_part(singular_name(name))
        # The encoder reads the name as written: "red pepper flakes" is nearer chili flakes
        # than "red pepper flake" is.
        nearest = self.resolver.nearest(name, self._catalogue)
        heads = [c for c in self._catalogue if singular == c
                 or singular.endswith(" " + c) or c.startswith(singular + " ")]
        if heads:
            scores = self.resolver.similarities([name], heads)[0]
            best = int(scores.argmax())
            head = Match(heads[best], float(scores[best]))
            if (head.similarity >= HEAD_NOUN_SIMILARITY
                    and nearest.similarity - head.similarity < HEAD_NOUN_MARGIN):
                return IngredientMatch(name, head, True, head.name, CATALOGUE[head.name].kind)
        if nearest.similarity >= CLOSE_SIMILARITY:
            return IngredientMatch(name, nearest, True, nearest.name, CATALOGUE[nearest.name].kind)
        return IngredientMatch(name, nearest, False, _bounded(singular), CATALOGUE[nearest.name].kind)


def _without_part(name: str) -> str:
    """`name` without a trailing part word ("chicken breast" -> "chicken")."""
    head, _, last = name.rpartition(" ")
    return head if head and last in PART_WORDS else name


def _bounded(name: str) -> str:
    """`name` cut at a word boundary to the step grammar's longest name."""
    if len(name) <= MAX_NAME_CHARS:
        return name
    return name[:MAX_NAME_CHARS + 1].rsplit(" ", 1)[0]
