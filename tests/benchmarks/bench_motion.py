"""Motion benchmark: per-step check time on a real recipe's gold plan (its first 20 steps),
and IK success on reachable targets.

Run: python tests/benchmarks/bench_motion.py   (one thread; prints its figures)
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domains.cooking.kitchen import DEFAULT_KITCHEN  # noqa: E402
from domains.cooking.recipes import get_recipe  # noqa: E402
from domains.pddl.compile import compile_recipe  # noqa: E402
from hybridplan.motion import initial_scene, motion_steps  # noqa: E402
from verify.motion.check import MotionChecker  # noqa: E402
from verify.motion.collision import CollisionWorld  # noqa: E402
from verify.motion.ik import solve_ik  # noqa: E402

RECIPE = "spaghetti with tomato sauce"   # 25 steps: pours, cuts, heats on two burners, mixes


def bench_steps(checker: MotionChecker, count: int = 20) -> None:
    recipe = get_recipe(RECIPE)
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    checker.reset(*initial_scene(compiled, DEFAULT_KITCHEN))
    steps = motion_steps(compiled, list(recipe.subgoals), DEFAULT_KITCHEN)[:count]
    start = time.perf_counter()
    verdicts = [checker.check(step) for step in steps]
    total = time.perf_counter() - start
    times = [v.seconds for v in verdicts]
    print(f"{RECIPE}, first {len(steps)} gold steps: {sum(v.feasible for v in verdicts)} "
          f"feasible, total {total:.2f} s, median {1000 * statistics.median(times):.0f} ms, "
          f"max {1000 * max(times):.0f} ms")
    for step, verdict in zip(steps, verdicts, strict=True):
        if not verdict.feasible:
            print(f"  infeasible: {step.skills} {step.object}: {verdict.reason}")


def bench_ik(checker: MotionChecker, samples: int = 300) -> None:
    """Targets from FK of random collision-free tool-down configurations, solved from a
    different seed (the next random configuration)."""
    robot = checker.robot
    world = CollisionWorld(robot)
    world.add_body("table", coal.Box(1.9, 1.9, 0.05),
                   pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.026])))
    rng = np.random.default_rng(7)

    def valid(q: np.ndarray) -> bool:
        return world.first_collision(q) is None

    solved = tried = 0
    seconds = []
    while tried < samples:
        q = rng.uniform(robot.lower, robot.upper)
        pose = robot.tcp_pose(q)
        if not valid(q) or pose.rotation[2, 2] > -0.9 or pose.translation[2] < 0.02:
            continue
        tried += 1
        seed = rng.uniform(robot.lower, robot.upper)
        start = time.perf_counter()
        solved += solve_ik(robot, pose, seed, valid) is not None
        seconds.append(time.perf_counter() - start)
    print(f"IK: {solved}/{tried} reachable tool-down targets solved "
          f"({100 * solved / tried:.1f}%), median {1000 * statistics.median(seconds):.2f} ms, "
          f"max {1000 * max(seconds):.1f} ms")


if __name__ == "__main__":
    from host_probe import HostProbe  # sets one torch thread

    probe = HostProbe()
    with MotionChecker() as motion:
        bench_steps(motion)
        bench_ik(motion)
    print(f"host probe {probe.median_ms():.1f} ms (tests/benchmarks/host_probe.py)")
