"""Pruning drops only what the sense check objects to, only while the plan stays valid."""

from functools import lru_cache

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.core import Subgoal
from domains.pddl.compile import compile_recipe
from verify.prune import prune_senseless
from verify.sense import NO_OP, Finding, SenseReport, check_sense
from verify.symbolic import validate

RECIPE = "tomato soup"


@lru_cache(maxsize=1)
def _problem():
    recipe = get_recipe(RECIPE)
    return recipe, compile_recipe(recipe, DEFAULT_KITCHEN)


def _judge(plan):
    recipe, compiled = _problem()
    return check_sense(compiled.world, plan, {*recipe.ingredients, *DEFAULT_KITCHEN.names()},
                       recipe.subgoals)


def test_a_spent_ingredients_errand_after_the_dish_is_made_is_dropped_whole():
    recipe, compiled = _problem()
    gold = list(recipe.subgoals)
    errand = [Subgoal(("pick-and-place",), "onion", "on", "cutting board"),
              Subgoal(("cut",), "onion", "on", "cutting board")]
    at = len(gold) - 1  # before the soup is served
    plan = gold[:at] + errand + gold[at:]
    assert validate(compiled, plan).valid and not _judge(plan).ok
    pruned, edits = prune_senseless(compiled, plan, _judge)
    assert list(pruned) == gold
    assert [e.subgoal for e in edits] == errand and all(e.kind == "drop" for e in edits)
    assert validate(compiled, pruned).valid and _judge(pruned).ok


def test_an_idle_appliance_and_a_food_where_no_food_of_its_kind_goes_are_dropped():
    recipe = get_recipe(RECIPE)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN, extra_places=("oven", "toaster"))

    def judge(plan):
        return check_sense(compiled.world, plan, {*recipe.ingredients, *DEFAULT_KITCHEN.names()},
                           recipe.subgoals)

    gold = list(recipe.subgoals)
    surplus = {3: Subgoal(("switch",), "oven", "on", "oven"), 4: Subgoal(("switch",), "oven", "off", "oven"),
               5: Subgoal(("pick-and-place",), "onion", "in", "toaster")}  # then set on the board
    plan = gold[:3] + list(surplus.values()) + gold[3:]
    assert validate(compiled, plan).valid and not judge(plan).ok
    pruned, edits = prune_senseless(compiled, plan, judge)
    assert list(pruned) == gold and [e.subgoal for e in edits] == list(surplus.values())


def test_a_sound_plan_is_left_as_it_is():
    recipe, compiled = _problem()
    assert prune_senseless(compiled, recipe.subgoals, _judge) == (recipe.subgoals, ())


def test_a_step_the_plan_needs_is_never_dropped():
    """The sense check is told (wrongly) that setting the pot on the stove is senseless:
    dropping it would leave the plan invalid, so it stays, and the objection is left to the
    caller."""
    recipe, compiled = _problem()
    plan = list(recipe.subgoals)
    pot = plan.index(Subgoal(("pick-and-place",), "pot", "on", "stove"))

    def objects_to_the_pot(candidate):
        told = SenseReport((Finding(pot, NO_OP, "told so"),))
        return told if candidate == plan else _judge(candidate)

    pruned, edits = prune_senseless(compiled, plan, objects_to_the_pot)
    assert list(pruned) == plan and edits == ()
