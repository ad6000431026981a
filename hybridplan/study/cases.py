"""The cases of a study: one compiled problem each, with its gold plan, that every
approach plans for and the same judge checks.

A `CaseSpec` is what a worker needs to rebuild a case (plain, JSON-able data); `open_case`
rebuilds it. Three kinds of case:

- a recipe with ingredients (the `recipes` and `variants` workloads): the knowledge base's
  recipe fitted to the ingredients as `plan_and_verify` fits it; the hybrid is
  `plan_and_verify` itself;
- a FOON-111 subgraph (`foon`): the recipe as its file gives it; the hybrid is the
  proposer's candidates, validated, sense-checked and repaired with the recipe's own steps;
- a meal (`horizon`, `hybridplan.meals`): several recipes in one kitchen; the hybrid plans
  and verifies each dish with `plan_and_verify` and joins their plans.

A case's problem for a plan holds the kitchen objects that plan names beyond the recipe,
as `plan_and_verify` compiles them in: an object the recipe does not use is no reason to
call a plan invalid, and the planners' problem (with none) stays the recipe's own.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.errors import HybridPlanError
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.recipe import Recipe
from hybridplan.meals import Meal
from hybridplan.report import FAILED, REPAIRED, VERIFIED, PlanReport
from verify.repair import RepairOptions, repair_plan
from verify.sense import check_sense
from verify.symbolic import validate

BEAMS = 3  # the hybrid's candidates, as plan_and_verify's default


@dataclass(frozen=True)
class CaseSpec:
    """A case as plain data. `recipe`: a recipe's name (a FOON file's path for `foon`);
    `ingredients`: those at hand (recipes, variants); `dishes`: a meal's recipes;
    `size`: the steps a horizon meal was drawn for."""

    workload: str
    case: str
    seed: int = 0
    recipe: str = ""
    ingredients: tuple[str, ...] = ()
    dishes: tuple[str, ...] = ()
    size: int = 0


@dataclass(frozen=True)
class Outcome:
    """What the hybrid or the proposer returned: its plan, its own word on it, and why not."""

    plan: tuple[Subgoal, ...]
    status: str
    reason: str | None = None


def open_case(spec: CaseSpec) -> StudyCase:
    if spec.dishes:
        return MealCase(spec)
    if spec.recipe.endswith(".txt"):
        return FoonCase(spec)
    return RecipeCase(spec)


def plan_of(report: PlanReport) -> tuple[Subgoal, ...]:
    return tuple(Subgoal.from_dict(step.subgoal) for step in report.steps)


@dataclass
class StudyCase(ABC):
    """The common part: the gold plan, the names the request accounts for, the problem a
    plan is judged on, and the proposer's greedy plan."""

    spec: CaseSpec
    _problems: dict = field(default_factory=dict, init=False, repr=False)

    @property
    @abstractmethod
    def gold(self) -> tuple[Subgoal, ...]:
        """The case's gold plan, in the names of its problem."""

    @property
    @abstractmethod
    def allowed(self) -> set[str]:
        """The names the request accounts for, for the sense check."""

    @abstractmethod
    def problem(self, plan: Sequence[Subgoal] = ()) -> CompiledProblem:
        """The problem `plan` is judged on (the planners get the one of the empty plan)."""

    @abstractmethod
    def hybrid(self, time_limit: float) -> Outcome:
        """The hybrid's plan: proposed, validated, sense-checked and repaired."""

    def requests(self) -> list[tuple[str, tuple[str, ...]]]:
        """The (recipe name, ingredients) the proposer is asked, one a dish."""
        return [(self.spec.recipe, self.spec.ingredients)]

    def propose(self) -> Outcome:
        """The proposer's greedy plan, unvalidated (joined, for a meal)."""
        from hybridplan.pipeline import default_proposer

        plans = []
        for recipe, ingredients in self.requests():
            candidates = default_proposer().candidates(recipe, list(ingredients), beams=1)
            plans.append(candidates[0].subgoals if candidates else ())
        return Outcome(self.joined(plans), "proposed")

    def joined(self, plans: Sequence[Sequence[Subgoal]]) -> tuple[Subgoal, ...]:
        return tuple(plans[0])

    def _cached(self, key: frozenset | tuple, make) -> CompiledProblem:
        if key not in self._problems:
            self._problems[key] = make()
        return self._problems[key]


class RecipeCase(StudyCase):
    """A knowledge-base recipe with the ingredients at hand (as written, or a variant)."""

    @cached_property
    def fitted(self):
        from hybridplan.pipeline import default_resolver, fit_recipe

        return fit_recipe(self.spec.recipe, list(self.spec.ingredients), default_resolver())

    @property
    def gold(self) -> tuple[Subgoal, ...]:
        return self.fitted.recipe.subgoals

    @property
    def allowed(self) -> set[str]:
        return {*self.spec.ingredients, *DEFAULT_KITCHEN.names()}

    def problem(self, plan: Sequence[Subgoal] = ()) -> CompiledProblem:
        named = frozenset(n for s in plan for n in (s.object, s.target)) & set(DEFAULT_KITCHEN.names())
        return self._cached(named, lambda: compile_recipe(self.fitted.recipe, DEFAULT_KITCHEN,
                                                          self.fitted.affordances, (), named))

    def hybrid(self, time_limit: float) -> Outcome:
        from hybridplan.pipeline import plan_and_verify

        report = plan_and_verify(self.spec.recipe, list(self.spec.ingredients), time_limit=time_limit)
        return Outcome(plan_of(report), report.status, report.reason)


