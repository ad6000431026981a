"""The public motion checker: is each step of a symbolic plan doable by the arm, and if not, why.

    checker = MotionChecker()
    checker.reset({"bread": "bag#1", "milk": "carton#1"})
    verdict = checker.check(MotionStep(("pick-and-place",), "bread", "bag#1",
                                       "cutting board", "on"))

A feasible step leaves the scene in its after-state; an infeasible one changes nothing.
"""

from __future__ import annotations

import time
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.errors import InvalidInputError, UnknownNameError
from domains.skills import SKILLS
from verify.motion.bullet import p
from verify.motion.collision import CollisionWorld
from verify.motion.execute import Executor
from verify.motion.ik import IKOptions
from verify.motion.paths import PathOptions
from verify.motion.primitives import Planner
from verify.motion.robot import HOME, load_bullet_robot, load_pin_robot
from verify.motion.scene import Scene
from verify.motion.skills import effect_failure, phases
from verify.motion.snapshot import render_png
from verify.motion.step import UNKNOWN, Failure, MotionStep, MotionVerdict

__all__ = ["MotionChecker", "MotionOptions", "MotionStep", "MotionVerdict"]


@dataclass(frozen=True)
class MotionOptions:
    ik: IKOptions = field(default_factory=IKOptions)
    paths: PathOptions = field(default_factory=PathOptions)
    effect_tolerance: float = 0.02     # metres outside a target's footprint still "in/on" it


class MotionChecker:
    """One pybullet client and one Pinocchio robot, reused across resets."""

    def __init__(self, kitchen: Kitchen = DEFAULT_KITCHEN,
                 options: MotionOptions = MotionOptions()) -> None:
        self.kitchen = kitchen
        self.options = options
        self.robot = load_pin_robot()
        self.client = p.connect(p.DIRECT)
        self._executor: Executor  # made by reset, just below
        self.reset({})

    @property
    def scene(self) -> Scene:
        return self._executor.scene

    def reset(self, initial_places: Mapping[str, str], containers: Collection[str] = ()) -> None:
        """A fresh scene: the kitchen, packages (and loose table items) in pantry slots,
        ingredients in their places; `containers` names the packages among the keys."""
        p.resetSimulation(physicsClientId=self.client)
        world = CollisionWorld(self.robot)
        bullet = load_bullet_robot(self.client)
        scene = Scene(self.kitchen, world, self.client)
        scene.populate(dict(initial_places), containers)
        self._executor = Executor(self.robot, world, scene, bullet, self.options.ik,
                                  self.options.paths, HOME.copy())

    def check(self, step: MotionStep) -> MotionVerdict:
        """Plan, execute and check one step; the scene keeps its after-state if feasible."""
        start = time.perf_counter()
        _validate(step)
        failure = self._unknown(step)
        if failure is None:
            failure = self._execute(step)
        seconds = time.perf_counter() - start
        if failure is None:
            return MotionVerdict(True, None, None, seconds)
        return MotionVerdict(False, failure.reason, failure.kind, seconds)

    def _unknown(self, step: MotionStep) -> Failure | None:
        names = [step.target, step.source, step.tool]
        if step.object not in self.scene.bodies and "mix" not in step.skills:
            names.insert(0, step.object)
        for name in names:
            if name is not None and name not in self.scene.bodies:
                return Failure(UNKNOWN, f"unknown object {name}")
        return None

    def _execute(self, step: MotionStep) -> Failure | None:
        executor = self._executor
        saved = executor.save()
        executor.subject = step.object
        planner = Planner(executor.scene)
        failure = None
        for phase in phases(planner, step):
            failure = executor.run(phase())
            if failure is not None:
                break
        if failure is None:
            failure = effect_failure(executor.scene, step, self.options.effect_tolerance)
        if failure is not None:
            executor.restore(saved)
        return failure

    def add_obstacle(self, name: str, size: tuple[float, float, float],
                     centre: tuple[float, float, float]) -> None:
        """A fixed box in the scene (until the next reset): clutter, a shelf, a wall."""
        if name in self.scene.bodies:
            raise InvalidInputError(f"obstacle name {name!r} is already in the scene")
        if min(size) <= 0:
            raise InvalidInputError(f"obstacle {name!r} needs a positive size, not {size}")
        self.scene.add_box(name, "obstacle", size, centre)

    def snapshot(self, path: Path) -> None:
        """The scene as a PNG (pybullet's TinyRenderer), written atomically."""
        render_png(self.client, Path(path))

    def close(self) -> None:
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __enter__(self) -> MotionChecker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _validate(step: MotionStep) -> None:
    if not step.skills:
        raise InvalidInputError(f"motion step for {step.object!r} names no skill")
    for skill in step.skills:
        if skill not in SKILLS:
            raise UnknownNameError(f"unknown skill {skill!r} in motion step for {step.object!r}")
    if not step.object or not step.target:
        raise InvalidInputError(f"motion step needs an object and a target: {step!r}")
