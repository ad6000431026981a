"""plan_and_verify: nothing the validator rejects is ever called verified or repaired.

These tests drive the pipeline with a scripted proposer (gold plans, corrupted on purpose)
so that they test the hybrid's guarantee, not the model's skill; the shipped model is
tested in test_learned_checkpoint.py and test_cli_plan.py.
"""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.errors import InvalidInputError, UnknownNameError
from domains.pddl.compile import compile_recipe
from hybridplan.pipeline import default_resolver, fit_recipe, plan_and_verify
from learned.decode import Candidate
from verify.symbolic import validate

RECIPE = "peanut butter and jelly sandwich"


class ScriptedProposer:
    """Proposes the plans it is given, best first."""

    def __init__(self, *plans) -> None:
        self.plans = plans

    def planned_as(self, recipes):
        return list(recipes)

    def candidates(self, recipe, ingredients, beams=1):
        return [Candidate(tuple(plan), -float(i)) for i, plan in enumerate(self.plans)]


def gold(name: str = RECIPE):
    recipe = get_recipe(name)
    return list(recipe.subgoals), list(recipe.ingredients)


def independent_verdict(name, ingredients, plan):
    """The validator's verdict on the final plan, computed afresh."""
    fitted = fit_recipe(name, ingredients, default_resolver())
    named = {n for s in plan for n in (s.object, s.target)}
    # Extras with no role are unused, as the pipeline compiles them: not in the world.
    compiled = compile_recipe(fitted.recipe, DEFAULT_KITCHEN, fitted.affordances, (),
                              named & set(DEFAULT_KITCHEN.names()))
    return validate(compiled, plan)


def final_plan(report):
    from domains.core import Subgoal

    return [Subgoal.from_dict(step.subgoal) for step in report.steps]


def test_gold_proposal_is_verified():
    plan, ingredients = gold()
    report = plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer(plan))
    assert report.status == "verified"
    assert report.repairs == ()
    assert all(step.valid for step in report.steps)


def test_broken_proposal_is_repaired_and_the_repair_validates():
    plan, ingredients = gold()
    broken = plan[:2] + plan[3:]  # a step a later one needs is gone
    report = plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer(broken))
    assert report.status == "repaired"
    assert report.repairs
    assert independent_verdict(RECIPE, ingredients, final_plan(report)).valid


def test_without_repair_a_broken_proposal_fails_with_the_reason():
    plan, ingredients = gold()
    report = plan_and_verify(RECIPE, ingredients, repair=False, proposer=ScriptedProposer(plan[1:]))
    assert report.status == "failed"
    assert "not applicable" in report.reason or "goals not reached" in report.reason


def test_a_valid_lower_ranked_candidate_wins_over_a_broken_best():
    plan, ingredients = gold()
    report = plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer(plan[::-1], plan))
    assert report.status == "verified"
    assert final_plan(report) == plan


class UnwantedProposer:
    """A proposer the pipeline must not call."""

    def candidates(self, recipe, ingredients, beams=1):
        raise AssertionError("proposed for a request that was already refused")


def test_kitchen_without_what_the_recipe_needs_fails_before_proposing():
    from hybridplan.suite import Case

    _, ingredients = gold()
    kitchen = Case("x", RECIPE, tuple(ingredients), kitchen_without=("knife",)).kitchen()
    report = plan_and_verify(RECIPE, ingredients, kitchen=kitchen, proposer=UnwantedProposer())
    assert report.status == "failed"
    assert "knife" in report.reason
    assert report.candidates == 0
    assert set(report.timings) == {"resolve"}


def test_without_repair_each_candidate_is_validated_once(monkeypatch):
    import hybridplan.pipeline as pipeline

    plan, ingredients = gold()
    plans = []
    real_validate = pipeline.validate
    monkeypatch.setattr(pipeline, "validate", lambda compiled, subgoals: plans.append(tuple(subgoals))
                        or real_validate(compiled, subgoals))
    report = plan_and_verify(RECIPE, ingredients, repair=False, proposer=ScriptedProposer(plan[1:], plan[2:]))
    assert report.status == "failed"
    assert plans == [tuple(plan[1:]), tuple(plan[2:])]


def test_report_serialises_with_the_schema():
    import json
    import xml.etree.ElementTree as ET

    plan, ingredients = gold()
    report = plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer(plan))
    data = json.loads(report.to_json())
    assert data["schema"].startswith("hybridplan.plan_report/")
    assert {"recipe", "ingredients", "status", "steps", "repairs", "timings"} <= set(data)
    step = data["steps"][0]
    assert {"actions", "object", "relation", "target", "pddl", "symbolic", "motion"} <= set(step)
    assert step["symbolic"] == {"valid": True, "unsatisfied": []}
    assert "| # | subgoal |" in report.to_markdown()
    suite = ET.fromstring(report.to_junit_xml())
    assert suite.get("failures") == "0"


@pytest.mark.parametrize("ingredients, message", [
    ([], "empty"),
    (["bread", " "], "blank"),
    (["bread", "bread"], "twice"),
    ([f"thing {i}" for i in range(10_000)], "at most"),
    (["bread", 7], "not a string"),
    ("bread", "list"),
])
def test_bad_ingredient_lists_raise_naming_the_input(ingredients, message):
    with pytest.raises(InvalidInputError, match=message):
        plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer([]))


