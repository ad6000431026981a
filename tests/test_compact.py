"""The compact states (domains/pddl/compact.py) against unified-planning's own simulator:
the same true facts after every step of every project recipe's gold plan, and the same
verdict (valid or not, failing step, its action, its unmet preconditions, the unmet goals)
on the gold plans and on plans broken on purpose: a step removed, two swapped, a wrong
object."""

from __future__ import annotations

from dataclasses import replace

import pytest
from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.model import Fluent
from unified_planning.shortcuts import IntType

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import load_recipes
from domains.core import Subgoal
from domains.pddl.compact import CompactProblem, compact_problem
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.environment import quiet_environment
from verify.symbolic import _walk_simulator, validate

RECIPES = load_recipes()


@pytest.fixture(scope="module", autouse=True)
def _quiet() -> None:
    quiet_environment()


@pytest.fixture(scope="module")
def compiled() -> dict[str, CompiledProblem]:
    return {recipe.name: compile_recipe(recipe, DEFAULT_KITCHEN) for recipe in RECIPES}


def _simulator_verdict(compiled: CompiledProblem, plan: list[Subgoal], stock: bool = False):
    """`validate` as it walks a plan in unified-planning's simulator, with no compact states:
    the problem's own ExpandingSimulator (held to the stock one by tests/test_simulator.py),
    or with `stock` a fresh stock simulator."""
    walked = replace(compiled)
    walked._simulator = UPSequentialSimulator(compiled.problem) if stock else compiled.simulator()
    walked._compact = (None,)
    return validate(walked, plan)


def _broken(plan: list[Subgoal], objects: list[str], every: int = 1) -> list[list[Subgoal]]:
    """Plans broken on purpose: a step removed, two neighbours swapped, and a step's object
    replaced by another object of the recipe (the first that differs), at every `every`-th
    step."""
    at = range(0, len(plan), every)
    broken = [plan[:i] + plan[i + 1:] for i in at]
    broken += [plan[:i] + [plan[i + 1], plan[i]] + plan[i + 2:] for i in at if i + 1 < len(plan)]
    for i in at:
        step = plan[i]
        other = next((o for o in objects if o not in (step.object, step.target)), None)
        if other is not None:
            broken.append(plan[:i] + [replace(step, object=other)] + plan[i + 1:])
    return broken


def test_every_problem_has_a_compact_form(compiled):
    assert all(isinstance(c.compact(), CompactProblem) for c in compiled.values())


@pytest.mark.parametrize("recipe", RECIPES, ids=lambda r: r.name)
def test_every_state_of_a_gold_plan_is_the_stock_simulators(recipe, compiled):
    problem = compiled[recipe.name]
    compact, stock = problem.compact(), UPSequentialSimulator(problem.problem)
    facts = list(problem.problem.initial_values)

    def same(mine, theirs) -> bool:
        true = {str(f) for f in facts if theirs.get_value(f).is_true()}
        return {str(f) for f in compact.true_facts(mine)} == true

    mine, theirs = compact.initial, stock.get_initial_state()
    assert same(mine, theirs)
    for instance in problem.plan(recipe.subgoals).actions:
        action = compact.action(instance)
        assert action is not None and not action.unmet(mine)
        mine, theirs = action.apply(mine), stock.apply(theirs, instance)
        assert theirs is not None and same(mine, theirs), str(instance)
    assert not compact.unmet_goals(mine) and not stock.get_unsatisfied_goals(theirs)


@pytest.mark.parametrize("recipe", RECIPES, ids=lambda r: r.name)
def test_verdicts_on_gold_and_broken_plans_are_the_simulators(recipe, compiled):
    problem = compiled[recipe.name]
    gold = list(recipe.subgoals)
    objects = sorted({n for s in gold for n in (s.object, s.target)})
    rejected = 0
    for plan in [gold] + _broken(gold, objects, every=2):
        verdict, reference = validate(problem, plan), _simulator_verdict(problem, plan)
        assert verdict == reference and verdict.steps == reference.steps, plan
        rejected += not verdict.valid
    assert validate(problem, gold).valid
    assert rejected >= len(gold) // 2  # the comparison covered many rejected plans, not only accepted ones


@pytest.mark.parametrize("name", ["banana bread", "chicken noodle soup", "fried rice"])
def test_verdicts_on_broken_plans_are_the_stock_simulators(name, compiled):
    problem = compiled[name]
    gold = list(next(r for r in RECIPES if r.name == name).subgoals)
    objects = sorted({n for s in gold for n in (s.object, s.target)})
    plans = [gold] + _broken(gold, objects, every=4)
    for plan in plans:
        verdict, stock = validate(problem, plan), _simulator_verdict(problem, plan, stock=True)
        assert verdict == stock and verdict.steps == stock.steps, plan
    assert sum(not validate(problem, p).valid for p in plans) >= len(plans) // 2


def test_a_plan_is_judged_on_compact_states_and_the_simulator_alike():
    """The compact walk itself (not a fallback) gives the simulator's verdict, with unmet
    preconditions named, on a plan that fails midway and one that misses the goal."""
    recipe = next(r for r in RECIPES if r.name == "banana bread")
    problem = compile_recipe(recipe, DEFAULT_KITCHEN)
    gold = list(recipe.subgoals)
    for plan in (gold[1:], gold[:-1]):
        verdict = validate(problem, plan)
        assert not verdict.valid and (verdict.unsatisfied or verdict.unsatisfied_goals)
        assert verdict == _walk_simulator(problem, [problem.ground(s).action for s in plan])


def test_a_problem_outside_the_form_has_none():
    """A numeric fluent has no bit: the compact form declines and the simulator walks."""
    recipe = next(r for r in RECIPES if r.name == "omelette")
    problem = compile_recipe(recipe, DEFAULT_KITCHEN)
    numeric = problem.problem.clone()
    numeric.add_fluent(Fluent("count", IntType(0, 9)), default_initial_value=0)
    assert compact_problem(numeric, problem.simulator()) is None
