"""Recipe files in, `RecipeText` records out: the intake of a recipe given as text.

`read_recipe_texts(path, url=None)` reads any of the forms a user has a recipe in:

- plain text: a title line, an ingredients section under a heading such as
  "Ingredients", then the steps, numbered ("1.", "2)", "Step 3:") or as paragraphs under a
  heading such as "Method", "Instructions" or "Directions";
- schema.org Recipe JSON or JSON-LD: one object, a list, or an `@graph`, with
  `recipeIngredient` and `recipeInstructions` (a string, strings, HowToStep or
  HowToSection);
- the row format of `../shared/recipes-web/recipes.jsonl` (`title`, `ingredients`,
  `instructions_list`): one row saved as a `.json` file, or a `.jsonl` file of many;
- a saved HTML page, through `recipe_scrapers.scrape_html` (offline: the page's URL must
  be given, since the scraper picks its site rules by it).

The form is chosen by the file's extension (.txt, .json, .jsonl, .html), or by its first
characters when the extension says nothing. Every bad input is one `InvalidInputError`
naming the file and what is missing; files are bounded in size and in recipes.
"""

from __future__ import annotations

import html
import json
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlparse

from domains.errors import InvalidInputError
from hybridplan.ingredient_lines import IngredientLine, parse_ingredient_line

# A saved recipe page is rarely over 2 MB; 8 MB leaves room and still reads in a moment.
MAX_FILE_BYTES = 8 * 1024 * 1024
# recipes.jsonl holds 684; a file of more is a data set, not a user's recipes.
MAX_RECIPES = 1000
# The web recipes have at most 32 steps and 293 ingredient lines (one lists a menu);
# past these a "recipe" is something else pasted in.
MAX_INGREDIENTS = 400
MAX_STEPS = 200
MAX_STEP_CHARS = 5000

_INGREDIENTS_HEADING = re.compile(
    r"^(?:ingredients?|what you(?:'ll| will)? need|you(?:'ll| will) need|shopping list)"
    r"(?:\s+\(.*\)|\s+for\s+.*)?$")
_STEPS_HEADING = re.compile(
    r"^(?:method|instructions?|directions?|steps?|preparation|how to make(?: it)?|"
    r"to make|procedure)(?:\s+\(.*\))?$")
# "1." "2)" "Step 3:" start a step; "1.5 cups" does not.
_NUMBERED = re.compile(r"^\s*(?:step\s*)?\d{1,3}\s*[.):](?!\d)\s*|^\s*step\s+\d{1,3}\s*[-–:]?\s*", re.I)
_BULLET = re.compile(r"^\s*(?:[-*•·▢☐]|\d{1,3}[.)])\s+")


@dataclass(frozen=True)
class RecipeText:
    """A recipe as text: its `title`, `ingredients` (parsed lines), `instructions` (one
    step a string, as written), `source` (the file, with ":N" for a line of a .jsonl) and
    `url` (the page it came from, when known)."""

    title: str
    ingredients: tuple[IngredientLine, ...]
    instructions: tuple[str, ...]
    source: str
    url: str | None = None


def read_recipe_texts(path: Path | str, url: str | None = None) -> list[RecipeText]:
    """Every recipe in the file at `path`; `url` is the page's address (needed for HTML)."""
    path = Path(path)
    text = _read_text(path)
    form = _form(path, text)
    if form == "html":
        return [_from_html(text, path, url)]
    if form == "jsonl":
        return list(_from_jsonl(text, path))
    if form == "json":
        return _from_json(_load_json(text, str(path)), str(path), url)
    return [_from_plain_text(text, str(path), url)]


def parse_recipe_text(text: str, source: str = "<text>") -> RecipeText:
    """One recipe given as a string: plain text, schema.org Recipe JSON or a recipes.jsonl
    row (an HTML page needs its file and URL: `read_recipe_texts`)."""
    if not text.strip():
        raise InvalidInputError(f"{source}: empty, no recipe in it")
    if len(text.encode("utf-8")) > MAX_FILE_BYTES:
        raise InvalidInputError(f"{source}: more than the {MAX_FILE_BYTES} bytes a recipe may have")
    form = _form(Path(source), text)
    if form == "html":
        raise InvalidInputError(f"{source}: an HTML page: save it and give its file and URL")
    recipes = ([_from_plain_text(text, source, None)] if form == "text" else
               list(_from_jsonl(text, Path(source))) if form == "jsonl" else
               _from_json(_load_json(text, source), source, None))
    if len(recipes) != 1:
        raise InvalidInputError(f"{source}: holds {len(recipes)} recipes; give one")
    return recipes[0]


