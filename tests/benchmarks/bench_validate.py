"""Symbolic benchmark: validation time of a 100-step plan, and Fast Downward's planning
time on every project recipe (its plan validated).

Validation times come in two: the first validation of a freshly compiled problem (it makes
the problem's simulator, grounds every action and translates it to the compact states of
domains/pddl/compact.py: what a request never seen before pays) and a repeated one (all of
that reused: what repair, beams and a request seen before pay, plan_and_verify keeping its
compiled problems). Targets, warm: a 20-step plan in 10 ms, 100 steps in 30 ms. Every
figure is printed beside the host probe (tests/benchmarks/host_probe.py).

The 100-step plan is a recipe's gold plan padded with switch on / switch off pairs of an
appliance the goal does not mention, so it stays valid and exercises the simulator.

Run: python tests/benchmarks/bench_validate.py [--time-limit 60] [--recipe NAME ...] [--no-plan]
     [--search ff-greedy|lama-first]
"""

from __future__ import annotations

import argparse
import statistics
import time

from host_probe import HostProbe

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.core import Subgoal
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.environment import quiet_environment
from verify.planner import SEARCHES, SymbolicOptions, plan_symbolic
from verify.symbolic import validate

LONG_PLAN = 100


def padded_plan(compiled: CompiledProblem, gold: tuple[Subgoal, ...], length: int) -> list[Subgoal]:
    """`gold` then on/off pairs of an appliance that starts off, up to `length` steps."""
    world = compiled.world
    appliance = next(n for n, k in sorted(world.kinds.items())
                     if k == "appliance" and n not in world.powered)
    pair = [Subgoal(("switch",), appliance, "on", appliance),
            Subgoal(("switch",), appliance, "off", appliance)]
    plan = list(gold)
    while len(plan) + 2 <= length:
        plan += pair
    return plan


def timed_validations(compiled: CompiledProblem, plan: list[Subgoal], repeats: int) -> tuple[float, float]:
    """Seconds of the first validation of a freshly compiled problem (its simulator made,
    every action grounded) and the median of `repeats` more (the simulator reused)."""
    times = []
    for _ in range(1 + repeats):
        start = time.perf_counter()
        verdict = validate(compiled, plan)
        times.append(time.perf_counter() - start)
        assert verdict.valid, verdict.reason
    return times[0], statistics.median(times[1:])


def bench_plan(name: str, length: int | None, probe: HostProbe, repeats: int = 20) -> None:
    """A recipe's gold plan (padded to `length` steps where given): first and warm."""
    start = time.perf_counter()
    compiled = compile_recipe(get_recipe(name), DEFAULT_KITCHEN, extra_places=("stove",))
    compile_seconds = time.perf_counter() - start
    gold = get_recipe(name).subgoals
    plan = padded_plan(compiled, gold, length) if length else list(gold)
    first, again = timed_validations(compiled, plan, repeats)
    probe_ms = probe.median_ms()
    print(f"validate a {len(plan)}-step plan ({name}{', padded' if length else ''}, "
          f"{len(compiled.world.kinds)} things; compile {1000 * compile_seconds:.0f} ms): "
          f"first {1000 * first:.1f} ms, warm {1000 * again:.2f} ms "
          f"({1000 * again / len(plan):.3f} ms a step); "
          f"host probe {probe_ms:.1f} ms: first {first * 1000 / probe_ms:.2f} probes, "
          f"warm {again * 1000 / probe_ms:.3f} probes")


def bench_gold_plans(probe: HostProbe) -> None:
    steps, first, again = 0, 0.0, 0.0
    recipes = load_recipes()
    for recipe in recipes:
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        cold, warm = timed_validations(compiled, list(recipe.subgoals), repeats=1)
        first, again, steps = first + cold, again + warm, steps + len(recipe.subgoals)
    print(f"validate {len(recipes)} gold plans, {steps} steps: first {first:.2f} s "
          f"({1000 * first / steps:.2f} ms a step), again {again:.2f} s "
          f"({1000 * again / steps:.3f} ms a step); host probe {probe.median_ms():.1f} ms")


def bench_planning(names: list[str], time_limit: float, search: str) -> None:
    options = SymbolicOptions("fast-downward", time_limit, search=search)
    solved, times = 0, []
    for name in names:
        recipe = get_recipe(name)
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        result = plan_symbolic(compiled, options)
        valid = result.solved and validate(compiled, result.subgoals).valid
        solved += valid
        times.append(result.seconds)
        print(f"  {name:34s} {len(compiled.world.kinds):3d} things  {result.status:10s} "
              f"{result.seconds:6.1f} s  {len(result.subgoals):3d} steps (gold {len(recipe.subgoals)})"
              f"  {'valid' if valid else result.reason or 'INVALID'}", flush=True)
    times.sort()
    print(f"fast-downward ({search}): {solved}/{len(names)} solved and valid within {time_limit:g} s; "
          f"median {times[len(times) // 2]:.1f} s, max {times[-1]:.1f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--recipe", action="append", help="plan only these (repeatable)")
    parser.add_argument("--no-plan", action="store_true", help="validation figures only")
    parser.add_argument("--search", choices=sorted(SEARCHES), default=SymbolicOptions.search)
    parser.add_argument("--no-validate", action="store_true", help="planning figures only")
    args = parser.parse_args()
    quiet_environment()
    if not args.no_validate:
        probe = HostProbe()
        bench_plan("chocolate chip cookies", None, probe)
        bench_plan("chicken noodle soup", LONG_PLAN, probe)
        bench_gold_plans(probe)
    if not args.no_plan:
        bench_planning(args.recipe or [r.name for r in load_recipes()], args.time_limit, args.search)


if __name__ == "__main__":
    main()
