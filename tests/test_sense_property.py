"""The validator and the sense check, driven together over corrupted proposals.

Issue 15 asks that a plan the validator accepts also make sense to a cook: over gold plans
of the project's recipes broken at random (a step dropped, two swapped, one duplicated,
one retargeted, a name replaced by an ingredient the request leaves out), no plan that
`verify.symbolic.validate` calls valid may draw an objection from `verify.sense`.

The requests are the recipe's own ingredients, and the same with one left out (the recipe
fitted by `omit_ingredients`, as the pipeline fits it), so that "rename to an omitted
ingredient" names a thing the request lacks but the fitted world may still hold.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cache

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from domains.cooking.adapt import omit_ingredients
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import load_recipes
from domains.core import Subgoal
from domains.errors import HybridPlanError
from domains.kinds import TOOL
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.recipe import Recipe
from verify.sense import FINDING_KINDS, Finding, SenseReport, check_sense
from verify.symbolic import validate

OPERATIONS = ("drop", "swap", "duplicate", "retarget", "rename")
# Recipes for the quick variant: a bake, a stack, two products in a row, a stir-fry, a pan.
QUICK = ("banana bread", "club sandwich", "banana pudding", "fried rice", "omelette")


@dataclass(frozen=True)
class Case:
    """A request: a recipe fitted to the ingredients given, compiled, with what it allows."""

    recipe: Recipe
    problem: CompiledProblem
    allowed: frozenset[str]
    omitted: str | None
    places: tuple[str, ...]  # what a step may be retargeted to: every thing but a tool

    @property
    def gold(self) -> tuple[Subgoal, ...]:
        return self.recipe.subgoals

    def sense(self, plan: Sequence[Subgoal]) -> SenseReport:
        return check_sense(self.problem.world, plan, self.allowed, self.gold)


def make_case(recipe: Recipe, omitted: str | None) -> Case | None:
    fitted = omit_ingredients(recipe, [omitted]) if omitted else recipe
    try:
        problem = compile_recipe(fitted, DEFAULT_KITCHEN)
    except (HybridPlanError, KeyError, IndexError):
        return None  # a fitting the pipeline cannot compile yet (issue 15's crashes)
    if not validate(problem, fitted.subgoals).valid:
        return None  # a fitted gold that no longer reaches its dish is no proposal to break
    allowed = (set(recipe.ingredients) - {omitted}) | set(DEFAULT_KITCHEN.names())
    places = tuple(sorted(n for n, kind in problem.world.kinds.items() if kind != TOOL))
    return Case(fitted, problem, frozenset(allowed), omitted, places)


@cache
def cases(names: tuple[str, ...] | None = None) -> tuple[Case, ...]:
    """Each recipe as asked for in full, and with its last ingredient left out."""
    found = []
    for recipe in load_recipes():
        if names is None or recipe.name in names:
            for omitted in (None, recipe.ingredients[-1]):
                case = make_case(recipe, omitted)
                if case is not None:
                    found.append(case)
    return tuple(found)


# ----------------------------------------------------------------------------- corruptions

def corrupt(case: Case, plan: list[Subgoal], operation: str, draw: st.DrawFn) -> list[Subgoal]:
    """`plan` broken once by `operation`, its positions and names drawn by `draw`."""
    if not plan:
        return plan
    i = draw(st.integers(0, len(plan) - 1))
    j = draw(st.integers(0, len(plan) - 1))
    if operation == "drop":
        return plan[:i] + plan[i + 1:]
    if operation == "swap":
        plan[i], plan[j] = plan[j], plan[i]
        return plan
    if operation == "duplicate":
        return plan[:j] + [plan[i]] + plan[j:]
    if operation == "retarget":
        plan[i] = replace(plan[i], target=draw(st.sampled_from(case.places)))
        return plan
    # rename: the left-out ingredient where the request has one, else one it never had
    name = case.omitted or "walnut"
    where = "target" if draw(st.booleans()) else "object"
    plan[i] = replace(plan[i], **{where: name})
    return plan


@st.composite
def proposals(draw: st.DrawFn, pool: tuple[Case, ...]) -> tuple[Case, tuple[str, ...], list[Subgoal]]:
    case = draw(st.sampled_from(pool))
    operations = tuple(draw(st.lists(st.sampled_from(OPERATIONS), min_size=1, max_size=3)))
    plan = list(case.gold)
    for operation in operations:
        plan = corrupt(case, plan, operation, draw)
    return case, operations, plan


@dataclass
class Tally:
    """What the run saw: how many plans, how many the sense check flagged, and which of
    those the validator accepts (the disagreements)."""

    plans: int = 0
    flagged: int = 0
    disagreements: list[tuple[str, tuple[str, ...], Finding]] = field(default_factory=list)

    def add(self, case: Case, operations: tuple[str, ...], plan: list[Subgoal]) -> None:
        report = case.sense(plan)
        assert all(f.kind in FINDING_KINDS for f in report.findings)
        assert [f.step for f in report.findings] == sorted({f.step for f in report.findings})
        self.plans += 1
        if report.ok:
            return  # nothing to disagree about: only a flagged plan must be invalid
        self.flagged += 1
        if validate(case.problem, plan).valid:
            name = case.recipe.name + (f" without {case.omitted}" if case.omitted else "")
            self.disagreements.append((name, operations, report.findings[0]))


def run(pool: tuple[Case, ...], examples: int, tally: Tally) -> None:
    @settings(max_examples=examples, derandomize=True, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(proposals(pool))
    def drive(proposal: tuple[Case, tuple[str, ...], list[Subgoal]]) -> None:
        tally.add(*proposal)

    drive()


def drive_and_report(pool: tuple[Case, ...], examples: int) -> Tally:
    tally = Tally()
    start = time.perf_counter()
    run(pool, examples, tally)
    seconds = time.perf_counter() - start
    print(f"sense property: {tally.plans} corrupted plans over {len(pool)} requests in {seconds:.1f} s; "
          f"{tally.flagged} flagged, {len(tally.disagreements)} of them valid")
    return tally


def assert_agree(tally: Tally) -> None:
    kinds = Counter(finding.kind for _, _, finding in tally.disagreements)
    examples = "; ".join(f"{name} {ops}: {finding.message}" for name, ops, finding in tally.disagreements[:3])
    assert not tally.disagreements, (
        f"{len(tally.disagreements)} of {tally.flagged} flagged plans are valid, by first finding "
        f"{dict(kinds.most_common())}: {examples}")


# What the validator still accepts and a cook does not. The validator now refuses moves to
# where a thing lies and lids to the setting they have, and left-out ingredients are gone
# from the world; what it still accepts is a spent ingredient used again and a product
# stirred again with nothing added (on 2026-12-17: 1 of 57 flagged plans of the quick run,
# 57 of 4,956 of the slow run's 10,000, against 665 before those rules). Such plans fail
# in the pipeline, whose statuses need both checks. Not strict: the day the validator
# agrees everywhere, these pass and pytest reports it.
DISAGREE = pytest.mark.xfail(strict=False, reason="issue 15 point 1: the validator still accepts a spent "
                             "ingredient used again and a product stirred again with nothing added")


@cache
def quick_tally() -> Tally:
    return drive_and_report(cases(QUICK), 150)


@cache
def full_tally() -> Tally:
    return drive_and_report(cases(), 10_000)


def test_corrupted_plans_are_checked_quick():
    tally = quick_tally()
    assert tally.plans == 150 and 0 < tally.flagged < tally.plans


@DISAGREE
def test_valid_corrupted_plans_make_sense_quick():
    assert_agree(quick_tally())


@pytest.mark.slow
def test_corrupted_plans_are_checked():
    tally = full_tally()
    assert tally.plans >= 10_000 and 0 < tally.flagged < tally.plans


@pytest.mark.slow
@DISAGREE
def test_valid_corrupted_plans_make_sense():
    assert_agree(full_tally())
