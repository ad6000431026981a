"""The rule-based converter on real web recipes and on three of the project's own.

Web recipes: `../shared/recipes-web/recipes.jsonl` (read at run time, never copied). The
first 342 rows in file order are the development half (the rules were looked at against
them), the last 342 the held-out half (never looked at while the rules were written).
Each row becomes a ConversionTask through a crude ingredient cleaner of this script's
own (quantities, units, sizes and notes dropped; the longest catalogue name inside the
line, else the line's last three words), standing in for the real intake
(`hybridplan/intake.py`) until the lead switches this script to it.

Figures a half: the share of recipes whose output parses, the share whose lines use every
ingredient, the share of ingredients the text names (not added by the fallback), names
outside the task's ingredients, kitchen and defined products (must be 0), lines a recipe,
seconds a recipe (median), and the share `domains.cooking.equipment` refuses.

Own recipes: three short descriptions written for this script, converted and compared with
the recipe's derived gold subgoals, each line read as subgoals (a mix or heat line that
makes a product stands for the product; "add" read by its object as the lifter would):
the share of gold subgoals matched in order (longest common subsequence), exactly and with
any two product names taken as equal.

Run: PYTHONPATH=$PWD python tests/benchmarks/bench_convert_rules.py [--show N] [--half dev|held]
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import sys
import time
from pathlib import Path

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.equipment import missing_equipment
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.core import Subgoal
from domains.errors import HybridPlanError
from domains.motions import read_motion
from domains.steps import ConversionTask, StepLine, parse_steps
from learned.convert.rules import DEFAULT_VERBS, RulesConverter
from learned.convert.words import STOP_WORDS, fold, singular

RECIPES = Path(__file__).resolve().parents[3] / "shared" / "recipes-web" / "recipes.jsonl"
HALF = 342
_UNITS = frozenset("""clove cloves can cans package packages jar jars bag bags box stick sticks
bunch bunches head heads sprig sprigs handful handfuls pinch dash stalk stalks container
slice slices quart quarts pint pints lb lbs g kg ml l c t tbs tbsp tsp inch envelope
sheet sheets block""".split())
_NOTES = re.compile(r",| - |;| for | to serve| such as | if | at room|\bdivided\b")

OWN_DESCRIPTIONS = {
    "omelette": (
        ("egg", "salt", "pepper", "ham", "bell pepper", "vegetable oil", "cheddar cheese"),
        ("Crack the eggs into a mixing bowl, season with salt and pepper and whisk.",
         "Dice the ham and the bell pepper and stir them into the eggs.",
         "Heat the oil in a frying pan, pour in the egg mixture and cook until set.",
         "Grate the cheddar cheese and sprinkle it over the omelette.",
         "Slide onto a plate and serve.")),
    "pancakes": (
        ("flour", "sugar", "baking powder", "salt", "egg", "milk", "blueberry", "butter",
         "maple syrup"),
        ("In a mixing bowl combine the flour, sugar, baking powder and salt.",
         "Add the egg and milk, then fold in the blueberries to make a batter.",
         "Melt the butter in a frying pan and pour in the batter; fry until golden.",
         "Pour the maple syrup into a small bowl.", "Serve the pancakes on a plate.")),
    "tomato soup": (
        ("olive oil", "onion", "garlic", "crushed tomatoes", "vegetable broth", "salt",
         "pepper", "cream", "basil"),
        ("Heat the olive oil in a pot.", "Chop the onion and garlic, add them to the pot and "
         "cook until soft.", "Add the crushed tomatoes and the broth, season with salt and "
         "pepper, stir and simmer for 20 minutes.", "Stir in the cream.",
         "Chop the basil and stir it into the soup.", "Ladle into bowls.")),
}


def clean_ingredient(line: str) -> list[str]:
    """Crude names of one ingredient line: notes and quantities dropped, the longest
    catalogue name inside it, else its last three words."""
    text = fold(re.sub(r"\([^)]*\)", " ", line))
    if ":" in text:
        text = text.split(":", 1)[1]
    text = _NOTES.split(text)[0].split(" or ")[0]
    names: list[str] = []
    for part in text.split(" and "):
        words = [singular(w) for w in re.findall(r"[a-z][a-z'\-]*", part)
                 if w not in STOP_WORDS and w not in _UNITS]
        if not words:
            continue
        names.append(_catalogue_name(words) or " ".join(words[-3:]))
    return names


def _catalogue_name(words: list[str]) -> str | None:
    joined = f" {' '.join(words)} "
    found = [n for n in CATALOGUE if f" {n} " in joined or f" {n}s " in joined]
    return max(found, key=len) if found else None


def web_task(row: dict) -> ConversionTask:
    names = [n for line in row["ingredients"] for n in clean_ingredient(line)]
    return ConversionTask(row["title"], tuple(dict.fromkeys(names)),
                          tuple(row["instructions_list"]), DEFAULT_KITCHEN.names(),
                          DEFAULT_VERBS)


def outside(task: ConversionTask, steps: tuple[StepLine, ...]) -> list[str]:
    """Names a line uses before any line defines them, outside the task's allowed set."""
    allowed = set(task.allowed_names())
    bad: list[str] = []
    for step in steps:
        bad.extend(n for n in step.objects + (step.target,) if n not in allowed)
        if step.product:
            allowed.add(step.product)
    return bad


