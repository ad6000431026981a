"""The project's own cooking knowledge base, as the proposer's trainer takes it."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from domains.errors import HybridPlanError


def cooking_knowledge() -> tuple[Sequence, Mapping, frozenset[str]]:
    """(recipes, substitution roles, held-out substitutes) from domains.cooking."""
    try:
        from domains.cooking.recipes import load_recipes
        from domains.cooking.substitutions import HELD_OUT, ROLES
    except ImportError as error:
        raise HybridPlanError(f"the cooking knowledge base is not available: {error}") from error
    return load_recipes(), ROLES, frozenset(HELD_OUT)
