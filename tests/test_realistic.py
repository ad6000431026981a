"""The realistic suite's generator, and stand-ins of the same kind only."""

from __future__ import annotations

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.mains import main_ingredients
from domains.cooking.recipes import get_recipe, load_recipes
from domains.cooking.substitutions import ROLES
from hybridplan import realistic as rs
from hybridplan.pipeline import default_resolver, fit_recipe, plan_and_verify
from hybridplan.realistic import realistic_suite
from hybridplan.request import normal_name
from hybridplan.suite import load_suite, run_suite


def test_the_suite_is_the_same_for_a_seed_and_differs_for_another():
    assert realistic_suite(7) == realistic_suite(7)
    assert realistic_suite(7) != realistic_suite(8)
    assert load_suite("realistic") == realistic_suite()


def test_at_least_200_cases_covering_every_family_with_a_reason_each():
    cases = realistic_suite()
    assert len(cases) >= 200
    assert {c.family for c in cases} == set(rs.FAMILIES)
    assert all(c.why for c in cases)
    assert len({c.name for c in cases}) == len(cases)  # a failure names one case


def test_expected_outcomes_follow_the_knowledge_base():
    for case in realistic_suite():
        if case.family in (rs.MISSING, rs.MAIN_MISSING, rs.KITCHEN, rs.CANNOT):
            recipe = get_recipe(case.recipe)
            mains = set(main_ingredients(recipe))
            kept = set(case.ingredients)
            assert case.makeable == (mains <= kept and case.family != rs.CANNOT and not case.kitchen_without)
        if case.family == rs.CANNOT:
            roles = {a for alts in ROLES.get(case.recipe, {}).values() for a in alts}
            kinds = {CATALOGUE[i].kind for i in get_recipe(case.recipe).ingredients}
            assert not roles & kept and not {CATALOGUE[i].kind for i in kept} & kinds
        if case.family == rs.NEAR_TITLE:
            assert case.recipe not in {r.name for r in load_recipes()} and case.resolves_to


def test_loose_names_are_spelt_otherwise_yet_name_the_recipe_ingredients():
    loose = [c for c in realistic_suite() if c.family == rs.LOOSE]
    assert any(name != normal_name(name) for c in loose for name in c.ingredients)
    assert any("hellmann's" in name.lower() for c in loose for name in c.ingredients)


def test_main_ingredients_are_those_the_title_names_or_a_cook_would():
    assert main_ingredients(get_recipe("banana bread")) == ("banana",)
    assert main_ingredients(get_recipe("tomato soup")) == ("crushed tomatoes",)
    assert main_ingredients(get_recipe("omelette")) == ("egg",)
    assert "bread" in main_ingredients(get_recipe("grilled cheese sandwich"))


def test_milk_does_not_stand_in_for_pepper_in_an_omelette():
    fitted = fit_recipe("omelette", ["egg", "milk", "cheese", "butter"], default_resolver())
    stand_ins = fitted.resolution.stand_ins
    assert "milk" not in stand_ins and "butter" not in stand_ins
    assert {"milk", "butter"} <= set(fitted.extras)
    assert "pepper" in fitted.resolution.omitted
    assert "pepper" in fitted.resolution.to_dict()["not_stand_ins"]["milk"]


def test_a_brand_name_stands_in_for_the_ingredient_of_its_kind():
    fitted = fit_recipe("club sandwich", ["bread", "hellmann's mayonnaise", "turkey"], default_resolver())
    assert fitted.resolution.stand_ins == {"hellmann's mayonnaise": "mayonnaise"}


def test_a_sample_runs_end_to_end():
    cases = realistic_suite()
    sample = [next(c for c in cases if c.family == family)
              for family in (rs.MISSING, rs.LOOSE, rs.NEAR_TITLE, rs.KITCHEN, rs.CANNOT)]
    summary = run_suite(sample, plan_and_verify)
    assert all(r.report is not None for r in summary.results), [r.error for r in summary.results]
    by_family = {r.case.family: r for r in summary.results}
    assert by_family[rs.KITCHEN].passed and by_family[rs.CANNOT].passed
    data = summary.to_dict()
    assert set(data["by_family"]) == {rs.MISSING, rs.LOOSE, rs.NEAR_TITLE, rs.KITCHEN, rs.CANNOT}
    assert data["sense_flagged"] == 0
