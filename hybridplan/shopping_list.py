"""A shopping list as people write it, read into the ingredients of a request.

`hybridplan plan --ingredients-file FILE` reads one; each line is an ingredient (or several,
split by commas, as `-i` splits them). What only lays the list out is read past: blank
lines, comments ("# for Sunday"), headings ("Dairy:", "## Produce", a shop's aisle on its
own: "Bakery"), the list's own title ("GROCERIES (week 51)"), bullets and checkboxes
("- [x] milk", "☐ eggs"), and the counts lists write beside a name ("2x eggs", "eggs x 2",
read as "2 eggs"). An amount written after the name goes before it ("garlic - 1 head",
"flour 2 kg"). What is left of a line is given as `-i` gives it: the request reads its
amount and notes (`hybridplan.request`, "1/2 lb butter (softened)" is butter).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.ingredient_lines import describes_only, is_unit, starts_with_amount
from hybridplan.intake import read_text_file

MAX_LIST_BYTES = 100_000  # some thousand lines, past any list of at most 500 ingredients
# A shop's aisles, which lists use as headings without a colon ("Produce", "DAIRY"): read
# as an ingredient, "dairy" would find a stand-in by its likeness to milk. Words that are
# also an ingredient ("fish", "fruit") are left out: they stay what the list says.
AISLES = frozenset({
    "produce", "fruit and vegetables", "fruits and vegetables", "fruit and veg", "dairy",
    "dairy and eggs", "bakery", "bread and bakery", "meat and fish", "meat and seafood", "deli",
    "frozen", "frozen foods", "pantry", "dry goods", "canned goods", "baking", "baking aisle",
    "herbs and spices", "condiments", "snacks", "beverages", "drinks", "household", "misc",
    "miscellaneous"})
# What a list calls itself at its top ("GROCERIES (week 51)", "Shopping list"), never an ingredient.
LIST_TITLES = frozenset({"groceries", "grocery list", "grocery", "shopping list", "shopping", "to buy",
                         "list", "my list", "shopping list for the week", "groceries for the week"})
STDIN = Path("-")

_BULLET = re.compile(r"^(?:[-*+•·▪◦‣~]|\d+[.)])\s+")
_CHECKBOX = re.compile(r"^(?:\[[ xX✓✔]?\]|[☐☑☒✓✔])\s*")
_COUNT_BEFORE = re.compile(r"^(\d+)\s*[x×]\s+", re.IGNORECASE)  # "2x eggs"
_COUNT_AFTER = re.compile(r"^(.*\S)\s+[x×]\s*(\d+)$", re.IGNORECASE)  # "eggs x 2"
# An amount written after the name, as lists do: "flour 2 kg", "eggs: 12", "flour 5lb bag"
# (after a dash, "garlic - 1 head", it is a note: `_noted_after_dashes`).
_AMOUNT_AFTER = re.compile(r"^(?P<name>.*[A-Za-z)])(?:\s*:|\s)\s*"
                           r"(?P<amount>\d+(?:[./]\d+)?(?:\s*(?P<unit>[A-Za-z]+)\.?"
                           r"(?:\s+(?P<package>[A-Za-z]+))?)?)$")
_ASIDE = re.compile(r"\([^()]*\)")
# A dash with spaces about it parts a name from what a list notes of it: "butter - unsalted".
_DASH = re.compile(r"\s+[-–—]+\s+")
# Labels of what a list says besides its items: "Notes: get the good butter", "TOTAL: $23.50".
ASIDE_LABELS = frozenset({"note", "notes", "total", "subtotal", "budget", "store", "shop", "date",
                          "week", "price", "cost", "remember", "reminder", "tip"})


def read_shopping_list(path: Path) -> list[str]:
    """The ingredients the list at `path` ("-": standard input) gives, in order;
    InvalidInputError naming the file where it cannot be read or gives none."""
    items = [item for item in map(list_item, _read(path).splitlines()) if item]
    if not items:
        raise InvalidInputError(f"{_shown(path)}: no ingredient in it (only blank lines, headings "
                                f"or comments)")
    return items


def list_item(line: str) -> str | None:
    """What `line` of a shopping list gives, or None where it only lays the list out."""
    text = line.strip()
    if not text or text.startswith("#"):
        return None
    text = _CHECKBOX.sub("", _BULLET.sub("", text)).strip()
    heading = " ".join(_ASIDE.sub(" ", text).lower().split())
    if not re.search(r"[^\W\d_]", text) or text.endswith(":") or heading in AISLES or heading in LIST_TITLES:
        return None  # no letter at all: a rule under a title ("=====") or a lone number
    if heading.split(":", 1)[0].strip() in ASIDE_LABELS and ":" in heading:
        return None
    text = _noted_after_dashes(_COUNT_BEFORE.sub(r"\1 ", text))
    after = _COUNT_AFTER.match(text)
    if after:
        return f"{after.group(2)} {after.group(1)}"
    return _amount_first(text)


def _noted_after_dashes(text: str) -> str:
    """"Butter - unsalted, 1 lb" as "Butter, unsalted, 1 lb", where all a dash sets off
    only describes the name or says how much of it; `text` itself otherwise."""
    name, *notes = _DASH.split(text)
    if notes and all(describes_only(note) for part in notes for note in part.split(",") if note.strip()):
        return ", ".join([name, *notes])
    return text


def _amount_first(text: str) -> str:
    """`text` with an amount written after its name put before it, where the amount is a
    count or a unit the ingredient-line reader knows ("flour 2 kg" is "2 kg flour")."""
    found = _AMOUNT_AFTER.match(text)
    if not found or starts_with_amount(found.group("name")):
        return text
    unit, package = found.group("unit"), found.group("package")
    if unit is not None and not is_unit(unit) or package is not None and not is_unit(package):
        return text  # "vitamin 12 b" is no amount
    return f"{found.group('amount')} {found.group('name').rstrip(' -:')}"


def _read(path: Path) -> str:
    if path != STDIN:
        return read_text_file(path, MAX_LIST_BYTES, "a shopping list")
    data = sys.stdin.buffer.read(MAX_LIST_BYTES + 1)
    if len(data) > MAX_LIST_BYTES:
        raise InvalidInputError(f"standard input: more than the {MAX_LIST_BYTES} bytes a shopping list "
                                "may have")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise InvalidInputError(f"standard input: not UTF-8 text (byte {error.start})") from None


def _shown(path: Path) -> str:
    return "standard input" if path == STDIN else str(path)
