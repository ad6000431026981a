"""Compilation of recipes into unified-planning problems: every project recipe compiles,
each physical container is its own object, unsupported motions are named, the problem's
initial state and goal are the world's, and the PDDL export reads back."""

from __future__ import annotations

import pytest
from unified_planning.io import PDDLReader
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.errors import InvalidInputError, UnsupportedMotionError
from domains.foon.format import parse_subgraph
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.environment import quiet_environment
from domains.pddl.writer import DOMAIN_FILE, PROBLEM_FILE, pddl_names, write_pddl
from domains.recipe import Recipe
from foon_samples import TWO_SHAKERS


def handmade(text: str, name: str = "handmade") -> Recipe:
    return Recipe(name, parse_subgraph(text, source=f"<{name}>", name=name))


def compiled_of(name: str) -> CompiledProblem:
    return compile_recipe(get_recipe(name), DEFAULT_KITCHEN)


@pytest.fixture(scope="module")
def all_compiled() -> list[CompiledProblem]:
    quiet_environment()
    return [compile_recipe(recipe, DEFAULT_KITCHEN) for recipe in load_recipes()]


def test_every_project_recipe_compiles(all_compiled):
    assert len(all_compiled) == len(load_recipes()) >= 25
    for compiled in all_compiled:
        assert compiled.problem.goals, compiled.world.name
        plan = compiled.plan(get_recipe(compiled.world.name).subgoals)
        assert len(plan.actions) == len(get_recipe(compiled.world.name).subgoals)


def test_two_shakers_are_two_objects():
    compiled = compile_recipe(handmade(TWO_SHAKERS), DEFAULT_KITCHEN)
    world = compiled.world
    salt_shaker, pepper_shaker = world.locations["salt"][1], world.locations["pepper"][1]
    assert salt_shaker != pepper_shaker
    assert {salt_shaker, pepper_shaker} == {n for n in world.kinds if n.startswith("shaker")}
    assert compiled.objects[salt_shaker] is not compiled.objects[pepper_shaker]
    assert compiled.objects[salt_shaker].name != compiled.objects[pepper_shaker].name
    assert "shaker" not in world.kinds  # the label names no third, shared shaker


def test_unsupported_motion_is_named():
    text = TWO_SHAKERS.replace("M\tsprinkle\t<Assumed>", "M\tlevitate\t<Assumed>", 1)
    with pytest.raises(UnsupportedMotionError, match="levitate") as caught:
        compile_recipe(handmade(text, "floating salt"), DEFAULT_KITCHEN)
    assert caught.value.motion == "levitate"
    assert "floating salt" in str(caught.value)


def initially(compiled: CompiledProblem, expression) -> bool:
    """An initial value without expanding every grounding (`initial_values` is slow)."""
    problem = compiled.problem
    value = problem.explicit_initial_values.get(expression)
    if value is None:
        value = problem.fluents_defaults[expression.fluent()]
    return value.bool_constant_value()


def test_initial_state_is_the_worlds(all_compiled):
    for compiled in all_compiled:
        v, obj, world = compiled.vocabulary, compiled.objects, compiled.world
        for thing, (relation, place) in world.locations.items():
            assert initially(compiled, v.at(obj[thing], obj[place])), thing
            assert initially(compiled, v.lies(obj[thing], v.relations[relation])), thing
        for appliance in (n for n, kind in world.kinds.items() if kind == "appliance"):
            assert initially(compiled, v.powered(obj[appliance])) == (appliance in world.powered)
        for thing in world.kinds:
            assert initially(compiled, v.closed(obj[thing])) == (thing in world.closed)
            assert initially(compiled, v.exists(obj[thing])) == (thing not in world.products)