@pytest.mark.parametrize("recipe", ["", "   ", None])
def test_bad_recipe_names_raise(recipe):
    with pytest.raises(InvalidInputError, match="recipe"):
        plan_and_verify(recipe, ["bread"], proposer=ScriptedProposer([]))


def test_a_recipe_nothing_resembles_is_an_unknown_name():
    with pytest.raises(UnknownNameError, match="resembles"):
        plan_and_verify("quarterly tax filing", ["bread"], proposer=ScriptedProposer([]))


def test_an_unknown_recipe_uses_the_nearest_template():
    plan, ingredients = gold("chocolate brownie")
    report = plan_and_verify("fudgy chocolate brownies", ingredients, proposer=ScriptedProposer(plan))
    assert report.resolved["recipe"]["name"] == "chocolate brownie"
    assert report.ok


def test_the_resolution_is_a_record_that_reports_only_what_was_matched():
    _, ingredients = gold()
    exact = fit_recipe(RECIPE, ingredients, default_resolver()).resolution
    assert exact.recipe is None and exact.to_dict() == {}
    others = [i for i in ingredients if i != "bread"] + ["baguette"]
    fitted = fit_recipe("peanut butter jelly sandwiches", others, default_resolver())
    data = fitted.resolution.to_dict()
    assert data["recipe"]["name"] == RECIPE
    assert list(data) == ["recipe", "stand_ins"]  # in the order the report has always had them
    assert data["stand_ins"] == {"baguette": "bread"}


def corrupt(plan, data):
    """Drop, swap and replace steps of a gold plan at random."""
    plan = list(plan)
    for _ in range(data.draw(st.integers(1, 3))):
        kind = data.draw(st.sampled_from(["drop", "swap", "replace"]))
        i = data.draw(st.integers(0, len(plan) - 1))
        if kind == "drop" and len(plan) > 1:
            del plan[i]
        elif kind == "swap" and i + 1 < len(plan):
            plan[i], plan[i + 1] = plan[i + 1], plan[i]
        elif kind == "replace":
            plan[i] = dataclasses.replace(plan[i], object=data.draw(st.sampled_from(
                ["mango", "plate", "unicorn", plan[-1].object])))
    return plan


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_property_never_verified_or_repaired_unless_the_validator_accepts(data):
    plan, ingredients = gold()
    extra = data.draw(st.lists(st.sampled_from(["lemon", "honey", "banana", "walnut"]),
                               max_size=2, unique=True))
    dropped = data.draw(st.lists(st.sampled_from(ingredients), max_size=1, unique=True))
    given_ingredients = ([i for i in ingredients if i not in dropped]
                         + [e for e in extra if e not in ingredients])
    report = plan_and_verify(RECIPE, given_ingredients, proposer=ScriptedProposer(corrupt(plan, data)),
                             time_limit=15)
    if report.status in ("verified", "repaired"):
        assert independent_verdict(RECIPE, given_ingredients, final_plan(report)).valid
    else:
        assert report.reason


class WidthRecorder(ScriptedProposer):
    """A scripted proposer that records the beam widths it is asked for: the greedy
    proposal is `greedy`, a beam search gives `plans`."""

    def __init__(self, greedy, *plans) -> None:
        super().__init__(*plans)
        self.greedy, self.widths = greedy, []

    def candidates(self, recipe, ingredients, beams=1):
        self.widths.append(beams)
        return [Candidate(tuple(self.greedy), 0.0)] if beams == 1 else super().candidates(recipe, ingredients)


def test_the_beams_are_searched_only_when_the_greedy_proposal_does_not_verify():
    plan, ingredients = gold()
    verified = WidthRecorder(plan, plan[1:])
    assert plan_and_verify(RECIPE, ingredients, beams=3, proposer=verified).status == "verified"
    assert verified.widths == [1]
    searched = WidthRecorder(plan[1:], plan[1:], plan)  # the greedy plan again, then a good one
    report = plan_and_verify(RECIPE, ingredients, beams=3, proposer=searched)
    assert searched.widths == [1, 3] and report.status == "verified" and final_plan(report) == plan
    assert report.candidates == 2


class AskedAs(ScriptedProposer):
    """A scripted proposer that asks every recipe as `known`, as one never trained on is."""

    def __init__(self, known, *plans) -> None:
        super().__init__(*plans)
        self.known = known

    def planned_as(self, recipes):
        return [self.known for _ in recipes]

    def candidates(self, recipe, ingredients, beams=1):
        self.asked = recipe
        return super().candidates(recipe, ingredients, beams)


def test_the_report_says_which_known_recipe_an_unknown_one_was_proposed_as():
    plan, ingredients = gold()
    proposer = AskedAs("tomato soup", plan)
    asked = plan_and_verify(RECIPE, ingredients, proposer=proposer)
    assert asked.resolved["proposed_as"] == "tomato soup" and asked.status == "verified"
    # proposed by its own name: the proposer asks it as the known one, and recalls its line
    # memory's lines by the request's own title (learned/line_memory.py)
    assert proposer.asked == RECIPE
    plain = plan_and_verify(RECIPE, ingredients, proposer=ScriptedProposer(plan))
    assert "proposed_as" not in plain.resolved
