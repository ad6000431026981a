"""The sense check: gold plans make sense, and each way of breaking one is named at its step."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from functools import cache
from pathlib import Path

import pytest

from domains.cooking.adapt import omit_ingredients
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.core import Subgoal
from domains.errors import HybridPlanError
from domains.foon.format import read_subgraph
from domains.kinds import ITEM
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.recipe import Recipe
from verify.sense import (
    NO_OP,
    REPEATED_PRODUCT,
    UNKNOWN_OBJECT,
    USED_AFTER_CONSUMED,
    WRONG_FOOD,
    WRONG_KIND,
    Finding,
    SenseReport,
    check_sense,
)
from verify.symbolic import validate


@cache
def compiled(name: str) -> tuple[Recipe, CompiledProblem]:
    recipe = get_recipe(name)
    return recipe, compile_recipe(recipe, DEFAULT_KITCHEN)


def allowed_for(recipe: Recipe) -> set[str]:
    """What a request that brings the recipe's own ingredients allows."""
    return set(recipe.ingredients) | set(DEFAULT_KITCHEN.names())


def sense(name: str, plan: Sequence[Subgoal]) -> SenseReport:
    recipe, problem = compiled(name)
    return check_sense(problem.world, plan, allowed_for(recipe), recipe.subgoals)


def gold(name: str) -> list[Subgoal]:
    return list(compiled(name)[0].subgoals)


def only(report: SenseReport) -> Finding:
    assert len(report.findings) == 1, report.findings
    return report.findings[0]


def step(text: str) -> Subgoal:
    """"pick-and-place, frying pan, in, mixing bowl" as a subgoal."""
    actions, obj, relation, target = (part.strip() for part in text.split(","))
    return Subgoal(tuple(actions.split("+")), obj, relation, target)


# ----------------------------------------------------------------------------- gold plans


def test_every_project_gold_plan_makes_sense():
    """With the recipe as reference, and even without it: the one recipe that heats a
    thing twice (the frittata, on the stove, then in the oven) moves it in between."""
    alone = {}
    for recipe in load_recipes():
        problem = compile_recipe(recipe, DEFAULT_KITCHEN)
        report = check_sense(problem.world, recipe.subgoals, allowed_for(recipe), recipe.subgoals)
        assert report.ok, (recipe.name, report.findings)
        findings = check_sense(problem.world, recipe.subgoals, allowed_for(recipe)).findings
        alone.update({recipe.name: [f.kind for f in findings]} if findings else {})
    assert alone == {}


def test_heating_again_makes_sense_only_after_something_was_added_or_moved():
    recipe = get_recipe("omelette")
    problem = compile_recipe(recipe, DEFAULT_KITCHEN)
    gold = list(recipe.subgoals)
    heat = next(i for i, s in enumerate(gold) if "heat" in s.actions and s.object == "omelette mixture")
    again = gold[:heat + 1] + [gold[heat]] + gold[heat + 1:]
    findings = check_sense(problem.world, again, allowed_for(recipe)).findings
    assert [f.kind for f in findings] == [NO_OP] and "nothing was added or moved" in findings[0].message
    sprinkled = next(i for i, s in enumerate(gold)
                     if s.object == "cheddar cheese" and "sprinkle" in s.actions)
    warmed = gold[:sprinkled + 1] + [gold[heat]] + gold[sprinkled + 1:]
    assert check_sense(problem.world, warmed, allowed_for(recipe)).findings == ()


def foon_gold(foon_dir: Path, limit: int | None = None) -> Iterator[tuple[Recipe, CompiledProblem]]:
    """FOON-111 recipes whose gold plan the validator accepts, in file order."""
    found = 0
    for path in sorted((foon_dir / "subgraphs").glob("*.txt")):
        try:
            recipe = Recipe(path.stem, read_subgraph(path))
            problem = compile_recipe(recipe, DEFAULT_KITCHEN)
        except HybridPlanError:
            continue
        if validate(problem, recipe.subgoals).valid:
            yield recipe, problem
            found += 1
            if found == limit:
                return


def assert_foon_gold_makes_sense(foon_dir: Path, limit: int | None) -> int:
    checked = 0
    for recipe, problem in foon_gold(foon_dir, limit):
        world = problem.world
        # FOON's raw things are what its world holds: `ingredients` misses a few (an egg
        # shell thrown away, rice first seen cooked).
        raw = {n for n, kind in world.kinds.items() if kind == ITEM and n not in world.products}
        report = check_sense(world, recipe.subgoals, allowed_for(recipe) | raw, recipe.subgoals)
        assert report.ok, (recipe.name, report.findings)
        checked += 1
    return checked


@pytest.mark.foon
def test_foon_gold_plans_make_sense_sample(foon_dir):
    assert assert_foon_gold_makes_sense(foon_dir, limit=3) == 3


