"""Wire the motion checker to a symbolic plan: each grounded step becomes a MotionStep,
with its source found by following the plan's own effects from the initial state.

pybullet's C code writes its build time and a b3Warning for every URDF link without
inertia straight to file descriptor 2, where Python cannot catch it; unless `verbose`,
descriptor 2 points at /dev/null while pybullet loads, connects and loads the robot.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

from domains.cooking.kitchen import Kitchen
from domains.core import Subgoal
from domains.kinds import CONTAINER, SKILL_TOOL_CATEGORIES, TOOL
from domains.pddl.compile import CompiledProblem
from hybridplan.report import StepReport
from verify.motion.step import MotionStep


def motion_steps(compiled: CompiledProblem, plan: Sequence[Subgoal], kitchen: Kitchen) -> list[MotionStep]:
    where = {name: place for name, (_, place) in compiled.world.locations.items()}
    steps = []
    for subgoal in plan:
        target = compiled.world.resolve(subgoal.target) or subgoal.target
        obj = compiled.world.resolve(subgoal.object) or subgoal.object
        moves = subgoal.relation in ("in", "on")
        source = where.get(obj) if moves else None
        steps.append(MotionStep(subgoal.actions, obj, source, target, subgoal.relation,
                                _tool(subgoal.actions, kitchen)))
        if moves:
            where[obj] = target
    return steps


def _tool(skills: tuple[str, ...], kitchen: Kitchen) -> str | None:
    """The kitchen tool the first skill that needs one picks up (`SKILL_TOOL_CATEGORIES`)."""
    for skill in skills:
        for category in SKILL_TOOL_CATEGORIES.get(skill, ()):
            tool = next((o.name for o in kitchen.objects if o.kind == TOOL and o.category == category), None)
            if tool is not None:
                return tool
    return None


def initial_scene(compiled: CompiledProblem, kitchen: Kitchen) -> tuple[dict[str, str], set[str]]:
    """What the scene must place (thing -> its place) and which of those are containers."""
    world = compiled.world
    places = {name: place for name, (_, place) in world.locations.items() if name not in kitchen}
    containers = {name for name in places if world.kinds.get(name) == CONTAINER}
    return places, containers


def check_motion(compiled: CompiledProblem, plan: Sequence[Subgoal], steps: tuple[StepReport, ...],
                 kitchen: Kitchen, snapshots: Path | None = None, deadline: float = float("inf"),
                 verbose: bool = False) -> tuple[tuple[StepReport, ...], str | None]:
    """Every step's motion verdict; the first infeasible step's reason, if any. Steps after
    an infeasible one are not checked (the scene would not be where the plan says), nor
    those after `deadline` (a time.perf_counter() value) has passed."""
    checked = list(steps)
    with silenced_stderr(not verbose):
        # Imported here: importing pybullet prints its build time.
        from verify.motion.check import MotionChecker

        checker = MotionChecker(kitchen)
    with checker:
        with silenced_stderr(not verbose):
            # Kitchen objects stand at their fixed poses; the scene places the rest.
            checker.reset(*initial_scene(compiled, kitchen))
        for index, step in enumerate(motion_steps(compiled, plan, kitchen)):
            if time.perf_counter() > deadline:
                return tuple(checked), f"the time limit was spent before step {index}'s motion was checked"
            verdict = checker.check(step)
            checked[index] = replace(checked[index], motion={
                "feasible": verdict.feasible, "reason": verdict.reason, "seconds": round(verdict.seconds, 4)})
            if snapshots is not None:
                checker.snapshot(snapshots / f"step_{index:02d}.png")
            if not verdict.feasible:
                return tuple(checked), f"step {index} {plan[index]}: {verdict.reason}"
    return tuple(checked), None


@contextmanager
def silenced_stderr(silenced: bool = True) -> Iterator[None]:
    """Point file descriptor 2 at /dev/null for the duration (when `silenced`), so C
    libraries' chatter is dropped; Python's own sys.stderr is flushed first and after."""
    if not silenced:
        yield
        return
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)