# ----------------------------------------------------------------------------- files


def _read_text(path: Path) -> str:
    text = read_text_file(path, MAX_FILE_BYTES, "a recipe file")
    if not text.strip():
        raise InvalidInputError(f"{path}: empty file, no recipe in it")
    return text


def read_text_file(path: Path, max_bytes: int, what: str) -> str:
    """The UTF-8 text of the file at `path`; InvalidInputError naming it where it is
    missing, no file, over `max_bytes` (`what` names what such a file is), not UTF-8 or
    unreadable."""
    if not path.exists():
        raise InvalidInputError(f"{path}: no such file")
    if not path.is_file():
        raise InvalidInputError(f"{path}: not a file")
    size = path.stat().st_size
    if size > max_bytes:
        raise InvalidInputError(f"{path}: {size} bytes, more than the {max_bytes} {what} may have")
    try:
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as error:
        raise InvalidInputError(f"{path}: not UTF-8 text (byte {error.start})") from None
    except OSError as error:
        raise InvalidInputError(f"{path}: cannot be read ({error.strerror})") from None


def _form(path: Path, text: str) -> str:
    """'html', 'jsonl', 'json' or 'text', by extension, else by the first characters."""
    suffix = path.suffix.lower()
    if suffix in (".html", ".htm", ".xhtml"):
        return "html"
    if suffix in (".jsonl", ".ndjson"):
        return "jsonl"
    if suffix in (".json", ".jsonld"):
        return "json"
    start = text.lstrip()[:200].lower()
    if start.startswith(("<!doctype html", "<html", "<?xml")) or "<head" in start:
        return "html"
    if start.startswith(("{", "[")):
        return "jsonl" if _looks_like_jsonl(text) else "json"
    return "text"


def _looks_like_jsonl(text: str) -> bool:
    lines = [line for line in text.splitlines() if line.strip()]
    return len(lines) > 1 and all(line.lstrip().startswith("{") for line in lines[:3])


def _load_json(text: str, where: str) -> object:
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise InvalidInputError(f"{where}: unreadable JSON ({error.msg} at line {error.lineno}, "
                                f"column {error.colno})") from None
    except RecursionError:
        raise InvalidInputError(f"{where}: unreadable JSON (nested too deeply)") from None


# ----------------------------------------------------------------------------- records


def _recipe(title: object, ingredients: object, steps: object, source: str,
            url: str | None) -> RecipeText:
    """A checked RecipeText: a title, at least one ingredient and one step, within bounds."""
    if not isinstance(title, str) or not _clean(title):
        raise InvalidInputError(f"{source}: no title")
    lines = _strings(ingredients, source, "ingredients")
    parsed = tuple(parse_ingredient_line(line) for line in _ingredient_texts(lines))
    if not parsed:
        raise InvalidInputError(f"{source}: no ingredients")
    if len(parsed) > MAX_INGREDIENTS:
        raise InvalidInputError(f"{source}: {len(parsed)} ingredient lines, more than {MAX_INGREDIENTS}")
    instructions = tuple(s for s in (_clean(s) for s in _strings(steps, source, "steps")) if s)
    if not instructions:
        raise InvalidInputError(f"{source}: no steps")
    if len(instructions) > MAX_STEPS:
        raise InvalidInputError(f"{source}: {len(instructions)} steps, more than {MAX_STEPS}")
    long = next((i for i, s in enumerate(instructions, 1) if len(s) > MAX_STEP_CHARS), None)
    if long:
        raise InvalidInputError(f"{source}: step {long} has more than {MAX_STEP_CHARS} characters")
    return RecipeText(_clean(title), parsed, instructions, source, url)