class FoonCase(StudyCase):
    """A FOON-111 subgraph as its file gives it."""

    @cached_property
    def recipe(self) -> Recipe:
        from hybridplan.foon_file import foon_file_recipe

        return foon_file_recipe(Path(self.spec.recipe))

    @property
    def gold(self) -> tuple[Subgoal, ...]:
        return self.recipe.subgoals

    @property
    def allowed(self) -> set[str]:
        return {*self.recipe.ingredients, *DEFAULT_KITCHEN.names()}

    def requests(self) -> list[tuple[str, tuple[str, ...]]]:
        return [(self.recipe.name, tuple(dict.fromkeys(i for i in self.recipe.ingredients if i.strip())))]

    def problem(self, plan: Sequence[Subgoal] = ()) -> CompiledProblem:
        named = frozenset(n for s in plan for n in (s.object, s.target)) & set(DEFAULT_KITCHEN.names())
        return self._cached(named, lambda: compile_recipe(self.recipe, DEFAULT_KITCHEN, None, (), named))

    def hybrid(self, time_limit: float) -> Outcome:
        """plan_and_verify's stages on the file's own recipe (it is no recipe of the
        knowledge base to fit): the proposer's candidates, the first that the validator
        and the sense check accept, else the best repaired with the recipe's steps."""
        from hybridplan.pipeline import default_proposer

        deadline = time.perf_counter() + time_limit
        name, ingredients = self.requests()[0]
        try:
            candidates = default_proposer().candidates(name, list(ingredients), beams=BEAMS)
        except HybridPlanError as error:
            return Outcome((), FAILED, f"the proposer refused the request: {error}")
        for candidate in candidates:
            if self.sound(candidate.subgoals):
                return Outcome(candidate.subgoals, VERIFIED)
        best = candidates[0].subgoals if candidates else ()
        left = deadline - time.perf_counter()
        if left <= 0:
            return Outcome(best, FAILED, f"the time limit of {time_limit:g} s was spent validating")
        compiled = self.problem(best)
        result = repair_plan(compiled, best, self.gold, RepairOptions(time_limit=left))
        if self.sound(result.subgoals):
            return Outcome(result.subgoals, REPAIRED)
        return Outcome(result.subgoals, FAILED, result.exhausted or result.verdict.reason
                       or "the sense check objects to the repaired plan")

    def sound(self, plan: Sequence[Subgoal]) -> bool:
        compiled = self.problem(plan)
        return validate(compiled, plan).valid and check_sense(compiled.world, plan, self.allowed,
                                                              self.gold).ok


class MealCase(StudyCase):
    """Several recipes, as written, cooked in one kitchen."""

    @cached_property
    def meal(self) -> Meal:
        return Meal(self.spec.dishes)

    @property
    def gold(self) -> tuple[Subgoal, ...]:
        return self.meal.gold

    @property
    def allowed(self) -> set[str]:
        return self.meal.allowed()

    def requests(self) -> list[tuple[str, tuple[str, ...]]]:
        return [(r.name, r.ingredients) for r in self.meal.recipes]

    def joined(self, plans: Sequence[Sequence[Subgoal]]) -> tuple[Subgoal, ...]:
        return self.meal.join(plans)

    def problem(self, plan: Sequence[Subgoal] = ()) -> CompiledProblem:
        extras = self.meal.extra_places(plan)
        return self._cached(extras, lambda: self.meal.compile(extras))

    def hybrid(self, time_limit: float) -> Outcome:
        """Each dish planned and verified on its own (the proposer is a recipe's), in turn,
        within what is left of the time limit; the meal's plan is theirs joined."""
        from hybridplan.pipeline import plan_and_verify

        deadline = time.perf_counter() + time_limit
        plans, statuses, reasons = [], [], []
        for dish, (recipe, ingredients) in enumerate(self.requests(), start=1):
            left = deadline - time.perf_counter()
            if left <= 0:
                return Outcome(self.joined(plans + [()] * (len(self.spec.dishes) - len(plans))),
                               FAILED, f"the time limit of {time_limit:g} s was spent by dish {dish}")
            report = plan_and_verify(recipe, list(ingredients), time_limit=left)
            plans.append(plan_of(report))
            statuses.append(report.status)
            if not report.ok:
                reasons.append(f"dish {dish} ({recipe}): {report.reason}")
        status = FAILED if reasons else REPAIRED if REPAIRED in statuses else VERIFIED
        return Outcome(self.joined(plans), status, "; ".join(reasons) or None)
