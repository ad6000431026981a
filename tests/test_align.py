"""Repair by alignment: the recipe's own steps, reached from a plan by the fewest edits."""

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.pddl.compile import compile_recipe
from verify.align import align_to_suggestions


def _replay(plan, edits):
    """Apply the edits in order to a copy of `plan`, as their indices say."""
    steps = list(plan)
    for edit in edits:
        if edit.kind == "drop":
            assert steps[edit.step] == edit.subgoal
            del steps[edit.step]
        elif edit.kind == "insert":
            steps.insert(edit.step, edit.subgoal)
        else:
            steps[edit.step] = edit.subgoal
    return steps


def test_a_plan_with_a_step_swapped_out_and_one_missing_is_mended_in_two_edits():
    recipe = get_recipe("omelette")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    gold = list(recipe.subgoals)
    wrong = gold[5].__class__(gold[5].actions, gold[5].object, gold[5].relation, "plate")
    plan = gold[:5] + [wrong] + gold[6:12] + gold[13:]
    result = align_to_suggestions(compiled, plan, gold)
    assert result.verdict.valid and list(result.subgoals) == gold
    assert [e.kind for e in result.edits] == ["replace", "insert"]
    assert _replay(plan, result.edits) == gold


def test_the_gold_plan_needs_no_edit_and_the_empty_plan_one_insert_a_step():
    recipe = get_recipe("mango lassi")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    assert align_to_suggestions(compiled, recipe.subgoals, recipe.subgoals).edits == ()
    result = align_to_suggestions(compiled, [], recipe.subgoals)
    assert len(result.edits) == len(recipe.subgoals) and {e.kind for e in result.edits} == {"insert"}
    assert _replay([], result.edits) == list(recipe.subgoals)
