"""The records the motion checker exchanges with the pipeline: a grounded step and its verdict."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MotionStep:
    """One grounded symbolic action, as the pipeline passes it.

    `source` is where the object is before the step (a kitchen object, a package instance
    such as "jar#2", or an ingredient it lies on), None if it does not move; `relation` is
    "in"/"on", or "on"/"off" for switch, "open"/"closed" for open.
    """

    skills: tuple[str, ...]
    object: str
    source: str | None
    target: str
    relation: str
    tool: str | None = None


NO_IK, NO_PATH, COLLISION, EFFECT, UNKNOWN = ("no_ik", "no_path", "collision", "effect",
                                              "unknown_object")


@dataclass(frozen=True)
class MotionVerdict:
    """Feasible, or the first reason why not (`kind` is the machine-readable class)."""

    feasible: bool
    reason: str | None
    kind: str | None
    seconds: float


@dataclass(frozen=True)
class Failure:
    """Why a step's execution stopped: one of the verdict kinds and its message."""

    kind: str
    reason: str