def _strings(value: object, source: str, what: str) -> list[str]:
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InvalidInputError(f"{source}: {what} must be a list of strings")
    return value


def _ingredient_texts(lines: list[str]) -> Iterator[str]:
    """The lines that name an ingredient: blank ones and sub-headings ("For the sauce:")
    are not ingredients."""
    for line in lines:
        text = _clean(line)
        if text and not text.endswith(":") and any(c.isalpha() for c in text):
            yield text


def _clean(text: str) -> str:
    """`text` without HTML tags and entities, on one line with single spaces."""
    text = html.unescape(re.sub(r"<[^>]{0,500}>", " ", text))
    return " ".join(text.split())


# ----------------------------------------------------------------------------- JSON


def _from_json(data: object, source: str, url: str | None) -> list[RecipeText]:
    """A recipes.jsonl row, or every schema.org Recipe in `data`."""
    if isinstance(data, dict) and "instructions_list" in data:
        return [_from_row(data, source, url)]
    found = list(_schema_recipes(data, depth=0))
    if not found:
        raise InvalidInputError(f"{source}: no recipe (expected a schema.org Recipe, or an object "
                                f"with title, ingredients and instructions_list)")
    if len(found) > MAX_RECIPES:
        raise InvalidInputError(f"{source}: {len(found)} recipes, more than {MAX_RECIPES}")
    where = [source] if len(found) == 1 else [f"{source}#{i}" for i in range(1, len(found) + 1)]
    return [_from_schema(node, w, url) for node, w in zip(found, where, strict=True)]


def _from_row(row: dict, source: str, url: str | None) -> RecipeText:
    missing = [key for key in ("title", "ingredients", "instructions_list") if key not in row]
    if missing:
        raise InvalidInputError(f"{source}: a recipe row lacks {', '.join(missing)}")
    page = url or row.get("canonical_url")
    return _recipe(row["title"], row["ingredients"], row["instructions_list"], source,
                   page if isinstance(page, str) else None)


def _from_jsonl(text: str, path: Path) -> Iterator[RecipeText]:
    lines = [(n, line) for n, line in enumerate(text.splitlines(), 1) if line.strip()]
    if len(lines) > MAX_RECIPES:
        raise InvalidInputError(f"{path}: {len(lines)} recipes, more than {MAX_RECIPES} in one file")
    for number, line in lines:
        where = f"{path}:{number}"
        row = _load_json(line, where)
        if not isinstance(row, dict):
            raise InvalidInputError(f"{where}: a line must be one JSON object")
        if "instructions_list" in row:
            yield _from_row(row, where, None)
        else:
            yield from _from_json(row, where, None)


def _is_recipe(node: dict) -> bool:
    kind = node.get("@type")
    kinds = kind if isinstance(kind, list) else [kind]
    return any(isinstance(k, str) and k.rsplit("/", 1)[-1] == "Recipe" for k in kinds)


def _schema_recipes(data: object, depth: int) -> Iterator[dict]:
    """The schema.org Recipe objects in `data`: itself, in a list, in `@graph`, or nested
    (a WebPage's mainEntity)."""
    if depth > 8:
        return
    if isinstance(data, list):
        for item in data:
            yield from _schema_recipes(item, depth + 1)
    elif isinstance(data, dict):
        if _is_recipe(data):
            yield data
            return
        for key in ("@graph", "mainEntity", "mainEntityOfPage", "itemListElement", "item"):
            if key in data:
                yield from _schema_recipes(data[key], depth + 1)


def _from_schema(node: dict, source: str, url: str | None) -> RecipeText:
    ingredients = node.get("recipeIngredient", node.get("ingredients"))
    steps = list(_instruction_texts(node.get("recipeInstructions"), 0))
    page = url or node.get("url")
    return _recipe(node.get("name"), ingredients, steps, source,
                   page if isinstance(page, str) else None)


