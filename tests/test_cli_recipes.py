"""`hybridplan recipes` and `hybridplan recipes show NAME`, through the CLI's main()."""

from __future__ import annotations

import json

import pytest

from domains.cooking.catalogue import ingredient_names
from domains.cooking.recipes import get_recipe, load_recipes
from domains.skills import SKILLS
from hybridplan.cli import main

ROW_KEYS = {"name", "units", "ingredients", "split", "gold_valid", "planned"}


def listing(capsys, *argv: str) -> dict:
    assert main(["recipes", "--json", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_listing_shape(capsys):
    data = listing(capsys)
    assert set(data) == {"recipes", "ingredients", "skills"}
    assert data["ingredients"] == len(ingredient_names()) >= 160
    assert data["skills"] == len(SKILLS)
    assert [r["name"] for r in data["recipes"]] == [r.name for r in load_recipes()]
    for row in data["recipes"]:
        assert set(row) == ROW_KEYS
        recipe = get_recipe(row["name"])
        assert row["units"] == len(recipe.subgraph.units) > 0
        assert row["ingredients"] == list(recipe.ingredients)
        assert row["split"] in ("train", "unseen")
        assert row["gold_valid"] is None and row["planned"] is None
    assert {r["split"] for r in data["recipes"]} == {"train", "unseen"}


@pytest.mark.slow
def test_every_gold_plan_is_listed_valid(capsys):
    data = listing(capsys, "--check")
    assert all(row["gold_valid"] is True for row in data["recipes"])
    assert all(row["planned"] is None for row in data["recipes"])


@pytest.mark.slow
def test_planned_column(capsys):
    pytest.importorskip("verify.planner")
    data = listing(capsys, "--plan", "--time-limit", "5")
    planned = [row["planned"] for row in data["recipes"]]
    assert all(isinstance(p, bool) for p in planned)
    assert sum(planned) > 0
    print(f"\nFast Downward (5 s) found a valid plan for {sum(planned)}/{len(planned)} recipes")


def test_text_listing(capsys):
    assert main(["recipes"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(load_recipes()) + 2
    assert out[-1] == (f"{len(load_recipes())} recipes, {len(ingredient_names())} catalogue ingredients, "
                       f"{len(SKILLS)} skills")


def test_show_numbers_the_subgoals(capsys):
    recipe = get_recipe("caprese salad")
    assert main(["recipes", "show", "caprese salad"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("caprese salad (unseen")
    assert out[1:] == [f"{i:3d}. {s}" for i, s in enumerate(recipe.subgoals, start=1)]


def test_unknown_recipe_is_one_line_and_exit_2(capsys):
    assert main(["recipes", "show", "caprese"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1
    assert captured.err.startswith("hybridplan recipes: error: unknown recipe 'caprese'")


def test_bad_time_limit_is_named(capsys):
    assert main(["recipes", "--plan", "--time-limit", "0"]) == 2
    assert "--time-limit" in capsys.readouterr().err
