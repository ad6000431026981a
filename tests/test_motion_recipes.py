"""Gold plans of the training recipes through the motion checker, end to end in the
default kitchen: the scene starts where the compiled world says, and every step must pass
IK, path and execution checks.

Run all 22 with their verdicts and timings: python tests/test_motion_recipes.py
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.pddl.compile import compile_recipe
from hybridplan.motion import check_motion
from hybridplan.report import StepReport


@dataclass(frozen=True)
class RecipeRun:
    name: str
    steps: int
    checked: int
    failure: str | None
    seconds: float
    step_seconds: tuple[float, ...]


def run_recipe(name: str) -> RecipeRun:
    recipe = get_recipe(name)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    reports = tuple(StepReport(s.to_dict(), None, True) for s in recipe.subgoals)
    start = time.perf_counter()
    out, failure = check_motion(compiled, list(recipe.subgoals), reports, DEFAULT_KITCHEN)
    seconds = time.perf_counter() - start
    motions = [s.motion for s in out if s.motion is not None]
    return RecipeRun(name, len(reports), len(motions), failure, seconds,
                     tuple(m["seconds"] for m in motions))


def train_names() -> list[str]:
    return [r.name for r in load_recipes() if r.split == "train"]


def test_a_sandwich_free_dessert_is_feasible_end_to_end():
    """Banana pudding: opening packages, pours, scoops onto food, mixes, cuts, stacking."""
    run = run_recipe("banana pudding")
    assert run.failure is None
    assert run.checked == run.steps


def test_an_ingredient_gone_into_a_product_cannot_be_poured_again():
    """After the mix, the milk is part of the pudding: pouring "the milk" out fails on
    the effect, with the step named."""
    from domains.core import Subgoal

    recipe = get_recipe("banana pudding")
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    plan = [*recipe.subgoals[:5], Subgoal(("pour",), "milk", "in", "large bowl")]
    reports = tuple(StepReport(s.to_dict(), None, True) for s in plan)
    out, failure = check_motion(compiled, plan, reports, DEFAULT_KITCHEN)
    assert failure == "step 5 (pour, milk, in, large bowl): effect not reached: milk not in large bowl"
    assert [s.motion["feasible"] for s in out] == [True] * 5 + [False]


@pytest.mark.slow
@pytest.mark.parametrize("name", train_names())
def test_gold_plan_is_feasible(name):
    run = run_recipe(name)
    assert run.failure is None, run.failure


def main() -> None:
    import torch

    torch.set_num_threads(1)
    runs = [run_recipe(name) for name in train_names()]
    for run in runs:
        print(f"{run.name:34s} {run.checked:2d}/{run.steps:2d} steps {run.seconds:6.2f} s  "
              f"{run.failure or 'feasible'}")
    times = [t for run in runs for t in run.step_seconds]
    print(f"{sum(r.failure is None for r in runs)}/{len(runs)} recipes fully feasible; "
          f"median step {1000 * statistics.median(times):.0f} ms over {len(times)} steps")


if __name__ == "__main__":
    main()