@pytest.mark.slow
@pytest.mark.foon
def test_every_valid_foon_gold_plan_makes_sense(foon_dir):
    assert assert_foon_gold_makes_sense(foon_dir, limit=None) >= 75


# ----------------------------------------------------------------------------- no-ops


@pytest.mark.parametrize(("recipe", "index", "says"), [
    ("banana bread", 3, "already lies in 'mixing bowl'"),   # the banana into the bowl
    ("banana bread", 14, "already lies in 'mixing bowl'"),  # the flour poured again
    ("banana bread", 0, "already on"),                      # the oven switched on again
    ("banana bread", 8, "already cooked"),                  # the butter melted again
    ("banana bread", 4, "nothing added since"),             # the banana mashed again
    ("banana pudding", 0, "already open"),                  # the box opened again
])
def test_a_duplicated_step_is_a_no_op(recipe, index, says):
    plan = gold(recipe)
    plan.insert(index + 1, plan[index])
    finding = only(sense(recipe, plan))
    assert (finding.step, finding.kind) == (index + 1, NO_OP)
    assert says in finding.message and f"step {index + 1} " in finding.message


def test_a_step_the_recipe_repeats_is_no_no_op_but_a_third_time_is():
    plan = gold("vegetable frittata")
    heats = [i for i, s in enumerate(plan) if s.actions == ("heat",) and s.object == "egg mixture"]
    assert len(heats) == 2
    plan.insert(heats[1] + 1, plan[heats[1]])
    assert [(f.step, f.kind) for f in sense("vegetable frittata", plan).findings] == [(heats[1] + 1, NO_OP)]


def test_a_move_retargeted_to_where_the_thing_lies_is_a_no_op():
    plan = gold("banana bread")
    assert plan[23] == step("pick-and-place, banana bread batter, on, cutting board")
    plan[23] = step("pick-and-place, banana bread batter, in, baking pan")  # where it baked
    findings = sense("banana bread", plan).findings
    assert (findings[0].step, findings[0].kind) == (23, NO_OP)


# ----------------------------------------------------------------------------- products


def test_an_ingredient_that_went_into_a_product_is_gone():
    plan = gold("banana bread")
    assert plan[18] == step("mix, banana bread batter, in, mixing bowl")
    plan.insert(19, step("pour, sugar, in, mixing bowl"))
    finding = only(sense("banana bread", plan))
    assert (finding.step, finding.kind) == (19, USED_AFTER_CONSUMED)
    assert "'banana bread batter' at step 18" in finding.message


def test_cutting_or_moving_a_spent_ingredient_is_named_too():
    plan = gold("omelette")
    assert plan[3] == step("mix, beaten egg, in, mixing bowl")
    plan.insert(4, step("pick-and-place, egg, on, cutting board"))
    plan.insert(5, step("cut, egg, on, cutting board"))
    assert [(f.step, f.kind) for f in sense("omelette", plan).findings] == [
        (4, USED_AFTER_CONSUMED), (5, USED_AFTER_CONSUMED)]


def test_running_the_recipe_again_makes_its_product_twice():
    """Banana pudding made twice, as a repair that re-ran the recipe did: the spent
    ingredients poured again, and the pudding made again where they were poured."""
    plan = gold("banana pudding")
    assert plan[4] == step("mix, pudding, in, mixing bowl")
    plan[5:5] = plan[1:5]
    report = sense("banana pudding", plan)
    assert [(f.step, f.kind) for f in report.findings] == [
        (5, USED_AFTER_CONSUMED), (6, USED_AFTER_CONSUMED), (7, USED_AFTER_CONSUMED),
        (8, REPEATED_PRODUCT)]
    assert "first made at step 4" in report.findings[-1].message


# ----------------------------------------------------------------------------- names


def test_renaming_an_ingredient_to_one_the_request_lacks_is_unknown():
    plan = gold("banana bread")
    plan[13] = step("pour, walnut, in, mixing bowl")  # the vanilla extract's step
    finding = only(sense("banana bread", plan))
    assert (finding.step, finding.kind) == (13, UNKNOWN_OBJECT) and "'walnut'" in finding.message


def test_an_omitted_ingredient_named_in_a_plan_is_unknown():
    """The club sandwich without turkey: the fitted recipe no longer names the turkey (issue
    15), and a plan that puts the ham on it anyway is refused by both checks."""
    recipe = omit_ingredients(get_recipe("club sandwich"), ["turkey"])
    problem = compile_recipe(recipe, DEFAULT_KITCHEN)
    plan = list(recipe.subgoals)
    assert check_sense(problem.world, plan, allowed_for(recipe), plan).ok
    index = next(i for i, s in enumerate(plan) if s.object == "ham")
    plan[index] = step("pick-and-place, ham, on, turkey")
    assert not validate(problem, plan).valid
    finding = only(check_sense(problem.world, plan, allowed_for(recipe), recipe.subgoals))
    assert (finding.step, finding.kind) == (index, UNKNOWN_OBJECT) and "'turkey'" in finding.message