def test_initial_state_spot_checks():
    pudding = compiled_of("banana pudding")
    v, obj = pudding.vocabulary, pudding.objects
    initial = pudding.problem.initial_values
    mix_box = pudding.world.locations["vanilla pudding mix"][1]
    assert mix_box.startswith("box#") and mix_box in pudding.world.closed
    assert initial[v.closed(obj[mix_box])].is_true()
    assert initial[v.at(obj["banana"], obj["basket"])].is_true()
    assert initial[v.lies(obj["banana"], v.relations["in"])].is_true()
    assert initial[v.at(obj["banana"], obj["cutting board"])].is_false()
    assert initial[v.exists(obj["pudding cream"])].is_false()  # made by the recipe
    bread = compiled_of("banana bread")
    assert initial_is(bread, bread.vocabulary.powered, "oven", False)
    assert initial_is(bread, bread.vocabulary.heat_source, "oven", True)
    assert initial_is(bread, bread.vocabulary.work_surface, "cutting board", True)


def initial_is(compiled: CompiledProblem, fluent, name: str, value: bool) -> bool:
    return compiled.problem.initial_values[fluent(compiled.objects[name])].bool_constant_value() is value


def test_goal_is_the_worlds(all_compiled):
    for compiled in all_compiled:
        v, obj, world = compiled.vocabulary, compiled.objects, compiled.world
        goals = set(compiled.problem.goals)
        for thing, (relation, place) in world.goal_locations.items():
            assert v.at(obj[thing], obj[place]) in goals, thing
            assert v.lies(obj[thing], v.relations[relation]) in goals, thing
        for thing, state in world.goal_states:
            assert v.has(obj[thing], v.states[state]) in goals, (thing, state)
    bread = compiled_of("banana bread")
    assert bread.world.goal_locations["banana bread batter"] == ("on", "serving plate")


def test_pddl_export_reads_back(tmp_path):
    quiet_environment()
    recipe = get_recipe("caprese salad")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    domain, problem = write_pddl(compiled, tmp_path / "out")
    assert (domain.name, problem.name) == (DOMAIN_FILE, PROBLEM_FILE)
    assert not [p for p in domain.parent.iterdir() if p.suffix == ".tmp"]
    parsed = PDDLReader().parse_problem(str(domain), str(problem))
    names = pddl_names(compiled)
    assert {names[o.name] for o in parsed.all_objects} == (
        set(compiled.world.kinds) | {o.name for o in compiled.problem.all_objects
                                     if o.name not in compiled.names})
    assert {names[a.name] for a in parsed.actions} == {"+".join(s) for s in compiled.actions}
    assert names["exists_"] == "exists"  # PDDL's keyword, renamed by the writer
    shaker = next(o.name for o in parsed.all_objects if o.name.startswith("shaker"))
    assert names[shaker].startswith("shaker#")
    # The gold plan, spelt in the parsed problem's names, is still valid there.
    gold = compiled.plan(recipe.subgoals)
    spelt = [ActionInstance(parsed.action(a.action.name),
                            tuple(parsed.object(p.object().name) for p in a.actual_parameters))
             for a in gold.actions]
    with PlanValidator(problem_kind=parsed.kind, name="sequential_plan_validator") as validator:
        assert validator.validate(parsed, SequentialPlan(spelt)).status.name == "VALID"
        assert validator.validate(parsed, SequentialPlan(spelt[1:])).status.name == "INVALID"


def test_write_pddl_refuses_a_file_as_folder(tmp_path):
    blocker = tmp_path / "taken"
    blocker.write_text("")
    with pytest.raises(InvalidInputError, match="taken"):
        write_pddl(compiled_of("caprese salad"), blocker)


def test_a_relation_of_the_wrong_sort_does_not_ground():
    """An action takes relations of one sort (opening takes a lid's open or closed): a
    subgoal that gives it another is a step that cannot be taken, reported with the
    reason, never a type error from the planning library (a learned recipe's proposal
    once raised one)."""
    from domains.core import Subgoal
    from verify.symbolic import validate

    compiled = compile_recipe(get_recipe("banana bread"), DEFAULT_KITCHEN)
    wrong = Subgoal(("open",), "oven", "in", "oven")
    assert compiled.ground(wrong).action is None
    verdict = validate(compiled, [wrong])
    assert not verdict.valid and "relation 'in' does not fit open" in verdict.reason
