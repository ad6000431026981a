"""Wire the motion checker to a symbolic plan: each grounded step becomes a MotionStep,
with its source found by following the plan's own effects from the initial state."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from domains.cooking.kitchen import Kitchen
from domains.core import Subgoal
from domains.kinds import CONTAINER, SKILL_TOOL_CATEGORIES, TOOL
from domains.pddl.compile import CompiledProblem
from hybridplan.report import StepReport
from verify.motion.check import MotionChecker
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
                 kitchen: Kitchen, snapshots: Path | None = None
                 ) -> tuple[tuple[StepReport, ...], str | None]:
    """Every step's motion verdict; the first infeasible step's reason, if any. Steps after
    an infeasible one are not checked (the scene would not be where the plan says)."""
    checked = list(steps)
    with MotionChecker(kitchen) as checker:
        # Kitchen objects stand at their fixed poses; the scene places the rest.
        checker.reset(*initial_scene(compiled, kitchen))
        for index, step in enumerate(motion_steps(compiled, plan, kitchen)):
            verdict = checker.check(step)
            checked[index] = replace(checked[index], motion={
                "feasible": verdict.feasible, "reason": verdict.reason, "seconds": round(verdict.seconds, 4)})
            if snapshots is not None:
                checker.snapshot(snapshots / f"step_{index:02d}.png")
            if not verdict.feasible:
                return tuple(checked), f"step {index} {plan[index]}: {verdict.reason}"
    return tuple(checked), None
