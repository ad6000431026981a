"""A FOON file from elsewhere plans as written: judged in its own terms where it asks more
of an ingredient than the catalogue grants, and in no looser ones."""

from __future__ import annotations

import json

import pytest

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.pddl.compile import compile_recipe
from domains.pddl.schemas import asked_affordances
from foon_samples import BREAD_AND_NAPKIN, CUT_AND_SPRINKLED_LEMON, POURED_POTATOES
from hybridplan.cli import main
from hybridplan.foon_file import is_foon_file, read_foon_file
from hybridplan.pipeline import (
    affordance_lookup,
    compiled_problem,
    default_resolver,
    fit_recipe,
    plan_and_verify,
)
from hybridplan.report import REPAIRED, VERIFIED
from hybridplan.request import normal_request
from verify.symbolic import validate

RECORDS = {"potato": frozenset({"cuttable"}), "butter": frozenset(), "egg": frozenset({"crackable"}),
           "flour": frozenset({"pourable"}), "lemon": frozenset({"cuttable"})}


def test_a_plan_asks_what_neither_the_record_nor_the_state_grants():
    plan = [Subgoal(("pour",), "potato", "in", "pot"), Subgoal(("pour",), "flour", "in", "bowl"),
            Subgoal(("heat",), "butter", "in", "pan"), Subgoal(("pour",), "butter", "in", "bowl"),
            Subgoal(("pour",), "egg", "in", "bowl"), Subgoal(("cut",), "lemon", "on", "board"),
            Subgoal(("sprinkle",), "lemon", "in", "pot")]
    assert asked_affordances(plan, RECORDS.keys(), RECORDS.get) == {
        "potato": frozenset({("pourable", None)}), "lemon": frozenset({("sprinklable", "cut")})}
    assert asked_affordances(plan, {"flour"}, RECORDS.get) == {}  # only the items asked about
    assert asked_affordances(plan, RECORDS.keys(), lambda name: None) == {}  # unrestricted


@pytest.fixture
def foon_file(tmp_path):
    def write(name: str, text: str):
        path = tmp_path / name
        path.write_text(text)
        return path
    return write


def test_a_foon_file_is_told_from_a_recipe_as_text(foon_file):
    assert is_foon_file(foon_file("a.txt", "# from a lab\n\n" + POURED_POTATOES))
    assert is_foon_file(foon_file("b.txt", "//\n"))
    assert not is_foon_file(foon_file("c.txt", "Boiled potatoes\nIngredients\n- 2 potatoes\nSteps\nBoil.\n"))
    assert not is_foon_file(foon_file("d.txt", "Oven: 200 C\n"))


def _fitted(recipe, ingredients=None):
    return fit_recipe(recipe.name, list(ingredients or recipe.ingredients), default_resolver(), recipe)


def test_the_recipes_word_grants_what_it_does_and_nothing_more(foon_file):
    recipe = read_foon_file(foon_file("0007-boiled_potatoes.txt", POURED_POTATOES))
    assert recipe.name == "boiled potatoes"
    catalogue_only = compile_recipe(recipe, DEFAULT_KITCHEN, affordance_lookup(frozenset(), frozenset()))
    assert not validate(catalogue_only, recipe.subgoals).valid  # the catalogue pours no potato
    problem = compiled_problem(_fitted(recipe), DEFAULT_KITCHEN, frozenset())
    assert validate(problem, recipe.subgoals).valid
    for skill in ("sprinkle", "spread"):  # what the recipe never does to a potato
        broken = Subgoal((skill,), "potato", "in", "pot")
        plan = [broken, *recipe.subgoals[1:]]
        verdict = validate(problem, plan)
        assert not verdict.valid and verdict.failing_step == 0, broken


def test_a_state_the_recipe_granted_in_is_the_only_one(foon_file):
    recipe = read_foon_file(foon_file("sprinkled_lemon.txt", CUT_AND_SPRINKLED_LEMON))
    problem = compiled_problem(_fitted(recipe), DEFAULT_KITCHEN, frozenset())
    cut, sprinkle = recipe.subgoals
    assert validate(problem, [cut, sprinkle]).valid
    whole = validate(problem, [sprinkle, cut])  # a whole lemon is not sprinkled
    assert not whole.valid and whole.failing_step == 0


def test_a_stand_in_keeps_its_own_record(foon_file):
    recipe = read_foon_file(foon_file("boiled_potatoes.txt", POURED_POTATOES))
    fitted = _fitted(recipe, ["sweet potato"])
    assert fitted.resolution.stand_ins == {"sweet potato": "potato"} and not fitted.own_asks
    problem = compiled_problem(fitted, DEFAULT_KITCHEN, frozenset())
    assert not validate(problem, fitted.recipe.subgoals).valid


