"""The kitchen model's rules a cook would state, each shown by breaking a gold plan on
purpose and seeing the validator name the step and the condition."""

from __future__ import annotations

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.core import Subgoal
from domains.pddl.compile import compile_recipe
from verify.symbolic import validate


def gold(name: str):
    recipe = get_recipe(name)
    return compile_recipe(recipe, DEFAULT_KITCHEN), list(recipe.subgoals)


def test_a_move_to_where_a_thing_already_lies_is_refused():
    compiled, plan = gold("club sandwich")
    index = next(i for i, s in enumerate(plan) if s.actions == ("pick-and-place",))
    again = plan[:index + 1] + [plan[index]] + plan[index + 1:]
    verdict = validate(compiled, again)
    assert not verdict.valid and verdict.failing_step == index + 1
    assert any(c.startswith("(not (at(") for c in verdict.unsatisfied)


def test_a_pan_is_never_put_on_food():
    compiled, plan = gold("chocolate brownie")
    food = next(s.object for s in plan if compiled.world.kinds.get(s.object) == "item")
    vessel = next(n for n, k in sorted(compiled.world.kinds.items()) if k == "container"
                  and n in compiled.world.locations)
    verdict = validate(compiled, [Subgoal(("pick-and-place",), vessel, "on", food)] + plan)
    assert not verdict.valid and verdict.failing_step == 0
    assert any("item(" in c for c in verdict.unsatisfied)


def test_the_gold_plans_still_hold_under_the_rules():
    for name in ("club sandwich", "chocolate brownie", "spaghetti with tomato sauce"):
        compiled, plan = gold(name)
        assert validate(compiled, plan).valid, name


def test_a_left_out_ingredient_is_no_place_either():
    """The club sandwich without turkey and cheddar: what the recipe lays on them goes where
    they would have lain, and neither is named anywhere in the plan or the world."""
    from domains.cooking.adapt import omit_ingredients

    recipe = omit_ingredients(get_recipe("club sandwich"), ["turkey", "cheddar cheese"])
    named = {n for s in recipe.subgoals for n in (s.object, s.target)}
    assert not named & {"turkey", "cheddar cheese"}
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    assert not set(compiled.world.kinds) & {"turkey", "cheddar cheese"}
    assert validate(compiled, list(recipe.subgoals)).valid


def test_cookware_never_goes_into_tableware():
    compiled, plan = gold("omelette")
    pan = next(n for n, k in compiled.world.kinds.items() if k == "container" and "pan" in n)
    bowl = next(n for n, k in compiled.world.kinds.items() if k == "container" and "bowl" in n)
    verdict = validate(compiled, [Subgoal(("pick-and-place",), pan, "in", bowl)] + plan)
    assert not verdict.valid and verdict.failing_step == 0
    assert any("cookware(" in c for c in verdict.unsatisfied)
