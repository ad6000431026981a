"""Multi-dish meals: the horizon workload of a study.

A meal is several of the project's recipes cooked one after the other in one kitchen
(`domains.pddl.compose`: shared tools, stove and oven, each dish's things its own, each
dish's goal kept). `draw_meal(steps, seed)` draws dishes at random, without repeating one
until every recipe is in, until their gold plans add up to about `steps`; the same steps
and seed give the same meal. Its gold plan is the dishes' gold plans joined, with a
switch step where a shared appliance must be reset between two dishes.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

from domains.cooking.catalogue import affordances_of
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.recipes import get_recipe, load_recipes
from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.pddl.compile import CompiledProblem, compile_world
from domains.pddl.compose import compose_worlds, dish_name, join, shared_names
from domains.pddl.world import World, build_world
from domains.recipe import Recipe

# A meal's gold plan may overshoot the size asked for by this share, no more.
OVERSHOOT = 0.15


@dataclass(frozen=True)
class Meal:
    """Dishes (recipe names, in cooking order) cooked in one kitchen."""

    dishes: tuple[str, ...]
    kitchen: Kitchen = DEFAULT_KITCHEN

    @property
    def name(self) -> str:
        return " + ".join(self.dishes)

    @cached_property
    def recipes(self) -> tuple[Recipe, ...]:
        return tuple(get_recipe(d) for d in self.dishes)

    def worlds(self, extra_places: Sequence[Iterable[str]] = ()) -> tuple[World, ...]:
        """Each dish's own world; `extra_places[i]` are kitchen objects dish i + 1's plan
        names beyond its recipe (as `plan_and_verify` compiles them in)."""
        extras = list(extra_places) + [()] * (len(self.dishes) - len(extra_places))
        return tuple(build_world(r.reading, self.kitchen, affordances_of, (), places)
                     for r, places in zip(self.recipes, extras, strict=True))

    def compile(self, extra_places: Sequence[Iterable[str]] = ()) -> CompiledProblem:
        return compile_world(compose_worlds(self.worlds(extra_places), self.kitchen, self.name))

    @cached_property
    def gold(self) -> tuple[Subgoal, ...]:
        return self.join([r.subgoals for r in self.recipes])

    def join(self, plans: Sequence[Sequence[Subgoal]]) -> tuple[Subgoal, ...]:
        """The dishes' plans (each in its recipe's own names) as one plan of the meal."""
        return join(self.worlds(), plans, self.kitchen)

    def allowed(self) -> set[str]:
        """The names a request for this meal accounts for: every dish's ingredients as the
        meal names them, and the kitchen."""
        shared = shared_names(self.kitchen)
        names = {dish_name(i, dish, shared) for dish, r in enumerate(self.recipes, start=1)
                 for i in r.ingredients}
        return names | set(self.kitchen.names())

    def extra_places(self, plan: Sequence[Subgoal]) -> tuple[frozenset[str], ...]:
        """Per dish, the kitchen objects `plan` (in the meal's names) names as that dish's
        own ("small bowl#d2"), for `compile`."""
        kitchen = set(self.kitchen.names())
        found: list[set[str]] = [set() for _ in self.dishes]
        for s in plan:
            for name in (s.object, s.target):
                label, _, dish = name.rpartition("#d")
                if label in kitchen and dish.isdigit() and 1 <= int(dish) <= len(self.dishes):
                    found[int(dish) - 1].add(label)
        return tuple(frozenset(f) for f in found)


def draw_meal(steps: int, seed: int, kitchen: Kitchen = DEFAULT_KITCHEN) -> Meal:
    """A meal whose gold plan has about `steps` steps (within OVERSHOOT above; below only
    where no further dish fits), drawn with `seed`."""
    if steps < 1:
        raise InvalidInputError(f"a meal needs a positive number of steps, not {steps}")
    rng = random.Random(f"meal {steps} {seed}")
    recipes = load_recipes()
    dishes: list[Recipe] = []
    total, most = 0, steps * (1 + OVERSHOOT)
    while total < steps:
        pool = list(recipes)
        rng.shuffle(pool)
        fits = [r for r in pool if total + len(r.subgoals) <= most and r not in dishes[-len(recipes):]]
        if not fits:
            if dishes:
                break
            fits = sorted(pool, key=lambda r: len(r.subgoals))[:1]  # one dish at least
        dishes.append(fits[0])
        total += len(fits[0].subgoals)
    return Meal(tuple(r.name for r in dishes), kitchen)