def test_a_foon_file_plans_and_says_what_it_asked(capsys, foon_file):
    path = foon_file("0001-sprinkled_lemon.txt", CUT_AND_SPRINKLED_LEMON)
    code = main(["plan", "--recipe-file", str(path), "--format", "json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["recipe"] == "sprinkled lemon" and report["status"] in (VERIFIED, REPAIRED)
    assert report["resolved"]["recipe_asks"] == {"lemon": ["sprinklable when cut"]}
    steps = [(s["actions"], s["object"]) for s in report["steps"]]
    assert steps.index((["cut"], "lemon")) < steps.index((["sprinkle"], "lemon"))


def test_a_foon_file_as_editors_save_it_plans_as_written(capsys, foon_file):
    """A byte-order mark and tabs turned into spaces are how Windows editors and web pages
    hand a FOON file over: it plans as the tabbed file does, and says what it read past."""
    _, tabbed = plan_json(capsys, foon_file("0001-sprinkled_lemon.txt", CUT_AND_SPRINKLED_LEMON))
    marked = foon_file("0002-sprinkled_lemon.txt", "\ufeff" + CUT_AND_SPRINKLED_LEMON.replace("\t", "    "))
    assert is_foon_file(marked)
    err, spaced = plan_json(capsys, marked)
    assert spaced["steps"] == tabbed["steps"] and spaced["status"] == tabbed["status"]
    assert err.splitlines() == [f"notice: {marked}:1: fields separated by spaces, not tabs: read as tabs "
                                "here and after"]


def plan_json(capsys, path) -> tuple[str, dict]:
    assert main(["plan", "--recipe-file", str(path), "--format", "json"]) == 0
    out, err = capsys.readouterr()
    return err, json.loads(out)


def test_a_recipe_files_own_spelling_is_kept(foon_file):
    assert normal_request("x", ["raisin"]).ingredients == ("raisins",)  # the catalogue's
    assert normal_request("x", ["raisin"], {"raisin"}).ingredients == ("raisin",)
    recipe = read_foon_file(foon_file("raisins.txt", CUT_AND_SPRINKLED_LEMON.replace("lemon", "raisin")))
    report = plan_and_verify(recipe)
    assert report.ingredients == ("raisin",) and "omitted" not in report.resolved


def test_a_recipe_files_own_unknown_ingredient_takes_a_stand_in_of_its_kind(foon_file):
    text = POURED_POTATOES.replace("potato", "fingerling potato")
    recipe = read_foon_file(foon_file("fingerlings.txt", text))
    assert "fingerling potato" not in CATALOGUE and CATALOGUE["potato"].kind == "vegetable"
    fitted = _fitted(recipe, ["potato"])
    assert fitted.resolution.stand_ins == {"potato": "fingerling potato"}


def test_planned_with_its_own_ingredients_a_file_has_all_it_lays_out(foon_file):
    recipe = read_foon_file(foon_file("bread_and_napkin.txt", BREAD_AND_NAPKIN))
    assert recipe.ingredients == ("bread",)
    assert plan_and_verify(recipe).status in (VERIFIED, REPAIRED)
    given = plan_and_verify(recipe, ["bread"])  # a request that names its food only
    assert given.status == "failed" and "'napkin' is neither in the request" in given.reason


def test_a_file_titled_unlike_every_trained_recipe_says_what_the_line_memory_gave(foon_file):
    recipe = read_foon_file(foon_file("0003-grandmas_sunday_supper.txt", POURED_POTATOES))
    report = plan_and_verify(recipe)
    assert report.status in (VERIFIED, REPAIRED)
    assert "potato" in report.resolved["recalled"]  # a potato's line, from the recipes trained on
    known = plan_and_verify("tomato soup", ["tomato", "onion", "salt", "water"])
    assert "recalled" not in known.resolved


def test_a_plan_never_switches_off_an_appliance_it_found_idle(foon_dir):
    """The whipped cream's proposal once kept "switch blender off" for a blender the recipe
    never names: such an appliance starts off, so the step changed nothing a cook would see."""
    recipe = read_foon_file(foon_dir / "subgraphs" / "0001-whipped_cream.txt")
    report = plan_and_verify(recipe)
    assert report.ok
    named, on = recipe.reading.subgraph.labels(), set()
    for step in (s.subgoal for s in report.steps):
        if step["actions"] == ["switch"]:
            assert step["relation"] == "on" or step["object"] in on | named, step
            (on.add if step["relation"] == "on" else on.discard)(step["object"])