def test_the_recipes_products_and_its_own_packages_are_known():
    recipe, problem = compiled("banana pudding")
    assert "box" not in DEFAULT_KITCHEN and "pudding" not in recipe.ingredients
    assert sense("banana pudding", recipe.subgoals).ok  # opens the box, mixes the pudding


# ----------------------------------------------------------------------------- kinds


@pytest.mark.parametrize(("inserted", "says"), [
    ("pick-and-place, frying pan, in, mixing bowl", "cookware does not go in 'mixing bowl'"),
    ("pour, stove, in, frying pan", "is not food to pour"),
    ("cut, mixing bowl, on, cutting board", "is not food to cut"),
    ("pick-and-place, knife, on, ham", "does not go on food"),
    ("switch, frying pan, on, frying pan", "not an appliance"),
    ("open, ham, open, ham", "is food"),
])
def test_a_thing_of_the_wrong_kind_is_named(inserted, says):
    plan = gold("omelette")
    plan.insert(11, step(inserted))  # after the mixture is made, before the pan goes on
    finding = only(sense("omelette", plan))
    assert (finding.step, finding.kind) == (11, WRONG_KIND) and says in finding.message


@pytest.mark.parametrize(("name", "index", "inserted", "says"), [
    ("blt sandwich", 6, "pick-and-place, tomato, in, toaster", "a toaster toasts bread, not 'tomato'"),
    ("omelette", 4, "pick-and-place, ham, on, vegetable oil",
     "'vegetable oil' is a liquid: nothing lies on it"),
    ("omelette", 4, "pick-and-place, vegetable oil, on, cutting board",
     "'vegetable oil' is a liquid, not carried by hand onto 'cutting board'"),
])
def test_what_no_food_of_its_kind_undergoes_is_named(name, index, inserted, says):
    plan = gold(name)
    plan.insert(index, step(inserted))
    finding = only(sense(name, plan))
    assert (finding.step, finding.kind) == (index, WRONG_FOOD) and says in finding.message


def test_an_appliance_switched_on_and_off_with_nothing_in_it_was_switched_on_for_nothing():
    plan = gold("omelette")
    plan[11:11] = [step("switch, oven, on, oven"), step("switch, oven, off, oven")]
    finding = only(sense("omelette", plan))
    assert (finding.step, finding.kind) == (11, NO_OP)
    assert "'oven' is switched off at step 12 with nothing worked in or on it" in finding.message
    # the stove the recipe itself switches on and works on is no such thing, nor is an
    # oven that bakes between its switches
    assert sense("omelette", gold("omelette")).ok and sense("banana bread", gold("banana bread")).ok
    plan = gold("omelette")
    plan.insert(11, step("switch, oven, on, oven"))  # and never off again
    finding = only(sense("omelette", plan))
    assert (finding.step, finding.kind) == (11, NO_OP) and "left on at the end" in finding.message
    recipe, problem = compiled("blt sandwich")
    plan = gold("blt sandwich")
    assert check_sense(problem.world, plan, allowed_for(recipe)).ok  # no recipe to refer to
    plan[7:9] = [plan[8], plan[7]]  # the toaster on only once the bread has been toasted
    finding = only(check_sense(problem.world, plan, allowed_for(recipe)))
    assert (finding.step, finding.kind) == (8, NO_OP)


# ----------------------------------------------------------------------------- the report


def test_the_report_lists_every_finding_in_step_order_and_serialises():
    plan = gold("banana bread")
    plan.insert(1, plan[0])              # the oven on twice
    plan.insert(5, step("pour, walnut, in, mixing bowl"))
    report = sense("banana bread", plan)
    assert not report.ok
    assert report.to_dict() == {"ok": False, "findings": [f.to_dict() for f in report.findings]}
    assert [(f["step"], f["kind"]) for f in report.to_dict()["findings"]] == [
        (1, NO_OP), (5, UNKNOWN_OBJECT)]
    assert SenseReport().ok and SenseReport().to_dict() == {"ok": True, "findings": []}


def test_stirring_again_what_was_stirred_into_the_bowl_is_a_no_op():
    plan = gold("banana bread")
    assert plan[3:5] == [step("pick-and-place, banana, in, mixing bowl"),
                         step("mix, banana, in, mixing bowl")]
    del plan[3]  # the banana is stirred into the bowl from the board
    plan.insert(4, plan[3])
    finding = only(sense("banana bread", plan))
    assert (finding.step, finding.kind) == (4, NO_OP) and "nothing added since" in finding.message
