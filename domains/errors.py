"""The errors a user can cause. Every one names the bad input in its message.

The CLI turns any `HybridPlanError` into exit code 2 and one line, never a traceback.
"""

from __future__ import annotations


class HybridPlanError(Exception):
    """Base of every error that bad input (not a bug) can raise."""


class FoonFormatError(HybridPlanError):
    """A FOON text file is malformed; the message names the file and the line."""

    def __init__(self, source: str, line: int, message: str) -> None:
        super().__init__(f"{source}:{line}: {message}")
        self.source = source
        self.line = line


class UnsupportedMotionError(HybridPlanError):
    """A FOON motion that no robot skill covers."""

    def __init__(self, motion: str, where: str = "") -> None:
        suffix = f" (in {where})" if where else ""
        super().__init__(f"unsupported motion {motion!r}{suffix}: no robot skill maps it")
        self.motion = motion


class UnknownNameError(HybridPlanError):
    """A recipe, ingredient, object, skill or model name that nothing knows."""


class InvalidInputError(HybridPlanError):
    """Input of the wrong shape: empty, blank, duplicated, too large or of the wrong type."""


class CompileError(HybridPlanError):
    """A recipe or plan cannot be compiled into a planning problem."""
