"""The symbolic validator: gold plans pass; empty plans, unknown objects and broken steps
fail with the step and the reasons the simulator itself gives."""

from __future__ import annotations

from dataclasses import replace

import pytest
from unified_planning.shortcuts import SequentialSimulator

from domains.cooking.catalogue import affordances_of
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.pddl.compile import compile_recipe
from domains.pddl.environment import quiet_environment
from verify.symbolic import validate


@pytest.fixture(scope="module", autouse=True)
def _quiet() -> None:
    quiet_environment()


def test_every_gold_plan_is_valid():
    """With the catalogue's affordances, as plan_and_verify compiles them."""
    invalid = {}
    for recipe in load_recipes():
        verdict = validate(compile_recipe(recipe, DEFAULT_KITCHEN, affordances_of), recipe.subgoals)
        if not verdict.valid:
            invalid[recipe.name] = verdict.reason
        assert verdict.reason is None or not verdict.valid
    assert not invalid


def test_empty_plan_leaves_the_goals_unmet():
    compiled = compile_recipe(get_recipe("banana bread"), DEFAULT_KITCHEN)
    verdict = validate(compiled, [])
    assert not verdict.valid and verdict.failing_step is None
    assert {"at(banana_bread_batter, serving_plate)", "lies(banana_bread_batter, rel_on)"} <= set(
        verdict.unsatisfied_goals)
    assert verdict.reason.startswith("goals not reached")


def test_unknown_object_fails_at_its_step():
    recipe = get_recipe("caprese salad")
    plan = list(recipe.subgoals)
    plan[3] = replace(plan[3], object="unobtainium")
    verdict = validate(compile_recipe(recipe, DEFAULT_KITCHEN), plan)
    assert not verdict.valid
    assert verdict.failing_step == 3
    assert "unobtainium" in verdict.reason
    assert len(verdict.steps) == 3  # the valid prefix, grounded


def test_unsatisfied_conditions_are_the_simulators():
    recipe = get_recipe("banana bread")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    plan = [s for i, s in enumerate(recipe.subgoals) if i != 1]  # the banana never reaches the board
    assert plan[1].actions == ("cut",) and plan[1].object == "banana"
    verdict = validate(compiled, plan)
    assert (verdict.valid, verdict.failing_step) == (False, 1)
    instances = compiled.plan(plan).actions
    with SequentialSimulator(compiled.problem) as simulator:
        state = simulator.apply(simulator.get_initial_state(), instances[0])
        conditions, _ = simulator.get_unsatisfied_conditions(state, instances[1])
    assert verdict.unsatisfied == tuple(str(c) for c in conditions)
    assert any("work_surface" in c and "banana" in c for c in verdict.unsatisfied)
    assert verdict.action == str(instances[1])


def test_a_step_after_the_goal_still_counts():
    """A plan that reaches the goal and then breaks it is not valid."""
    recipe = get_recipe("caprese salad")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    last = recipe.subgoals[-1]
    undo = replace(last, target="cutting board")
    verdict = validate(compiled, [*recipe.subgoals, undo])
    assert not verdict.valid and verdict.failing_step is None
    assert verdict.unsatisfied_goals


def test_a_lid_opens_on_a_container_or_an_appliance_never_on_food():
    from domains.core import Subgoal

    compiled = compile_recipe(get_recipe("banana bread"), DEFAULT_KITCHEN)
    close_oven = Subgoal(("open",), "oven", "closed", "oven")
    open_banana = Subgoal(("open",), "banana", "open", "banana")
    assert validate(compiled, [close_oven]).failing_step is None  # applicable; only goals unmet
    verdict = validate(compiled, [close_oven, open_banana])
    assert verdict.failing_step == 1 and any("item(banana)" in c for c in verdict.unsatisfied)


def test_a_blender_blends_only_when_it_is_on():
    recipe = get_recipe("strawberry smoothie")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    gold = list(recipe.subgoals)
    switch_on = next(i for i, s in enumerate(gold) if s.actions == ("switch",) and s.relation == "on")
    assert validate(compiled, gold).valid
    verdict = validate(compiled, gold[:switch_on] + gold[switch_on + 1:])  # never switched on
    assert verdict.failing_step == switch_on and gold[verdict.failing_step + 1].actions == ("mix",)
    assert any("powered(blender)" in c for c in verdict.unsatisfied)


@pytest.mark.slow
@pytest.mark.foon
def test_every_compiled_foon_gold_sequence_is_valid(foon_dir):
    """The foundation's acceptance: of FOON-111's subgraphs, those that compile (all but the
    two with "sit" and "ferment") have a valid gold sequence."""
    from domains.errors import UnsupportedMotionError
    from domains.foon.format import read_subgraph
    from domains.recipe import Recipe

    compiled = 0
    for path in sorted((foon_dir / "subgraphs").glob("*.txt")):
        recipe = Recipe(path.stem, read_subgraph(path))
        try:
            problem = compile_recipe(recipe, DEFAULT_KITCHEN)
        except UnsupportedMotionError:
            continue
        compiled += 1
        verdict = validate(problem, recipe.subgoals)
        assert verdict.valid, f"{path.stem}: {verdict.reason}"
    assert compiled == 79
