"""Repair: every edit is recorded, the result validates, and Fast Downward fills in what the
recipe's own steps cannot."""

from __future__ import annotations

import pytest

from domains.cooking.catalogue import affordances_of
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.core import Subgoal
from domains.pddl.compile import compile_recipe
from verify.repair import RepairOptions, repair_plan
from verify.symbolic import validate


def compiled_gold(name: str):
    recipe = get_recipe(name)
    return compile_recipe(recipe, DEFAULT_KITCHEN, affordances_of), list(recipe.subgoals)


def test_a_valid_plan_needs_no_edit():
    compiled, gold = compiled_gold("caprese salad")
    result = repair_plan(compiled, gold, gold)
    assert result.edits == () and list(result.subgoals) == gold


def test_a_missing_step_is_inserted_from_the_recipe():
    compiled, gold = compiled_gold("caprese salad")
    broken = gold[1:]
    assert not validate(compiled, broken).valid
    result = repair_plan(compiled, broken, gold)
    assert validate(compiled, result.subgoals).valid
    assert result.edits[0].kind == "insert" and result.edits[0].subgoal == gold[0]


def test_an_impossible_step_is_dropped_with_its_reason():
    compiled, gold = compiled_gold("caprese salad")
    impossible = gold[:2] + [gold[-1].__class__(("heat",), gold[0].object, "on", "serving plate")] + gold[2:]
    result = repair_plan(compiled, impossible, gold)
    drops = [e for e in result.edits if e.kind == "drop"]
    assert drops and "not applicable" in drops[0].reason
    assert validate(compiled, result.subgoals).valid


def test_the_edit_budget_stops_repair():
    compiled, gold = compiled_gold("caprese salad")
    result = repair_plan(compiled, [], gold, RepairOptions(max_edits=2))
    assert result.exhausted and "edit budget" in result.exhausted
    assert len(result.edits) == 2


@pytest.mark.slow
def test_fast_downward_completes_what_the_suggestions_cannot():
    compiled, gold = compiled_gold("caprese salad")
    result = repair_plan(compiled, gold[:3], (), RepairOptions(time_limit=120, planner_seconds=90))
    assert any("Fast Downward" in e.reason for e in result.edits)
    assert validate(compiled, result.subgoals).valid


def test_a_step_proposed_too_early_waits_for_the_plans_own_step():
    """Cutting the tomato before it is on the board: the plan puts it there next, so the cut
    moves after that step rather than repair putting the tomato there twice."""
    compiled, gold = compiled_gold("caprese salad")
    early = [gold[1], gold[0]] + gold[2:]
    assert not validate(compiled, early).valid
    result = repair_plan(compiled, early, gold)
    assert list(result.subgoals) == gold
    assert [(e.kind, e.step, e.subgoal) for e in result.edits] == [("move", 1, gold[1])]


def test_a_waiting_step_that_changes_nothing_by_then_is_dropped():
    """Moving the brownie batter into the mixing bowl before it is mixed there (the paper's
    example proposes this): once mixed, it is in the bowl, so the move is dropped, not the
    mix done twice (the validator refuses a move to where a thing already lies)."""
    compiled, gold = compiled_gold("chocolate brownie")
    mix = next(i for i, s in enumerate(gold) if s.actions == ("mix",))
    batter = gold[mix].object
    move = Subgoal(("pick-and-place",), batter, "in", gold[mix].target)
    early = gold[:mix] + [move] + gold[mix:]
    assert not validate(compiled, early).valid
    result = repair_plan(compiled, early, gold)
    assert list(result.subgoals) == gold
    [edit] = result.edits
    assert edit.kind == "drop" and edit.subgoal == move
