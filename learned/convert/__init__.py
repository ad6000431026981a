"""Converters: a recipe given as text becomes step lines (`domains.steps`).

Every backend answers the same call, `Converter.write_steps(task, attempt)`, with raw text
that should parse as step lines; the caller (`hybridplan`'s learning filter) parses,
lifts, compiles and validates it, and asks again with the next `attempt` when it fails.
Attempt 0 is the backend's most likely answer; later attempts sample, seeded by the
attempt number, so that a run is reproducible.
"""

from __future__ import annotations

from typing import Protocol

from domains.errors import HybridPlanError
from domains.steps import ConversionTask


class ConverterError(HybridPlanError):
    """A backend could not answer: the endpoint or model file it names, and why."""


class Converter(Protocol):
    """A backend that writes a recipe's step lines."""

    name: str

    def write_steps(self, task: ConversionTask, attempt: int) -> str:
        """The step lines of `task`'s recipe as text (attempt 0: the most likely answer)."""
        ...
