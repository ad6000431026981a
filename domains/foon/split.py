"""The FOON-111 split: which recipes rules are developed on, and which are kept untouched.

Normalisation rules written while looking at a recipe fit that recipe; a rule is general
only if it also helps recipes nobody looked at while writing it. So the shared recipes are
split once, by a rule that reads nothing but the file names: order the files by the SHA-256
of their names and keep the first quarter (rounded) apart as `HELD_OUT`, never read while
rules are written; the rest are `DEVELOP`. Every FOON figure is reported on both parts.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable

DEVELOP = "develop"
HELD_OUT = "held-out"
HELD_OUT_SHARE = 0.25


def _key(name: str) -> str:
    return hashlib.sha256(name.encode("utf-8")).hexdigest()


def split_names(names: Iterable[str]) -> dict[str, str]:
    """Each file name -> DEVELOP or HELD_OUT. The same names always split the same way."""
    ordered = sorted(set(names), key=_key)
    held = set(ordered[:round(len(ordered) * HELD_OUT_SHARE)])
    return {name: HELD_OUT if name in held else DEVELOP for name in sorted(ordered)}
