"""pybullet, imported and used without writing to standard output.

pybullet's C code prints its build time on import and URDF warnings on load straight to
file descriptor 1, which would corrupt `hybridplan plan --format json`; `quiet()` sends
them to standard error instead.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def quiet() -> Iterator[None]:
    """Point file descriptor 1 at standard error for the duration."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


with quiet():
    import pybullet as p  # noqa: E402

__all__ = ["p", "quiet"]
