"""The paper's two augmentations of a recipe's subgoal sequence.

Object replacement swaps an ingredient for a substitute that fills the same role (butter ->
margarine), so the model learns roles rather than names. Order replacement swaps two
adjacent subgoals that do the same thing to different, independent objects (put the onion
on the board, put the carrot on the board), so the model does not learn one arbitrary order.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence

from domains.core import Subgoal

# Stand-ins a role drawn from the catalogue gets, as the hand-written roles have three to five.
ALTERNATIVES = 4


def rename(subgoals: Sequence[Subgoal], mapping: Mapping[str, str]) -> tuple[Subgoal, ...]:
    """Every subgoal with objects and targets renamed by `mapping` (exact names only)."""
    return tuple(Subgoal(s.actions, mapping.get(s.object, s.object), s.relation,
                         mapping.get(s.target, s.target)) for s in subgoals)


def choose_replacements(roles: Mapping[str, Sequence[str]], taken: set[str],
                        held_out: frozenset[str], rng: random.Random,
                        force_held_out: bool) -> dict[str, str]:
    """A random subset of roles, each mapped to one alternative not already in the recipe.

    With `force_held_out`, one role that has a held-out alternative takes one; otherwise no
    held-out alternative is ever chosen (so training never sees one).
    """
    mapping: dict[str, str] = {}
    used = set(taken)
    forced: str | None = None
    if force_held_out:
        options = sorted(r for r, alts in roles.items()
                         if any(a in held_out and a not in used for a in alts))
        if options:
            forced = rng.choice(options)
            alt = rng.choice(sorted(a for a in roles[forced] if a in held_out and a not in used))
            mapping[forced] = alt
            used.add(alt)
    for role in sorted(roles):
        if role == forced or rng.random() < 0.5:
            continue
        alts = sorted(a for a in roles[role] if a not in used and (force_held_out or a not in held_out))
        if alts:
            mapping[role] = rng.choice(alts)
            used.add(mapping[role])
    return mapping


def can_swap(first: Subgoal, second: Subgoal) -> bool:
    """Same actions and relation, different objects, and `second` does not act on or into
    `first`'s object (so neither depends on the other)."""
    return (first.actions == second.actions and first.relation == second.relation
            and first.object != second.object
            and second.object != first.object and second.target != first.object
            and first.target != second.object)


def swap_orders(subgoals: Sequence[Subgoal], rng: random.Random, tries: int) -> tuple[Subgoal, ...]:
    """Up to `tries` random adjacent swaps of independent subgoals."""
    steps = list(subgoals)
    for _ in range(tries if len(steps) > 1 else 0):
        i = rng.randrange(len(steps) - 1)
        if can_swap(steps[i], steps[i + 1]):
            steps[i], steps[i + 1] = steps[i + 1], steps[i]
    return tuple(steps)
