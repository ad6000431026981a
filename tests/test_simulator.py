"""The expanding simulator is unified-planning's own in every answer: the same state after
every step of every gold plan, and the same verdict, failing step and unmet conditions on
plans broken on purpose. Only its speed may differ."""

from __future__ import annotations

from dataclasses import replace

import pytest
from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.shortcuts import PlanValidator

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.environment import quiet_environment
from domains.pddl.simulator import ExpandingSimulator
from verify.symbolic import validate


@pytest.fixture(scope="module", autouse=True)
def _quiet() -> None:
    quiet_environment()


def _true_facts(facts, state) -> frozenset[str]:
    return frozenset(str(f) for f in facts if state.get_value(f).is_true())


def _stock(compiled: CompiledProblem) -> CompiledProblem:
    """The same problem validated by the stock simulator."""
    stock = replace(compiled)
    stock._simulator = UPSequentialSimulator(compiled.problem)
    stock._compact = (None,)  # walked in the simulator, not on compact states
    return stock


@pytest.mark.parametrize("name", ["chicken noodle soup", "banana bread", "omelette"])
def test_every_state_of_a_gold_plan_is_the_stock_simulators(name):
    compiled = compile_recipe(get_recipe(name), DEFAULT_KITCHEN)
    ours, stock = ExpandingSimulator(compiled.problem), UPSequentialSimulator(compiled.problem)
    facts = list(compiled.problem.initial_values)  # every ground fact of the problem
    mine, theirs = ours.get_initial_state(), stock.get_initial_state()
    for instance in compiled.plan(get_recipe(name).subgoals).actions:
        mine, theirs = ours.apply(mine, instance), stock.apply(theirs, instance)
        assert mine is not None and theirs is not None
        assert _true_facts(facts, mine) == _true_facts(facts, theirs), str(instance)


def test_grounded_actions_carry_no_universal_effect():
    compiled = compile_recipe(get_recipe("omelette"), DEFAULT_KITCHEN)
    simulator = ExpandingSimulator(compiled.problem)
    move = next(a for a in compiled.plan(get_recipe("omelette").subgoals).actions
                if a.action.name == "pick_and_place")
    lifted = [e for e in move.action.effects if e.is_forall()]
    grounded = simulator._ground_action(move.action, move.actual_parameters)
    assert lifted and not any(e.is_forall() for e in grounded.effects)
    things = len(list(compiled.problem.objects(lifted[0].forall[0].type)))
    leaves = [e for e in grounded.effects if e.fluent.fluent().name == "at" and e.value.is_false()]
    assert len(leaves) == things  # "leave every place": one delete per thing of the world


@pytest.mark.slow
def test_every_recipe_final_state_is_the_stock_simulators():
    for recipe in load_recipes():
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        ours, stock = ExpandingSimulator(compiled.problem), UPSequentialSimulator(compiled.problem)
        mine, theirs = ours.get_initial_state(), stock.get_initial_state()
        for instance in compiled.plan(recipe.subgoals).actions:
            mine, theirs = ours.apply(mine, instance), stock.apply(theirs, instance)
        facts = list(compiled.problem.initial_values)
        assert _true_facts(facts, mine) == _true_facts(facts, theirs), recipe.name


def _broken_plans(subgoals):
    """Each of the first steps deleted, and each of the first neighbours swapped."""
    plan = list(subgoals)
    for i in range(min(6, len(plan))):
        yield plan[:i] + plan[i + 1:]
    for i in range(min(6, len(plan) - 1)):
        yield plan[:i] + [plan[i + 1], plan[i]] + plan[i + 2:]


@pytest.mark.parametrize("name", ["banana bread", "caprese salad", "fried rice", "hot chocolate"])
def test_verdicts_on_broken_plans_are_the_stock_simulators(name):
    recipe = get_recipe(name)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    stock = _stock(compiled)
    failures = 0
    for plan in _broken_plans(recipe.subgoals):
        verdict = validate(compiled, plan)
        assert verdict == validate(stock, plan)
        failures += not verdict.valid
    assert failures >= 4  # the comparison covered rejected plans, not only accepted ones


@pytest.mark.parametrize("name", ["banana bread", "chicken noodle soup", "strawberry smoothie"])
def test_validity_is_unified_plannings_plan_validators(name):
    """unified-planning's sequential plan validator, on the problem as compiled, agrees with
    `validate` on the gold plan and on plans with a step dropped."""
    recipe = get_recipe(name)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    steps = len(recipe.subgoals)
    verdicts = set()
    with PlanValidator(problem_kind=compiled.problem.kind, name="sequential_plan_validator") as validator:
        for dropped in (None, 0, steps // 2, steps - 1):
            plan = [s for i, s in enumerate(recipe.subgoals) if i != dropped]
            theirs = validator.validate(compiled.problem, compiled.plan(plan)).status.name == "VALID"
            assert validate(compiled, plan).valid == theirs, (dropped, theirs)
            verdicts.add(theirs)
    assert verdicts == {True, False}  # both answers were compared
