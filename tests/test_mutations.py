"""Mutation tests: the validator must reject gold plans broken in three ways, at the step
where they break.

(a) delete a step that a later step needs; (b) move the first step that needs another to
just before it; (c) give a step an object that is absent from the problem.

Which step needs which is worked out here, from what the subgoals mean, by a small model
of the kitchen that shares no code with the validator or the schemas: a cut needs its
object on a work surface; a heat in V needs V (or what V sits on) to be a switched-on
heat source; a switch needs the appliance in the other setting; a pour, scoop or
sprinkle needs its object in an open container; a product made where it lies (mix, cut,
heat) needs every component there; a moving skill may make a product from components
that exist anywhere; a target that is food must exist; a product must be made before it
is acted on. What the validator adds to this (tools, affordances) never changes along a
plan, so it cannot move a failure.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace

import pytest

from domains.cooking.catalogue import ingredient_names
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import load_recipes
from domains.core import Subgoal
from domains.errors import HybridPlanError
from domains.foon.format import read_subgraph
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.environment import quiet_environment
from domains.pddl.world import World
from domains.recipe import Recipe
from verify.symbolic import validate

# The skill of a compound that acts first decides its preconditions.
ACTS_FIRST = ("switch", "open", "pour", "scoop", "sprinkle", "pick-and-place", "spread",
              "heat", "mix", "cut")
OUT_OF_CONTAINER = frozenset({"pour", "scoop", "sprinkle"})
DELETE, SWAP, REPLACE = "delete", "swap", "replace"
KINDS = (DELETE, SWAP, REPLACE)


# ----------------------------------------------------------------------------- the oracle


@dataclass
class Kitchen:
    """Where each thing lies, what is on, what is closed, what has been made."""

    where: dict[str, str]
    powered: set[str]
    closed: set[str]
    made: set[str]

    @classmethod
    def initial(cls, world: World) -> Kitchen:
        return cls({thing: place for thing, (_, place) in world.locations.items()},
                   set(world.powered), set(world.closed),
                   {thing for thing in world.kinds if thing not in world.products})


def acting_skill(subgoal: Subgoal) -> str:
    return min(subgoal.actions, key=ACTS_FIRST.index)


def unmet(subgoal: Subgoal, world: World, k: Kitchen) -> list[str]:
    """Why `subgoal` cannot be carried out in kitchen `k` (empty: it can)."""
    x, t = world.resolve(subgoal.object), world.resolve(subgoal.target)
    if x is None or t is None:
        return [f"{subgoal.object if x is None else subgoal.target} is not in the kitchen"]
    skill = acting_skill(subgoal)
    if skill == "switch":
        on = subgoal.relation == "on"
        return [f"{x} is already {subgoal.relation}"] if (x in k.powered) == on else []
    if skill == "open":
        return []
    reasons = []
    if world.kinds.get(t) == "item" and t not in k.made:
        reasons.append(f"target {t} is not made yet")
    components = world.products.get(x, frozenset())
    makeable = x in world.products and x not in k.made and components <= k.made
    makeable_here = makeable and all(k.where.get(c) == t for c in components)
    exists = x in k.made and x in k.where
    if skill in OUT_OF_CONTAINER:
        ok = (exists and k.where[x] not in k.closed) or makeable
    elif skill in ("pick-and-place", "spread"):
        ok = exists or makeable
    elif skill == "cut":
        ok = (exists and k.where[x] in world.work_surfaces) or makeable_here
    else:  # mix, heat: where the thing lies, or where its components lie
        ok = exists or makeable_here
    if not ok:
        reasons.append(f"{skill} cannot act on {x} where it is ({k.where.get(x)})")
    if skill == "heat" and not _hot(t, world, k):
        reasons.append(f"{t} is not on a switched-on heat source")
    return reasons


def _hot(vessel: str, world: World, k: Kitchen) -> bool:
    return any(place in world.heat_sources and place in k.powered
               for place in (vessel, k.where.get(vessel)))


def carry_out(subgoal: Subgoal, world: World, k: Kitchen) -> None:
    x, t = world.resolve(subgoal.object), world.resolve(subgoal.target)
    skill = acting_skill(subgoal)
    if skill == "switch":
        (k.powered.add if subgoal.relation == "on" else k.powered.discard)(x)
    elif skill == "open":
        (k.closed.add if subgoal.relation == "closed" else k.closed.discard)(x)
    else:
        k.where[x] = t
        k.made.add(x)


def first_unmet(plan: Sequence[Subgoal], world: World) -> int | None:
    """The first step the model says cannot be carried out, or None."""
    kitchen = Kitchen.initial(world)
    for index, subgoal in enumerate(plan):
        if unmet(subgoal, world, kitchen):
            return index
        carry_out(subgoal, world, kitchen)
    return None


def first_dependent(plan: Sequence[Subgoal], world: World, i: int) -> int | None:
    """The first step after `i` that needs step `i`: the first that fails once `i` is gone
    (so no step in between achieves what `i` did). An index into `plan`."""
    failing = first_unmet([*plan[:i], *plan[i + 1:]], world)
    return None if failing is None else failing + 1


# ----------------------------------------------------------------------------- mutants


@dataclass(frozen=True)
class Mutant:
    recipe: str
    kind: str
    plan: tuple[Subgoal, ...]
    expected_step: int
    note: str


def mutants(name: str, gold: Sequence[Subgoal], world: World, per_kind: int) -> Iterator[Mutant]:
    """Up to `per_kind` mutants of each kind, spread evenly over the plan."""
    gold = tuple(gold)
    needed = [(i, j) for i in range(len(gold))
              if (j := first_dependent(gold, world, i)) is not None]
    for i, j in _spread(needed, per_kind):
        yield Mutant(name, DELETE, gold[:i] + gold[i + 1:], j - 1,
                     f"delete {i} {gold[i]}: step {j} {gold[j]} needs it")
    swaps = [(i, j) for i, j in needed
             if first_unmet(gold[:i] + (gold[j],) + gold[i:j] + gold[j + 1:], world) == i]
    for i, j in _spread(swaps, per_kind):
        yield Mutant(name, SWAP, gold[:i] + (gold[j],) + gold[i:j] + gold[j + 1:], i,
                     f"move {j} {gold[j]} before {i} {gold[i]}")
    absent = next(n for n in ingredient_names() if world.resolve(n) is None)
    for k in _spread(list(range(len(gold))), per_kind):
        yield Mutant(name, REPLACE, gold[:k] + (replace(gold[k], object=absent),) + gold[k + 1:],
                     k, f"step {k} {gold[k]} on {absent!r}")


def _spread(items: list, count: int) -> list:
    if len(items) <= count:
        return items
    return [items[round(n * (len(items) - 1) / max(count - 1, 1))] for n in range(count)]


@dataclass
class Tally:
    caught: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    total: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    missed: list[str] = field(default_factory=list)

    def record(self, mutant: Mutant, compiled: CompiledProblem) -> None:
        verdict = validate(compiled, mutant.plan)
        self.total[mutant.kind] += 1
        if not verdict.valid and verdict.failing_step == mutant.expected_step:
            self.caught[mutant.kind] += 1
            return
        got = "VALID" if verdict.valid else f"step {verdict.failing_step}: {verdict.reason}"
        self.missed.append(f"{mutant.recipe} [{mutant.kind}] {mutant.note}; expected step "
                           f"{mutant.expected_step}, validator: {got}")

    def report(self, title: str) -> str:
        lines = [f"{title}: {sum(self.total.values())} mutants"]
        for kind in KINDS:
            share = self.caught[kind] / self.total[kind] if self.total[kind] else float("nan")
            lines.append(f"  {kind:8s} {self.caught[kind]:4d}/{self.total[kind]:<4d} caught ({share:.0%})")
        return "\n".join(lines)


def run_mutants(recipes: Sequence[tuple[Recipe, CompiledProblem]], per_kind: int, title: str) -> Tally:
    tally = Tally()
    for recipe, compiled in recipes:
        assert first_unmet(recipe.subgoals, compiled.world) is None, \
            f"the oracle rejects the gold plan of {recipe.name}"
        for mutant in mutants(recipe.name, recipe.subgoals, compiled.world, per_kind):
            tally.record(mutant, compiled)
    print("\n" + tally.report(title))
    return tally


def assert_all_caught(tally: Tally) -> None:
    for kind in KINDS:
        assert tally.total[kind] > 0, f"no {kind} mutants"
    assert not tally.missed, "\n".join(tally.missed)


# ----------------------------------------------------------------------------- recipes


@pytest.fixture(scope="module", autouse=True)
def _quiet() -> None:
    quiet_environment()


def project(names: Sequence[str] | None = None) -> list[tuple[Recipe, CompiledProblem]]:
    chosen = [r for r in load_recipes() if names is None or r.name in names]
    return [(r, compile_recipe(r, DEFAULT_KITCHEN)) for r in chosen]


def foon_valid(foon_dir, limit: int | None = None) -> list[tuple[Recipe, CompiledProblem]]:
    """FOON-111 recipes whose gold plan the validator accepts, in file order."""
    found = []
    for path in sorted((foon_dir / "subgraphs").glob("*.txt")):
        try:
            subgraph = read_subgraph(path)
            recipe = Recipe(subgraph.name, subgraph)
            compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        except HybridPlanError:
            continue
        if validate(compiled, recipe.subgoals).valid:
            found.append((recipe, compiled))
            if limit is not None and len(found) == limit:
                break
    return found


SAMPLE = ("banana bread", "banana pudding", "blt sandwich", "caprese salad")


def test_oracle_accepts_every_gold_plan_and_rejects_a_broken_one():
    recipes = project()
    for recipe, compiled in recipes:
        assert first_unmet(recipe.subgoals, compiled.world) is None, recipe.name
    bread = dict((r.name, (r, c)) for r, c in recipes)["banana bread"]
    gold = bread[0].subgoals
    assert first_dependent(gold, bread[1].world, 1) == 2  # the cut needs the banana on the board


def test_project_mutants_sample():
    assert_all_caught(run_mutants(project(SAMPLE), 1, "project recipes (sample)"))


@pytest.mark.foon
def test_foon_mutants_sample(foon_dir):
    recipes = foon_valid(foon_dir, limit=2)
    assert recipes, "no FOON-111 gold plan validates"
    assert_all_caught(run_mutants(recipes, 1, "FOON-111 recipes (sample)"))


@pytest.mark.slow
def test_project_mutants_all():
    assert_all_caught(run_mutants(project(), 3, "project recipes"))


@pytest.mark.slow
@pytest.mark.foon
def test_foon_mutants_all(foon_dir):
    assert_all_caught(run_mutants(foon_valid(foon_dir), 3, "FOON-111 recipes"))