def measure(rows: list[dict], show: int) -> dict[str, float]:
    converter = RulesConverter()
    parsed = every = refused = unwritable = 0
    named = total = 0
    bad: list[str] = []
    lines: list[int] = []
    seconds: list[float] = []
    for index, row in enumerate(rows):
        task = web_task(row)
        start = time.perf_counter()
        try:
            text = converter.write_steps(task, 0)
        except HybridPlanError as error:
            print(f"  refused to convert {row['title']!r}: {error}")
            seconds.append(time.perf_counter() - start)
            unwritable += 1
            continue
        seconds.append(time.perf_counter() - start)
        refused += bool(missing_equipment(task.instructions, DEFAULT_KITCHEN))
        try:
            steps = parse_steps(text)
        except HybridPlanError:
            continue
        parsed += 1
        used = {n for s in steps for n in s.objects}
        every += set(task.ingredients) <= used
        added = {line.split(":", 1)[0][2:] for line in text.splitlines()
                 if line.startswith("# ") and "not named in the steps" in line}
        named += len(set(task.ingredients) - added)
        total += len(task.ingredients)
        bad.extend(outside(task, steps))
        lines.append(len(steps))
        if index < show:
            print(f"## {row['title']}  {list(task.ingredients)}\n{text}")
    n = len(rows)
    return {"recipes": n, "parses": parsed / n, "every ingredient used": every / n,
            "ingredients named by the text": named / max(total, 1),
            "names outside the allowed set": len(bad), "lines a recipe (mean)":
            statistics.mean(lines) if lines else 0.0, "lines a recipe (median)":
            statistics.median(lines) if lines else 0.0,
            "ms a recipe (median)": 1000 * statistics.median(seconds),
            "ms a recipe (max)": 1000 * max(seconds),
            "refused for missing equipment": refused / n,
            "refused as nothing to write": unwritable}


def as_subgoals(steps: tuple[StepLine, ...]) -> list[Subgoal]:
    """Each line as the subgoals it stands for (one an object; a product stands for a mix)."""
    found: list[Subgoal] = []
    for step in steps:
        reading = read_motion(step.verb)
        if reading is None or reading.wait:
            continue
        skills = reading.skills
        if step.verb == "add":
            skills = ("pick-and-place",)
        if skills == ("switch",):
            found.append(Subgoal(skills, step.target, "on", step.target))
        elif step.product and set(skills) & {"mix", "heat"}:
            found.append(Subgoal(skills, step.product, step.relation, step.target))
        else:
            found.extend(Subgoal(skills, o, step.relation, step.target) for o in step.objects)
    return found


def lcs(a: list, b: list) -> int:
    table = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            table[i + 1][j + 1] = table[i][j] + 1 if x == y else max(table[i][j + 1], table[i + 1][j])
    return table[-1][-1]


def own_recipes() -> None:
    converter = RulesConverter()
    for name, (ingredients, steps) in OWN_DESCRIPTIONS.items():
        recipe = get_recipe(name)
        gold = list(recipe.subgoals)
        task = ConversionTask(name, ingredients, steps, DEFAULT_KITCHEN.names(), DEFAULT_VERBS)
        text = converter.write_steps(task, 0)
        mine = as_subgoals(parse_steps(text))
        golds = set(recipe.reading.products) if hasattr(recipe.reading, "products") else set()
        products = {s.product for s in parse_steps(text) if s.product}

        def blind(goals: list[Subgoal], names: set[str]) -> list[tuple]:
            return [(g.actions, "<p>" if g.object in names else g.object, g.relation,
                     "<p>" if g.target in names else g.target) for g in goals]

        exact = lcs(mine, gold)
        loose = lcs(blind(mine, products), blind(gold, golds | _gold_products(gold, recipe)))
        print(f"## {name}: {len(mine)} subgoals written, {len(gold)} gold; in order: "
              f"{exact}/{len(gold)} exact ({exact / len(gold):.0%}), {loose}/{len(gold)} with "
              f"product names equal ({loose / len(gold):.0%})")
        print(text)


def _gold_products(gold: list[Subgoal], recipe) -> set[str]:
    raw = set(recipe.ingredients)
    return {g.object for g in gold if "mix" in g.actions and g.object not in raw}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--show", type=int, default=0, help="print the first N conversions")
    parser.add_argument("--half", choices=("dev", "held", "both"), default="both")
    parser.add_argument("--no-own", action="store_true")
    args = parser.parse_args(argv)
    if not RECIPES.exists():
        print(f"skipped: {RECIPES} is absent")
    else:
        rows = [json.loads(line) for line in RECIPES.read_text().splitlines() if line.strip()]
        halves = {"dev": rows[:HALF], "held": rows[-HALF:]}
        for half in ("dev", "held"):
            if args.half in (half, "both"):
                print(f"== {half} ({'first' if half == 'dev' else 'last'} {HALF} rows)")
                for key, value in measure(halves[half], args.show).items():
                    print(f"  {key}: {value:.3f}" if isinstance(value, float) else f"  {key}: {value}")
    if not args.no_own:
        own_recipes()
    return 0


if __name__ == "__main__":
    sys.exit(main())