def _instruction_texts(value: object, depth: int) -> Iterator[str]:
    """The steps of recipeInstructions: a string (one step a line), strings, HowToStep
    ({"text"}), HowToSection or ItemList ({"itemListElement": [...]}), nested."""
    if depth > 6 or value is None:
        return
    if isinstance(value, str):
        yield from (line for line in re.split(r"\n+|<br\s*/?>|</p>", value) if _clean(line))
    elif isinstance(value, list):
        for item in value:
            yield from _instruction_texts(item, depth + 1)
    elif isinstance(value, dict):
        if "itemListElement" in value:
            yield from _instruction_texts(value["itemListElement"], depth + 1)
        else:
            text = value.get("text") or value.get("name")
            if isinstance(text, str):
                yield text


# ----------------------------------------------------------------------------- HTML


def _from_html(page: str, path: Path, url: str | None) -> RecipeText:
    where = str(path)
    if url is None:
        raise InvalidInputError(f"{where}: a saved HTML page needs its URL (the address it was "
                                f"saved from), which chooses the scraper's site rules")
    parts = urlparse(url)
    if parts.scheme not in ("http", "https") or not parts.netloc:
        raise InvalidInputError(f"{where}: {url!r} is not an http(s) URL")
    from recipe_scrapers import scrape_html

    try:
        scraper = scrape_html(page, org_url=url, supported_only=False)
        title, ingredients, steps = scraper.title(), scraper.ingredients(), scraper.instructions_list()
    except Exception as error:  # the scraper's site rules raise many kinds on a foreign page
        reason = " ".join(str(error).split())[:160] or type(error).__name__
        raise InvalidInputError(f"{where}: no recipe found in the page ({reason})") from None
    return _recipe(title, ingredients, steps, where, url)


# ----------------------------------------------------------------------------- plain text


def _from_plain_text(text: str, source: str, url: str | None) -> RecipeText:
    """Title: the first line. Ingredients: the lines after an "Ingredients" heading. Steps:
    the lines after a "Method" heading, or from the first numbered line on."""
    lines = [line.rstrip() for line in text.splitlines()]
    title_at = next(i for i, line in enumerate(lines) if line.strip())
    title = re.sub(r"^(?:#+\s*|title:\s*)", "", lines[title_at].strip(), flags=re.I)
    if _INGREDIENTS_HEADING.match(_heading(title)):
        raise InvalidInputError(f"{source}: no title (the first line should name the dish)")
    body = lines[title_at + 1:]
    start = next((i for i, line in enumerate(body) if _INGREDIENTS_HEADING.match(_heading(line))), None)
    if start is None:
        raise InvalidInputError(f"{source}: no ingredients (expected a heading such as "
                                f"'Ingredients' above the ingredient lines)")
    rest = body[start + 1:]
    steps_at = next((i for i, line in enumerate(rest) if _STEPS_HEADING.match(_heading(line))), None)
    if steps_at is not None:
        ingredient_lines, step_lines = rest[:steps_at], rest[steps_at + 1:]
    else:
        numbered = next((i for i, line in enumerate(rest) if _NUMBERED.match(line)), None)
        if numbered is None:
            raise InvalidInputError(f"{source}: no steps (expected a heading such as 'Method' or "
                                    f"'Instructions', or numbered steps after the ingredients)")
        ingredient_lines, step_lines = rest[:numbered], rest[numbered:]
    ingredients = [_BULLET.sub("", line) for line in ingredient_lines if line.strip()]
    return _recipe(title, ingredients, _steps(step_lines), source, url)


def _heading(line: str) -> str:
    """A line as a heading would read: no markdown marks, no colon, lower case."""
    return re.sub(r"^[#=*\s]+|[#=*:\s]+$", "", line).lower()


def _steps(lines: list[str]) -> list[str]:
    """Numbered steps (a line without a number continues the step before it), or else
    paragraphs separated by blank lines."""
    if any(_NUMBERED.match(line) for line in lines):
        steps: list[str] = []
        for line in lines:
            numbered = _NUMBERED.match(line)
            if numbered:
                steps.append(line[numbered.end():])
            elif line.strip() and steps:
                steps[-1] += " " + line.strip()
        return steps
    paragraphs, current = [], []
    for line in lines + [""]:
        if line.strip():
            current.append(_BULLET.sub("", line).strip())
        elif current:
            paragraphs.append(" ".join(current))
            current = []
    return paragraphs
