"""Intake: recipe files in every form read into RecipeText; ingredient lines into names,
quantities, units and notes; names matched to the catalogue; bad files refused by name."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.recipes import RECIPE_DIR, read_recipe
from domains.errors import InvalidInputError
from domains.steps import parse_step
from hybridplan import intake
from hybridplan.ingredient_lines import parse_ingredient_line, singular_name
from hybridplan.ingredient_match import IngredientMatcher
from hybridplan.intake import read_recipe_texts

DATA = Path(__file__).resolve().parent / "data" / "intake"
ROOT = Path(__file__).resolve().parents[1]
RECIPES_TEXT = ROOT / "data" / "recipes-text"
WEB_RECIPES = ROOT.parent / "shared" / "recipes-web" / "recipes.jsonl"
PAGE_URL = "https://kitchen.example.org/lemon-rice"


@pytest.fixture(scope="module")
def matcher() -> IngredientMatcher:
    return IngredientMatcher()


# ----------------------------------------------------------------------------- formats


def test_plain_text_with_headings_and_numbered_steps():
    (recipe,) = read_recipe_texts(DATA / "tomato_toast.txt")
    assert recipe.title == "Tomato Toast"
    assert [line.name for line in recipe.ingredients] == [
        "sourdough bread", "tomato", "olive oil", "salt and pepper"]
    # A line without a number continues the step above it.
    assert recipe.instructions == ("Toast the bread.",
                                   "Lay the tomato on the toast and drizzle with the oil.",
                                   "Season and serve.")
    assert recipe.source == str(DATA / "tomato_toast.txt") and recipe.url is None


def test_plain_text_with_markdown_headings_and_paragraph_steps():
    (recipe,) = read_recipe_texts(DATA / "paragraph_steps.txt")
    assert recipe.title == "Herb Omelette"
    assert [(line.name, line.quantity) for line in recipe.ingredients] == [("eggs", 3), ("chives", 2)]
    assert recipe.instructions == ("Whisk the eggs with the chives in a bowl.",
                                   "Pour into a hot pan and cook until set.")


def test_plain_text_steps_start_at_the_first_numbered_line_without_a_heading():
    (recipe,) = read_recipe_texts(DATA / "numbered_no_heading.txt")
    # "1.5 cups hot water" is an ingredient, not step 1.
    assert [line.name for line in recipe.ingredients] == ["tea bag", "sugar", "water"]
    assert recipe.ingredients[2].quantity == 1.5
    assert recipe.instructions == ("Steep the tea bag in the hot water.", "Stir in the sugar.")


def test_a_recipes_jsonl_row_saved_as_json():
    (recipe,) = read_recipe_texts(DATA / "row.json")
    assert recipe.title == "Garlic Butter Noodles"
    # The blank line and the sub-heading "For the top:" are not ingredients.
    assert [line.name for line in recipe.ingredients] == ["egg noodles", "butter", "garlic", "parmesan"]
    assert len(recipe.instructions) == 3
    assert recipe.url == "https://example.org/garlic-noodles"


def test_a_jsonl_of_many_rows_names_each_line():
    recipes = read_recipe_texts(DATA / "rows.jsonl")
    assert [r.title for r in recipes] == ["Lemon Water", "Buttered Toast"]
    assert [r.source for r in recipes] == [f"{DATA / 'rows.jsonl'}:1", f"{DATA / 'rows.jsonl'}:3"]


def test_schema_org_graph_with_sections_entities_and_tags():
    (recipe,) = read_recipe_texts(DATA / "schema_graph.json")
    assert recipe.title == "Cucumber Salad"
    assert recipe.url == "https://example.org/cucumber-salad"
    assert [line.name for line in recipe.ingredients] == ["cucumbers", "rice vinegar", "sesame oil"]
    assert recipe.instructions == ("Slice the cucumbers & put them in a bowl.",
                                   "Whisk the vinegar with the oil.", "Pour the dressing over and toss.")


def test_schema_org_list_and_a_string_of_instructions():
    recipes = read_recipe_texts(DATA / "schema_list.json")
    assert [r.title for r in recipes] == ["Iced Coffee", "Hot Cocoa"]
    assert recipes[0].instructions == ("Fill a glass with ice.", "Pour the cold brew over the ice.")
    assert recipes[0].source.endswith("schema_list.json#1")


def test_a_saved_html_page_through_recipe_scrapers():
    (recipe,) = read_recipe_texts(DATA / "lemon_rice.html", url=PAGE_URL)
    assert recipe.title == "Lemon Rice"
    assert recipe.url == PAGE_URL
    assert [line.name for line in recipe.ingredients] == ["basmati rice", "water", "lemon juice", "salt"]
    assert len(recipe.instructions) == 3


def test_the_form_is_sniffed_when_the_extension_says_nothing(tmp_path):
    page = tmp_path / "saved_page"
    page.write_text((DATA / "lemon_rice.html").read_text())
    assert read_recipe_texts(page, url=PAGE_URL)[0].title == "Lemon Rice"
    row = tmp_path / "row.txt"
    row.write_text((DATA / "row.json").read_text())
    assert read_recipe_texts(row)[0].title == "Garlic Butter Noodles"


# ----------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("name, url, message", [
    ("empty.txt", None, "empty file"),
    ("blank.json", None, "empty file"),
    ("no_ingredients.txt", None, "no ingredients"),
    ("no_steps.txt", None, "no steps"),
    ("unreadable.json", None, "unreadable JSON"),
    ("not_a_recipe.json", None, "no recipe"),
    ("bad_row.jsonl", None, "bad_row.jsonl:2: unreadable JSON"),
    ("no_recipe.html", PAGE_URL, "no recipe found in the page"),
    ("lemon_rice.html", None, "needs its URL"),
    ("lemon_rice.html", "kitchen.example.org/lemon-rice", "not an http(s) URL"),
    ("missing.txt", None, "no such file"),
])
def test_bad_files_are_refused_naming_the_file_and_what_is_missing(name, url, message):
    with pytest.raises(InvalidInputError) as error:
        read_recipe_texts(DATA / name, url=url)
    assert name in str(error.value) and message in str(error.value)
    assert "\n" not in str(error.value)


def test_a_folder_and_text_that_is_not_utf8_are_refused(tmp_path):
    with pytest.raises(InvalidInputError, match="not a file"):
        read_recipe_texts(tmp_path)
    latin = tmp_path / "latin.txt"
    latin.write_bytes("Crème brûlée\nIngredients\n- cream\n1. Bake.\n".encode("latin-1"))
    with pytest.raises(InvalidInputError, match="not UTF-8"):
        read_recipe_texts(latin)


def test_a_row_without_its_fields_and_an_ingredient_list_of_numbers(tmp_path):
    row = tmp_path / "row.json"
    row.write_text(json.dumps({"title": "X", "instructions_list": ["Cook."]}))
    with pytest.raises(InvalidInputError, match="lacks ingredients"):
        read_recipe_texts(row)
    row.write_text(json.dumps({"title": "X", "ingredients": [1, 2], "instructions_list": ["Cook."]}))
    with pytest.raises(InvalidInputError, match="list of strings"):
        read_recipe_texts(row)


def test_files_and_jsonl_are_bounded(tmp_path, monkeypatch):
    big = tmp_path / "big.txt"
    big.write_text("x" * 200)
    monkeypatch.setattr(intake, "MAX_FILE_BYTES", 100)
    with pytest.raises(InvalidInputError, match="more than the 100"):
        read_recipe_texts(big)
    monkeypatch.undo()
    many = tmp_path / "many.jsonl"
    row = {"title": "T", "ingredients": ["1 egg"], "instructions_list": ["Boil."]}
    many.write_text("\n".join(json.dumps(row) for _ in range(intake.MAX_RECIPES + 1)))
    with pytest.raises(InvalidInputError, match=f"more than {intake.MAX_RECIPES}"):
        read_recipe_texts(many)


# ----------------------------------------------------------------------------- lines


@pytest.mark.parametrize("text, name, quantity, unit, note", [
    ("2 cups all-purpose flour, sifted", "all-purpose flour", 2, "cup", "sifted"),
    ("1 (14 ounce) can diced tomatoes", "tomatoes", 1, "can", "diced, 14 ounce"),
    ("salt and pepper to taste", "salt and pepper", None, None, "to taste"),
    ("3-4 cloves garlic, minced", "garlic", 3, "clove", "minced"),
    ("½ cup sugar", "sugar", 0.5, "cup", None),
    ("1½ cups milk", "milk", 1.5, "cup", None),
    ("1 1/2 tsp vanilla extract", "vanilla extract", 1.5, "teaspoon", None),
    ("Juice of 1 lemon", "lemon juice", 1, None, None),
    ("3 medium garlic cloves, finely chopped", "garlic", 3, "clove", "medium, finely chopped"),
    ("a pinch of baking powder", "baking powder", 1, "pinch", None),
    ("2 T butter", "butter", 2, "tablespoon", None),
    ("1 t salt", "salt", 1, "teaspoon", None),
    ("100g/3½oz butter", "butter", 100, "gram", "/ 3 1/2 oz"),
    ("1 1/2 cups plus 3 tablespoons sugar", "sugar", 1.5, "cup", "plus 3 tablespoons"),
    ("Powdered sugar for dusting (optional)", "powdered sugar", None, None, "for dusting, optional"),
    ("1 teaspoon kosher salt, divided", "kosher salt", 1, "teaspoon", "divided"),
    ("chopped basil, for garnish", "basil", None, None, "chopped, for garnish"),
    ("1 pound ground beef", "ground beef", 1, "pound", None),
    ("1 lb cherry or grape tomatoes", "cherry or grape tomatoes", 1, "pound", None),
    ("1 lb brioche bread or croissants", "brioche bread", 1, "pound", "or croissants"),
    ("1 jalapeño, seeded", "jalapeno", 1, None, "seeded"),
    ("2-3 large heads of broccoli", "broccoli", 2, "head", "large"),
    ("1 1/2 - 2 pounds boneless, skinless chicken thighs", "chicken thighs", 1.5, "pound",
     "boneless skinless"),
    ("1 fl oz lime juice", "lime juice", 1, "fluid ounce", None),
    ("half and half", "half and half", None, None, None),
    ("a couple drops of almond extract", "almond extract", 2, "drop", None),
])
def test_ingredient_lines(text, name, quantity, unit, note):
    line = parse_ingredient_line(text)
    assert (line.text, line.name, line.quantity, line.unit, line.note) == (text, name, quantity, unit, note)


def test_a_line_that_names_nothing_has_an_empty_name():
    assert parse_ingredient_line("2 cups").name == ""
    assert parse_ingredient_line("(optional)").name == ""


def test_pint_units_outside_the_kitchen_are_not_units():
    # pint reads "bag" as a mass and "c" as the speed of light; neither is meant here.
    assert parse_ingredient_line("1 bag spinach").unit == "bag"
    assert parse_ingredient_line("3 cans beans").unit == "can"
    assert parse_ingredient_line("2 large eggs").unit is None


def test_singular_names():
    assert [singular_name(n) for n in ("cherry tomatoes", "berries", "bay leaves", "eggs", "hummus")] == [
        "cherry tomato", "berry", "bay leaf", "egg", "hummus"]


# ----------------------------------------------------------------------------- matching


@pytest.mark.parametrize("text, step_names", [
    ("2 cups all-purpose flour", ["flour"]),
    ("1 yellow onion", ["onion"]),
    ("1 tsp kosher salt", ["salt"]),
    ("salt and pepper to taste", ["salt", "pepper"]),
    ("1 jalapeno pepper", ["jalapeno"]),
    ("1 lb chicken breasts", ["chicken"]),
    ("1/2 cup grated parmesan", ["parmesan cheese"]),
    ("3 large eggs", ["egg"]),
    ("half and half", ["half and half"]),
])
def test_names_close_to_the_catalogue_take_its_name(matcher, text, step_names):
    matches = matcher.match_line(parse_ingredient_line(text))
    assert [m.step_name for m in matches] == step_names
    assert all(m.close and m.catalogue.name == m.step_name for m in matches)


def test_a_name_far_from_the_catalogue_keeps_its_own_name_and_is_typed(matcher):
    (match,) = matcher.match_line(parse_ingredient_line("1 cup butterscotch candies"))
    assert not match.close and match.step_name == "butterscotch candy"
    assert match.catalogue.name in CATALOGUE and match.kind == CATALOGUE[match.catalogue.name].kind
    assert 0 < match.catalogue.similarity < 0.8
    (beans,) = matcher.match_line(parse_ingredient_line("1 can black beans"))
    assert beans.step_name == "black bean"  # not green beans, however near in the encoder


def test_step_names_satisfy_the_step_grammar(matcher):
    lines = ["2 Tbsp. Crème fraîche", "1 cup Bob's Red Mill 1-to-1 Gluten-Free Baking Flour (see note)",
             "4 ½ oz ‘nduja', crumbled", "Chili–lime SEASONING®"]
    for text in lines:
        for match in matcher.match_line(parse_ingredient_line(text)):
            parse_step(f"add | {match.step_name} | in | mixing bowl")


# ----------------------------------------------------------------------------- data


@pytest.mark.parametrize("path", sorted(RECIPES_TEXT.glob("*.txt")), ids=lambda p: p.stem)
def test_the_authored_texts_read_with_the_recipes_own_ingredients(matcher, path):
    (recipe,) = read_recipe_texts(path)
    gold = read_recipe(RECIPE_DIR / path.name)
    assert 4 <= len(recipe.instructions) <= 10
    assert [m.step_name for m in matcher.match_lines(recipe.ingredients)] == list(gold.ingredients)


def test_the_authored_texts_are_six_unseen_and_six_training_recipes():
    splits = [read_recipe(RECIPE_DIR / p.name).split for p in RECIPES_TEXT.glob("*.txt")]
    assert sorted(splits) == ["train"] * 6 + ["unseen"] * 6
    readme = (RECIPES_TEXT / "README.md").read_text()
    assert all(f"`{p.name}`" in readme for p in RECIPES_TEXT.glob("*.txt"))


def test_every_web_recipe_reads():
    if not WEB_RECIPES.is_file():
        pytest.skip(f"web recipes not found at {WEB_RECIPES} (../shared/recipes-web beside the checkout)")
    recipes = read_recipe_texts(WEB_RECIPES)
    rows = [line for line in WEB_RECIPES.read_text().splitlines() if line.strip()]
    assert len(recipes) == len(rows)
    assert all(r.title and r.ingredients and r.instructions for r in recipes)
    lines = [line for r in recipes for line in r.ingredients]
    assert sum(1 for line in lines if line.name) / len(lines) > 0.99
