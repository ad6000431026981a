"""The dataset builder and augmentations, on a small synthetic knowledge base defined here.

`synthetic_kb()` and `HashEncoder` are shared with the other tests/test_learned_*.py files.
"""

from __future__ import annotations

import random
import zlib
from dataclasses import dataclass

import pytest
import torch

from domains.core import Subgoal
from domains.errors import InvalidInputError
from learned.augment import can_swap, choose_replacements, swap_orders
from learned.dataset import DatasetOptions, build_dataset, dataset_card, load_dataset, save_dataset

P, POUR, MIX, HEAT, SW = ("pick-and-place",), ("pour",), ("mix",), ("heat",), ("switch",)


@dataclass(frozen=True)
class FakeRecipe:
    name: str
    split: str
    category: str
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]


def _pancake() -> FakeRecipe:
    s = [Subgoal(POUR, "flour", "in", "mixing bowl"), Subgoal(POUR, "milk", "in", "mixing bowl"),
         Subgoal(POUR, "egg", "in", "mixing bowl"), Subgoal(MIX, "flour", "in", "mixing bowl"),
         Subgoal(P, "frying pan", "on", "stove"), Subgoal(SW, "stove", "on", "stove"),
         Subgoal(POUR, "batter", "in", "frying pan"), Subgoal(HEAT, "batter", "in", "frying pan"),
         Subgoal(P, "batter", "on", "plate")]
    return FakeRecipe("pancake", "train", "breakfast", ("flour", "milk", "egg"), tuple(s))


def _salad() -> FakeRecipe:
    s = [Subgoal(P, "lettuce", "on", "cutting board"), Subgoal(("cut",), "lettuce", "on", "cutting board"),
         Subgoal(P, "lettuce", "in", "salad bowl"), Subgoal(P, "tomato", "in", "salad bowl"),
         Subgoal(POUR, "olive oil", "in", "salad bowl"), Subgoal(MIX, "lettuce", "in", "salad bowl")]
    return FakeRecipe("green salad", "train", "salad", ("lettuce", "tomato", "olive oil"), tuple(s))


def _toast() -> FakeRecipe:
    s = [Subgoal(P, "bread", "in", "toaster"), Subgoal(SW, "toaster", "on", "toaster"),
         Subgoal(P, "bread", "on", "plate"), Subgoal(("spread",), "butter", "on", "bread")]
    return FakeRecipe("buttered toast", "unseen", "breakfast", ("bread", "butter"), tuple(s))


def synthetic_kb() -> tuple[list[FakeRecipe], dict, frozenset[str]]:
    roles = {"pancake": {"milk": ("oat milk", "soy milk", "almond milk"),
                         "flour": ("rice flour", "spelt flour")},
             "green salad": {"lettuce": ("spinach", "kale", "arugula"), "olive oil": ("canola oil",)},
             "buttered toast": {"butter": ("margarine",)}}
    return [_pancake(), _salad(), _toast()], roles, frozenset({"almond milk", "arugula"})


class HashEncoder:
    """A deterministic stand-in for a language model: a seeded random vector per phrase."""

    def __init__(self, name: str = "hash", dim: int = 16) -> None:
        self.name, self.dim = name, dim

    def encode(self, phrases):
        rows = []
        for p in phrases:
            g = torch.Generator().manual_seed(zlib.crc32(p.encode()))
            rows.append(torch.randn(self.dim, generator=g))
        return torch.stack(rows) if rows else torch.zeros(0, self.dim)


def small_dataset(per_recipe: int = 50, seed: int = 0):
    recipes, roles, held = synthetic_kb()
    return build_dataset(recipes, roles, held, DatasetOptions(seed=seed, samples_per_recipe=per_recipe,
                                                              unseen_per_recipe=5))


def test_splits_respect_held_out_rules():
    recipes, roles, held = synthetic_kb()
    data = small_dataset(200)
    assert data.splits["train"] and data.splits["test"]
    assert all(not (held & set(s.ingredients)) for s in data.splits["train"])
    assert all(held & set(s.ingredients) for s in data.splits["test"])
    assert {s.recipe for s in data.splits["unseen"]} == {"buttered toast"}
    assert {s.recipe for s in data.splits["train"]} == {"pancake", "green salad"}
    ratio = len(data.splits["test"]) / (len(data.splits["train"]) + len(data.splits["test"]))
    assert 0.04 < ratio < 0.2


def test_substitution_renames_ingredients_and_subgoals_together():
    for s in small_dataset(100).splits["train"]:
        named = {n for g in s.subgoals for n in (g.object, g.target)}
        for role, alt in s.substitutions:
            assert alt in s.ingredients and role not in s.ingredients
            assert alt in named and role not in named


def test_deterministic_by_seed_and_shuffled():
    a, b, c = small_dataset(seed=3), small_dataset(seed=3), small_dataset(seed=4)
    assert a.splits == b.splits
    assert a.splits != c.splits
    orders = {s.ingredients for s in a.splits["train"] if s.recipe == "pancake" and not s.substitutions}
    assert len(orders) > 1


def test_order_replacement_only_swaps_independent_steps():
    recipe = synthetic_kb()[0][0]
    rng = random.Random(0)
    seen = set()
    for _ in range(200):
        steps = swap_orders(recipe.subgoals, rng, 6)
        assert sorted(map(str, steps)) == sorted(map(str, recipe.subgoals))
        for obj in {g.object for g in recipe.subgoals}:
            assert [g for g in steps if g.object == obj] == [g for g in recipe.subgoals if g.object == obj]
        seen.add(steps)
    assert len(seen) > 1
    assert not can_swap(Subgoal(POUR, "a", "in", "bowl"), Subgoal(POUR, "a", "in", "pan"))
    assert not can_swap(Subgoal(POUR, "a", "in", "bowl"), Subgoal(POUR, "b", "in", "a"))
    assert not can_swap(Subgoal(POUR, "a", "in", "bowl"), Subgoal(MIX, "b", "in", "bowl"))
    assert can_swap(Subgoal(POUR, "a", "in", "bowl"), Subgoal(POUR, "b", "in", "bowl"))


def test_replacements_never_pick_held_out_unless_forced():
    roles = {"milk": ("oat milk", "almond milk")}
    rng = random.Random(1)
    for _ in range(100):
        forbidden = frozenset({"almond milk"})
        assert "almond milk" not in choose_replacements(roles, {"milk"}, forbidden, rng, False).values()
        assert choose_replacements(roles, {"milk"}, forbidden, rng, True) == {"milk": "almond milk"}


def test_vocab_holds_products_and_kitchen_but_not_test_names():
    data = small_dataset()
    assert "batter" in data.vocab.fixed and "stove" in data.vocab.fixed
    assert "almond milk" not in data.vocab.fixed and "flour" not in data.vocab.fixed
    assert ("pour",) in data.vocab.action_sets


def test_save_load_round_trip_and_card(tmp_path):
    data = small_dataset()
    folder = save_dataset(data, tmp_path)
    assert load_dataset(folder).splits == data.splits
    card = dataset_card(data, "pytest")
    assert "| train |" in card and "almond milk" in card


def test_bad_knowledge_base_is_named():
    recipes, roles, held = synthetic_kb()
    with pytest.raises(InvalidInputError, match="empty"):
        build_dataset([], roles, held)
    with pytest.raises(InvalidInputError, match="pancake"):
        build_dataset([recipes[0], recipes[0]], roles, held)
