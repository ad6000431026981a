"""The planner's reduced problem (verify/reduce.py): what it leaves out, that it keeps what
the gold plans use, and that Fast Downward's plans on it validate on the full problem."""

from __future__ import annotations

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.foon.format import parse_subgraph
from domains.pddl.compile import compile_recipe
from domains.pddl.environment import quiet_environment
from domains.recipe import Recipe
from tests.test_planner import SLICED_TOMATO
from verify import planner
from verify.planner import SymbolicOptions, plan_symbolic, planning_problem
from verify.reduce import TAKES, reduce_problem
from verify.symbolic import validate


@pytest.fixture(scope="module")
def compiled():
    quiet_environment()
    recipe = Recipe("sliced tomato", parse_subgraph(SLICED_TOMATO, name="sliced tomato"))
    return compile_recipe(recipe, DEFAULT_KITCHEN)


def _takes(reduced) -> set[tuple[str, str]]:
    return {(a.args[0].object().name, a.args[1].object().name)
            for a, value in reduced.problem.explicit_initial_values.items()
            if a.fluent().name == TAKES and value.is_true()}


def test_tools_nothing_lies_in_are_left_out_and_sources_take_nothing(compiled):
    reduced = reduce_problem(compiled, planning_problem(compiled))
    names = {o.name for o in reduced.problem.all_objects}
    full = {o.name for o in compiled.problem.all_objects}
    assert {"whisk", "ladle", "knife"} <= full - names  # tools: facts of the kitchen, no places
    assert {"tomato", "basket", "cutting_board", "table"} <= names
    takes = _takes(reduced)
    assert not any(place == "basket" for place, _ in takes)  # the tomato's basket is a source
    assert ("cutting_board", "rel_on") in takes and ("cutting_board", "rel_in") not in takes
    assert reduce_problem(compiled, planning_problem(compiled), sources=True) is not None


def test_a_reduced_plan_maps_back_and_validates_on_the_full_problem(compiled):
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=30))
    assert result.solved, result.reason
    assert validate(compiled, result.subgoals).valid
    assert any(s.actions == ("cut",) and s.target == "cutting board" for s in result.subgoals)


def test_a_goal_of_a_thing_back_in_its_source_is_planned(compiled):
    """The tomato cut and back in its basket: planned, ending there. (Its first reduced
    problem solves it: this goal does not reach the try with sources.)"""
    v, obj = compiled.vocabulary, compiled.objects
    goals = [v.at(obj["tomato"], obj["basket"]), v.has(obj["tomato"], v.states["cut"])]
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=60), goals=goals)
    assert result.solved, result.reason
    assert result.subgoals[-1].target == "basket"


def test_a_solved_reduced_problem_builds_no_second_one(compiled, monkeypatch):
    asked: list[bool] = []

    def recording(compiled, problem, sources=False):
        asked.append(sources)
        return reduce_problem(compiled, problem, sources)
    monkeypatch.setattr(planner, "reduce_problem", recording)
    assert plan_symbolic(compiled, SymbolicOptions(time_limit=30)).solved
    assert asked == [False]


def test_an_unsolvable_first_reduction_falls_back_to_the_one_with_sources(compiled, monkeypatch):
    """Where the first reduced problem has no plan, the try that also moves things into
    sources is built and planned, and its plan maps back and validates on the full problem."""
    asked: list[bool] = []
    runs: list[object] = []
    real_run = planner._run_in_child

    def recording(compiled, problem, sources=False):
        asked.append(sources)
        return reduce_problem(compiled, problem, sources)

    def first_finds_none(problem, options):
        runs.append(problem)
        if len(runs) == 1:
            return planner.UNSOLVABLE, [], "no plan (forced)", {}
        return real_run(problem, options)
    monkeypatch.setattr(planner, "reduce_problem", recording)
    monkeypatch.setattr(planner, "_run_in_child", first_finds_none)
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=60))
    assert asked == [False, True] and len(runs) == 2  # solved on the second try: the full problem is not run
    assert result.solved, result.reason
    assert validate(compiled, result.subgoals).valid


def test_a_goal_no_step_can_change_is_left_to_the_full_problem(compiled):
    v, obj = compiled.vocabulary, compiled.objects
    assert reduce_problem(compiled, planning_problem(compiled, goals=[v.item(obj["basket"])])) is None
    unreachable = plan_symbolic(compiled, SymbolicOptions(time_limit=30), goals=[v.item(obj["basket"])])
    assert unreachable.status == "unsolvable"


@pytest.mark.parametrize("name", ["caprese salad", "club sandwich", "scrambled eggs"])
def test_the_reduction_keeps_every_object_and_way_the_gold_plan_uses(name):
    recipe = get_recipe(name)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    reduced = reduce_problem(compiled, planning_problem(compiled))
    names = {o.name for o in reduced.problem.all_objects}
    takes = _takes(reduced)
    for step in compiled.plan(recipe.subgoals).actions:
        x, t, r = (p.object().name for p in step.actual_parameters)
        assert {x, t} <= names, step
        if r in ("rel_in", "rel_on") and step.action.name not in ("open", "switch"):
            assert (t, r) in takes, step


@pytest.mark.slow
def test_every_project_plan_from_the_reduced_problem_validates():
    """For every project recipe where Fast Downward finds a plan within 60 s, the plan
    (found on the reduced problem and mapped back) validates on the full problem."""
    solved = 0
    for recipe in load_recipes():
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        result = plan_symbolic(compiled, SymbolicOptions(time_limit=60))
        if result.solved:
            solved += 1
            verdict = validate(compiled, result.subgoals)
            assert verdict.valid, (recipe.name, verdict.reason)
    assert solved >= 20
