"""unified-planning's global environment, set once for many problems in one process."""

from __future__ import annotations

from unified_planning.shortcuts import get_environment


def quiet_environment() -> None:
    """No credits banner, and no error when two problems reuse an object name (each recipe
    compiles its own problem with the same vocabulary)."""
    environment = get_environment()
    environment.credits_stream = None
    environment.error_used_name = False
