"""Ingredient lines as cooks write them, read into a name, a quantity, a unit and a note.

"2 cups all-purpose flour, sifted" is 2 cup of all-purpose flour, sifted. The reading is a
short chain of English facts about such lines, applied in order:

- a line starts with its amount: a number ("2", "1.5", "1 1/2", "½", "1½", "two", "a"), or
  a range ("3-4", "3 to 4", whose lower bound is kept), then an optional unit;
- a unit is a measure (cup, tablespoon, gram, ounce: `pint` knows their spellings, and only
  its kitchen measures are taken, since it also reads "pinch" as a pico-inch) or a count
  word (clove, can, slice, pinch); a size may stand between the number and a count word
  ("1 (14 ounce) can", "1 14-ounce can");
- what describes rather than names the ingredient goes to the note: parentheses, the text
  after the first comma, a size ("large", "lg."), a fat share ("2% milk"), leading
  preparation words ("finely chopped", "canned") unless the phrase is itself a catalogue
  product ("ground beef", "crushed tomatoes"), and trailing qualifiers ("to taste", "for
  garnish", "optional", "divided");
- after a comma, an amount alone ("eggs, dozen", "cheddar, 8oz bag") is how much of the
  thing before it (`describes_only`);
- "juice of 1 lemon" and "zest from 1 lime" are the lemon's juice and the lime's zest;
- "A or B N" shares its head noun (cherry or grape tomatoes) and stays whole; otherwise
  an alternative after "or" is a note ("brioche bread or croissants").

The parser is deliberately rule-based and offline: `ingredient-parser-nlp` needs NLTK
data that it downloads at run time (see REFERENCE.md).
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from domains.cooking.catalogue import CATALOGUE


@dataclass(frozen=True)
class IngredientLine:
    """One ingredient line: the `text` as written and what it says.

    `name` is in the step-line grammar's spelling (lower-case ASCII words; empty when the
    line names nothing); `quantity` is how many `unit`s (a count when `unit` is None);
    `note` is the rest (preparation, size, alternatives), or None.
    """

    text: str
    name: str
    quantity: float | None
    unit: str | None
    note: str | None


# pint's names for the measures a kitchen uses; any other pint unit (a pico-inch, a tesla,
# a "bag" of cement) is not what an ingredient line means.
KITCHEN_MEASURES = frozenset({
    "cup", "tablespoon", "teaspoon", "fluid_ounce", "ounce", "pound", "gram", "kilogram",
    "milligram", "milliliter", "liter", "centiliter", "deciliter", "quart", "pint", "gallon",
    "inch", "centimeter", "millimeter",
})
# Abbreviations pint misreads or lacks, case-sensitive where cooks make them so
# ("T" is a tablespoon, "t" a teaspoon).
UNIT_ALIASES = {
    "T": "tablespoon", "Tbsp": "tablespoon", "Tbs": "tablespoon", "tbs": "tablespoon",
    "tbl": "tablespoon", "tblsp": "tablespoon", "tbsps": "tablespoon", "Tbsps": "tablespoon",
    "t": "teaspoon", "tsps": "teaspoon", "c": "cup", "C": "cup", "fl": "fluid_ounce",
}
# Count words: how many of a thing, not how much of it. Singular: plural forms are found.
COUNT_UNITS = frozenset(
    "clove can slice pinch dash stick head bunch piece sprig stalk rib handful drop package "
    "packet envelope jar bag bottle box carton container tub sheet fillet ear leaf strip cube item "
    "scoop knob splash sachet loaf wedge serving pod block bar link cob square dozen".split())
# Containers a size can precede: "1 (14 ounce) can", "2 12-ounce bottles".
SIZED_UNITS = frozenset("can jar package packet bag bottle box carton container tub envelope "
                        "block bar stick piece".split())
# Counted parts that cooks also write after the name: "2 garlic cloves".
TRAILING_UNITS = frozenset({"clove", "sprig", "stalk", "rib"})
SIZE_WORDS = frozenset("large medium small big extra-large jumbo heaping heaped level "
                       "generous scant whole thick thin lg lrg med sm".split())  # "3 lg. onions"
# Words that say how the ingredient is prepared or what state it is in, not what it is.
PREPARATION_WORDS = frozenset(
    "chopped minced diced sliced grated shredded crushed ground melted softened beaten peeled "
    "cubed julienned halved quartered trimmed rinsed drained cooked toasted roasted mashed "
    "sifted packed divided finely coarsely roughly thinly thickly freshly lightly firmly "
    "fresh dried shaved crumbled cracked squeezed zested juiced pitted seeded cored deveined "
    "boiled uncooked cold warm hot chilled frozen thawed room-temperature very well loosely "
    "about approximately steamed pureed raw boneless skinless undrained unpeeled canned "
    "jarred bottled salted unsalted".split())
# Words that say which form or grade of a thing is meant, read as notes only after a comma
# ("sugar, granulated", "salt, kosher"): before a name they may name a product of their own
# ("granulated garlic" is no bulb).
FORM_WORDS = frozenset("granulated powdered kosher coarse fine organic ripe plain regular".split())
TRAILING_QUALIFIERS = re.compile(
    r"\s*\b(to taste|for (?:garnish|garnishing|serving|dusting|topping|decoration|frying|"
    r"greasing|brushing|drizzling|the \w+|\w+ing)\b.*|as needed|if needed|optional|divided|"
    r"plus (?:more|extra)\b.*|or more\b.*|or to taste|at room temperature|room temperature|"
    r"or as needed)\s*$")
WORD_NUMBERS = {"a": 1, "an": 1, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6,
                "seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12,
                "dozen": 12, "couple": 2, "few": 3}
UNICODE_FRACTIONS = {"½": "1/2", "⅓": "1/3", "⅔": "2/3", "¼": "1/4", "¾": "3/4", "⅕": "1/5",
                     "⅖": "2/5", "⅗": "3/5", "⅘": "4/5", "⅙": "1/6", "⅚": "5/6", "⅛": "1/8",
                     "⅜": "3/8", "⅝": "5/8", "⅞": "7/8"}
IRREGULAR_SINGULARS = {"leaves": "leaf", "halves": "half", "loaves": "loaf", "knives": "knife"}

# One number: "1 1/2", "1/2", "1.5", "2".
_NUMBER = r"(?:\d+\s+\d+/\d+|\d+/\d+|\d+(?:\.\d+)?|\.\d+)"
_AMOUNT = re.compile(rf"^(?P<low>{_NUMBER})(?:\s*(?:-|to|or)\s*(?P<high>{_NUMBER}))?(?![\d/])")
_SIZE = re.compile(rf"^(?P<size>{_NUMBER}\s*-?\s*(?P<measure>[A-Za-z.]+))-?\s+")
_PARENTHESES = re.compile(r"\(([^()]*)\)|\[([^\[\]]*)\]")
_JUICE_OF = re.compile(r"^(?P<part>juice|zest|zest and juice|juice and zest)\s+(?:of|from)\s+(?P<rest>.+)$",
                       re.IGNORECASE)
_FAT_SHARE = re.compile(r"\d+(?:\.\d+)?\s*%")  # "2% milk", "35% cream"
_LABEL = re.compile(r"^(?P<label>[A-Za-z][A-Za-z ]{0,30}):\s*(?P<rest>.+)$")
MAX_LINE_CHARS = 500  # a line past this is a paragraph pasted into the list: read its start


def parse_ingredient_line(text: str) -> IngredientLine:
    """The name, quantity, unit and note of one ingredient line (never raises)."""
    notes: list[str] = []
    body = _plain(text[:MAX_LINE_CHARS])
    label = _LABEL.match(body)
    if label and not _AMOUNT.match(body):
        notes.append(label.group("label").strip().lower())
        body = label.group("rest")
    body, inside = _take_parentheses(body)
    juice = _JUICE_OF.match(body)
    part = None
    if juice:
        part, body = juice.group("part").lower(), juice.group("rest")
    quantity, unit, body, size = _amount_and_unit(body)
    if size:
        notes.insert(0, size)
    head, _, after_comma = body.partition(",")
    while after_comma and all(_describes([w, "noun"], []) for w in head.split()):
        # "boneless, skinless chicken thighs": the comma parts adjectives, not the note.
        more, _, after_comma = after_comma.partition(",")
        head = f"{head} {more.strip()}"
    name, name_notes = _name_and_notes(head)
    if unit is None and name:
        name, unit = _trailing_unit(name)
    if part:
        name = f"{name} {part}".strip()
    notes += name_notes + [n for n in inside if n] + [after_comma.strip(" ,;")]
    note = ", ".join(n for n in (" ".join(n.split()) for n in notes) if n) or None
    return IngredientLine(text, _grammar_name(name), quantity, unit, note)


def describes_only(text: str) -> bool:
    """Whether `text` only says how an ingredient is prepared, sized or served ("sifted",
    "finely chopped", "to taste"), naming none: what follows a comma in "flour, sifted"."""
    bare, asides = _take_parentheses(text)
    if asides and not bare.strip(" ,;"):
        return True  # "potatoes, (russet or yukon gold)": an aside alone
    words = _grammar_name(_FAT_SHARE.sub(" ", text)).split()  # "whole or 2%": a fat, no name
    if not words:
        return False
    if TRAILING_QUALIFIERS.fullmatch(" ".join(words)):
        return True
    if words[0] in ("and", "or") or " ".join(words) in CATALOGUE:
        return False
    if _only_an_amount(text):
        return True  # "eggs, dozen", "cheddar, 8oz bag": how much of the thing before it
    return all(w in ("and", "or") or w in PREPARATION_WORDS or w in SIZE_WORDS or w in FORM_WORDS
               for w in words)


def is_unit(word: str) -> bool:
    """Whether `word` names a kitchen measure or a count word ("kg", "cups", "head")."""
    return _unit_of(word.strip(".")) is not None


def starts_with_amount(text: str) -> bool:
    return _quantity(_plain(text))[0] is not None


def _only_an_amount(text: str) -> bool:
    """Whether `text` is an amount with nothing it is of: "2 lbs", "8oz bag", "dozen", "x2"."""
    words = _plain(text).lower().split()
    if len(words) == 1 and (words[0] in WORD_NUMBERS and words[0] not in ("a", "an")
                            or re.fullmatch(r"[x×]\d+", words[0])):
        return True
    line = parse_ingredient_line(text)
    return line.quantity is not None and (not line.name or bool(_count_unit(line.name)))


@lru_cache(maxsize=4096)  # every request's every name comes here, and names repeat
def shopping_list_name(text: str) -> str | None:
    """The ingredient an amount, a note or an aside dresses up ("2 cups flour, sifted",
    "1/2 lb butter (softened)", "salt to taste"): its name, or None where `text` has none of
    them (a plain name is left to the caller's normalising) or names nothing."""
    after_comma = _take_parentheses(text)[0].partition(",")[2]  # asides say nothing of names
    if after_comma and not all(describes_only(p) for p in after_comma.split(",") if p.strip()):
        return None  # "salt, pepper" is two names, not salt noted "pepper"
    line = parse_ingredient_line(text)
    aside = re.search(r"[(\[,%]", text) or TRAILING_QUALIFIERS.search(text.lower())  # "milk 2%"
    dressed = line.quantity is not None or aside
    return line.name if dressed and line.name else None


def _plain(text: str) -> str:
    """The line with fractions as ASCII, one kind of dash, and no bullets, prices or stars."""
    for char, ascii_fraction in UNICODE_FRACTIONS.items():
        # "1½" is one and a half: the space keeps the mixed number readable.
        text = re.sub(rf"(\d){char}", rf"\1 {ascii_fraction}", text).replace(char, ascii_fraction)
    text = text.replace("⁄", "/").replace("–", "-").replace("—", "-").replace("‑", "-")
    text = text.replace("(s)", "s").replace("”", '"').replace("“", '"').replace("’", "'")
    text = re.sub(r"\(\s*\$[\d.]+\s*\)|\$[\d.]+", " ", text)  # a price is not an ingredient
    text = re.sub(rf"(?<![\w(])({_FAT_SHARE.pattern})(?![\w)])", r"(\1)", text)  # "2% milk": no amount
    text = re.sub(r"^[\s\-*•·~▢☐]+", "", text).replace("*", " ")
    text = re.sub(r"^(?:about|approximately|approx\.?|around|roughly)\s+", "", text, flags=re.I)
    text = re.sub(r"(\d)([a-zA-Z]{1,5}\b)", r"\1 \2", text)  # "100g" is 100 g
    text = re.sub(r"([a-zA-Z.])/(\d)", r"\1 / \2", text)  # "100 g/3 oz": two measures
    text = text.replace("&", " and ").replace(";", ",")
    return " ".join(text.split())


def _take_parentheses(text: str) -> tuple[str, list[str]]:
    """`text` without its (innermost first) parenthesised parts, and those parts."""
    parts: list[str] = []
    while True:
        found = _PARENTHESES.search(text)
        if not found:
            break
        parts.append((found.group(1) or found.group(2) or "").strip())
        text = text[:found.start()] + " " + text[found.end():]
    text = text.replace("(", " ").replace(")", " ")
    return " ".join(text.split()), parts[::-1] if len(parts) > 1 else parts


def _amount_and_unit(text: str) -> tuple[float | None, str | None, str, str | None]:
    """The leading quantity and unit of `text`, the rest, and a container's size if given."""
    quantity, text = _quantity(text)
    if quantity is None:
        return None, None, text, None
    size = None
    sized = _SIZE.match(text)
    if sized and _unit_of(sized.group("measure").strip(".")) in KITCHEN_MEASURES:
        after = text[sized.end():]
        word = after.split(" ", 1)[0] if after else ""
        if _count_unit(word) in SIZED_UNITS:
            size, text = sized.group("size"), after
    words = text.split(" ")
    sizes = [w for w in words[:2] if w.lower().rstrip(".") in SIZE_WORDS]
    if sizes and len(words) > len(sizes) and _unit(" ".join(words[len(sizes):]))[0]:
        # "2 large heads of broccoli": the size describes the unit's things.
        size = ", ".join(filter(None, (size, " ".join(sizes))))
        text = " ".join(words[len(sizes):])
    unit, text = _unit(text)
    # A second measure of the same amount ("4 oz 1 stick butter", "100 g/3 1/2 oz butter",
    # "2 cups plus 3 tbsp", "1 stick + 6 tablespoons").
    extra = re.match(rf"^(?:plus\s+|\+\s*|/\s*)?{_NUMBER}\s*", text)
    if extra and unit:
        second_unit, rest = _unit(text[extra.end():])
        if second_unit:
            size = ", ".join(filter(None, (size, text[:len(text) - len(rest)].strip())))
            text = rest
    container = text.split(" ", 1)
    if unit in KITCHEN_MEASURES and len(container) == 2 and _count_unit(container[0]) in SIZED_UNITS:
        # "420 g can black beans" is one can of 420 g.
        size = ", ".join(filter(None, (f"{_number_text(quantity)} {unit}", size)))
        quantity, unit, text = 1.0, _count_unit(container[0]), container[1]
    return quantity, unit, re.sub(r"^of\s+", "", text), size


def _number_text(value: float) -> str:
    return str(int(value)) if value == int(value) else str(value)


def _quantity(text: str) -> tuple[float | None, str]:
    text = re.sub(r"^(?:lots of|plenty of|a little|a few|a bit of|some)\s+", "", text, flags=re.I)
    amount = _AMOUNT.match(text)
    if amount:
        return float(_number(amount.group("low"))), text[amount.end():].lstrip(" -")
    half = re.match(r"^(half|a half|a quarter|quarter)\s+(?:of\s+)?(?:an?\s+)?(?=\S)", text, re.I)
    if half and not text.lower().startswith("half and half"):
        return (0.5 if "half" in half.group(1).lower() else 0.25), text[half.end():]
    first, _, rest = text.partition(" ")
    number = WORD_NUMBERS.get(first.lower())
    if number is not None and rest:
        rest = re.sub(r"^(?:half|of)\s+", "", rest) if first.lower() in ("a", "an") else rest
        if first.lower() in ("a", "an") and rest.split(" ", 1)[0].lower() in WORD_NUMBERS:
            return _quantity(rest)  # "a couple of", "a dozen"
        rest = re.sub(r"^of\s+", "", rest)
        return float(number), rest
    return None, text


def _number(text: str) -> Fraction:
    whole, _, fraction = text.strip().partition(" ")
    if fraction:
        return Fraction(whole) + Fraction(fraction)
    return Fraction(whole)


def _unit(text: str) -> tuple[str | None, str]:
    """The unit that starts `text` ("fl oz" and "fluid ounces" are one) and the rest."""
    words = text.split(" ")
    if len(words) >= 2 and words[0].lower().strip(".") in ("fl", "fluid"):
        unit = _unit_of(words[1].strip("."))
        if unit == "ounce":
            return "fluid ounce", " ".join(words[2:])
    if not words or not words[0]:
        return None, text
    unit = _unit_of(words[0].strip(".,"))
    if unit is None:
        return None, text
    return unit.replace("_", " "), " ".join(words[1:]).lstrip(". ")


def _unit_of(word: str) -> str | None:
    """The unit `word` names (a count word or a kitchen measure), else None."""
    if not word or not word[0].isalpha():
        return None
    if word in UNIT_ALIASES:
        return UNIT_ALIASES[word]
    return _count_unit(word) or _measure(word) or _measure(word.lower())


def _count_unit(word: str) -> str | None:
    word = word.lower().strip(".,")
    for form in (word, *_singulars(word)):
        if form in COUNT_UNITS:
            return form
    return None


@lru_cache(maxsize=4096)
def _measure(word: str) -> str | None:
    if len(word) < 2 and word not in ("g", "l", "L"):
        return None
    try:
        found = str(_registry().parse_units(word))
    except Exception:  # pint raises several kinds for a word it does not know
        return None
    return found if found in KITCHEN_MEASURES else None


@lru_cache(maxsize=1)
def _registry():
    import pint

    return pint.UnitRegistry()


def _name_and_notes(text: str) -> tuple[str, list[str]]:
    """The name in `text` (before any comma) and the words that describe it."""
    notes: list[str] = []
    text = text.strip(" .;:-")
    qualifier = TRAILING_QUALIFIERS.search(text.lower())
    if qualifier:
        notes.append(text[qualifier.start():].strip())
        text = text[:qualifier.start()]
    parts = []
    pieces = re.split(r"\s+and\s+", text)
    if any(all(_describes([w, "noun"], []) for w in piece.split()) for piece in pieces):
        pieces = [text]  # "cooked and pureed pumpkin": "and" joins descriptions of one thing
    for part in pieces:
        name, described = _bare_noun(part)
        parts.append(name)
        notes[:0] = described
    name = " and ".join(p for p in parts if p)
    alternative = re.search(r"\s+or\s+", name)
    if alternative:
        before, after = name[:alternative.start()], name[alternative.end():]
        # "cherry or grape tomatoes" shares its noun; "brioche bread or croissants" does not.
        if len(before.split()) >= 2 or len(after.split()) == 1:
            name = before
            notes.append("or " + after)
    return name, notes


def _bare_noun(text: str) -> tuple[str, list[str]]:
    """A noun phrase without its leading descriptions ("finely chopped fresh parsley") and
    trailing participles ("garlic minced"), and those words."""
    words = text.split()
    leading: list[str] = []
    while words and _describes(words, leading):
        leading.append(words.pop(0))
    trailing: list[str] = []
    while len(words) > 1 and _plain_word(words[-1]) in PREPARATION_WORDS and words[-1].endswith("ed"):
        trailing.insert(0, words.pop())
    return " ".join(words), [" ".join(w) for w in (leading, trailing) if w]


def _plain_word(word: str) -> str:
    return _grammar_name(word.strip(",."))


def _describes(words: list[str], leading: list[str]) -> bool:
    """Whether words[0] describes the ingredient rather than names it."""
    word = _plain_word(words[0])
    if len(words) == 1:
        return False  # the last word is the noun
    if " ".join(words).lower() in CATALOGUE or singular_name(" ".join(words).lower()) in CATALOGUE:
        return False  # "ground beef", "crushed tomatoes": the product's own name
    if word in ("and", "or", "of") and leading:
        return True  # "fresh or dried", "finely and freshly"
    return (word in PREPARATION_WORDS or word in SIZE_WORDS or word.endswith("ly") and len(word) > 4
            or word.endswith("less") and len(word) > 6)  # "boneless", "skinless"


def _trailing_unit(name: str) -> tuple[str, str | None]:
    """'garlic cloves' is garlic counted in cloves."""
    words = name.split()
    if len(words) >= 2:
        unit = _count_unit(words[-1])
        if unit in TRAILING_UNITS:
            return " ".join(words[:-1]), unit
    return name, None


def _grammar_name(text: str) -> str:
    """`text` in the step-line grammar's spelling: lower-case ASCII words ("jalapeño" ->
    "jalapeno"), digits, hyphens and apostrophes inside words."""
    ascii_text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode()
    words = re.sub(r"[^a-z0-9'\- ]", " ", ascii_text.lower()).split()
    return " ".join(w for w in (w.strip("'-") for w in words) if w)


def _singulars(word: str) -> tuple[str, ...]:
    """The simple English singulars of one word, likeliest first."""
    if word in IRREGULAR_SINGULARS:
        return (IRREGULAR_SINGULARS[word],)
    forms = []
    if word.endswith("ies") and len(word) > 4:
        forms.append(word[:-3] + "y")
    if word.endswith(("oes", "ches", "shes", "xes", "sses", "zes")):
        forms.append(word[:-2])
    if word.endswith("s") and not word.endswith(("ss", "us", "is")) and len(word) > 2:
        forms.append(word[:-1])
    return tuple(forms)


def singular_name(name: str) -> str:
    """`name` with its last word singular ("cherry tomatoes" -> "cherry tomato")."""
    head, _, last = name.rpartition(" ")
    forms = _singulars(last)
    if not forms:
        return name
    return f"{head} {forms[0]}".strip()
