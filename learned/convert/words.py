"""Recipe text as words: sentences, clauses, tokens, and the small word facts the rule-based
converter (`learned.convert.rules`) reads them with.

Text is lower-cased, accents folded ("sauté" is "saute"), parentheses, numbers and units
dropped, and plural nouns read as their singular ("tomatoes" is "tomato"), so that a
recipe's words meet the catalogue's names.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Mapping

# A sentence ends at . ! or ? before a blank (so "1.5" stays whole) or at a line break.
_SENTENCE_END = re.compile(r"(?<=[.!?])\s+|\n+|(?<=[a-z])\.(?=[A-Z])")
_TOKEN = re.compile(r"[a-z]+(?:['\-][a-z]+)*|[,;:]")
_PARENTHESES = re.compile(r"\([^()]*\)|\[[^\[\]]*\]")

# Words that carry no name: articles, quantities, sizes, states a cook names in passing.
STOP_WORDS = frozenset("""
a an the of some your our my each any another more remaining rest half all both few
little bit lot lots about approximately cup cups tablespoon tablespoons tbsp tsp teaspoon
teaspoons ounce ounces oz pound pounds lb lbs gram grams g kg ml liter litre quart pint
inch inches cm minute minutes hour hours second seconds piece pieces large medium small
big fresh freshly extra additional reserved prepared cold hot warm room temperature
chopped diced sliced minced grated shredded melted softened cooled beaten cooked
finely roughly coarsely thinly evenly well just very whole remaining up out down together
""".split())

# Singulars a plain suffix rule gets wrong.
_IRREGULAR = {"leaves": "leaf", "loaves": "loaf", "halves": "half", "knives": "knife",
              "potatoes": "potato", "tomatoes": "tomato", "mangoes": "mango",
              "dishes": "dish", "glasses": "glass", "peaches": "peach", "radishes": "radish",
              "sandwiches": "sandwich", "boxes": "box", "bunches": "bunch",
              "pieces": "piece", "slices": "slice", "cheeses": "cheese", "olives": "olive",
              "chives": "chive", "cloves": "clove", "noodles": "noodle", "molasses": "molasses",
              "asparagus": "asparagus", "couscous": "couscous", "hummus": "hummus",
              "citrus": "citrus", "swiss": "swiss", "grits": "grits", "oats": "oats"}


def fold(text: str) -> str:
    """Lower case without accents or typographic quotes: "Sauté" -> "saute"."""
    text = text.replace("\u2019", "'").replace("\u2018", "'")
    decomposed = unicodedata.normalize("NFKD", text)
    return "".join(c for c in decomposed if not unicodedata.combining(c)).lower()


def singular(word: str) -> str:
    """A noun's singular by spelling: "berries" -> "berry", "onions" -> "onion"."""
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if len(word) <= 3 or word.endswith(("ss", "us", "is")):
        return word
    if word.endswith("ies"):
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "xes", "sses")):
        return word[:-2]
    if word.endswith("s"):
        return word[:-1]
    return word


def sentences(steps: tuple[str, ...]) -> list[str]:
    """Every sentence of the cook's steps, in order, parentheses removed."""
    found: list[str] = []
    for step in steps:
        text = _PARENTHESES.sub(" ", step)
        found.extend(s.strip() for s in _SENTENCE_END.split(text) if s.strip())
    return found


def tokens(text: str) -> list[str]:
    """The words (and , ; : marks) of `text`, folded; numbers and symbols dropped."""
    return _TOKEN.findall(fold(text))


def name_words(text: str) -> tuple[str, ...]:
    """The words of a name or noun phrase that can name a thing: singular, no stop words."""
    return tuple(singular(w) for w in tokens(text) if w not in STOP_WORDS and w.isalpha())


def followed(name: str, went_into: Mapping[str, str]) -> str:
    """What `name` is now: the product it went into, that product's product, to the end
    (a cycle, which no kitchen makes, ends the walk)."""
    seen = {name}
    while name in went_into and went_into[name] not in seen:
        name = went_into[name]
        seen.add(name)
    return name
