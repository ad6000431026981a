"""A shopping list as people write it, read into the ingredients of a request.

`hybridplan plan --ingredients-file FILE` reads one; each line is an ingredient (or several,
split by commas, as `-i` splits them). What only lays the list out is read past: blank
lines, comments ("# for Sunday"), headings ("Dairy:", "## Produce", a shop's aisle on its
own: "Bakery"), bullets and checkboxes ("- [x] milk", "☐ eggs"), and the counts lists
write beside a name ("2x eggs", "eggs x 2", read as "2 eggs"). What is left of a line is
given as `-i` gives it: the request reads its amount and notes (`hybridplan.request`,
"1/2 lb butter (softened)" is butter).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from domains.errors import InvalidInputError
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
STDIN = Path("-")

_BULLET = re.compile(r"^(?:[-*+•·▪◦‣~]|\d+[.)])\s+")
_CHECKBOX = re.compile(r"^(?:\[[ xX✓✔]?\]|[☐☑☒✓✔])\s*")
_COUNT_BEFORE = re.compile(r"^(\d+)\s*[x×]\s+", re.IGNORECASE)  # "2x eggs"
_COUNT_AFTER = re.compile(r"^(.*\S)\s+[x×]\s*(\d+)$", re.IGNORECASE)  # "eggs x 2"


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
    if not text or text.endswith(":") or " ".join(text.lower().split()) in AISLES:
        return None
    text = _COUNT_BEFORE.sub(r"\1 ", text)
    after = _COUNT_AFTER.match(text)
    return f"{after.group(2)} {after.group(1)}" if after else text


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
