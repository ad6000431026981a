"""The recipe a request is asked as: itself where the model trained on it, else the
nearest authored recipe (learned/known_recipes.py)."""

from __future__ import annotations

import torch

from domains.core import Subgoal
from learned.dataset import Sample
from learned.known_recipes import KnownRecipes, known_recipes

# names -> fixed 2-d directions, so that which is nearest is plain to read
VECTORS = {"tomato soup": (1.0, 0.0), "fruit salad": (0.0, 1.0), "potato leek soup": (0.9, 0.2),
           "caprese salad": (0.3, 0.95), "best black beans": (0.95, 0.05)}


def _embed(names: list[str]) -> torch.Tensor:
    return torch.tensor([VECTORS[n] for n in names])


KNOWN = KnownRecipes(frozenset({"tomato soup", "fruit salad", "best black beans"}),
                     ("fruit salad", "tomato soup"))


def test_a_recipe_never_trained_on_is_asked_as_the_nearest_authored_one():
    asked = KNOWN.planned_as(["potato leek soup", "caprese salad"], _embed)
    assert asked == ["tomato soup", "fruit salad"]


def test_a_recipe_trained_on_is_asked_as_itself_even_when_not_authored():
    # a FOON reading's name, trained on: asked as itself, not as the tomato soup it embeds near
    asked = KNOWN.planned_as(["best black beans", "fruit salad"], _embed)
    assert asked == ["best black beans", "fruit salad"]


def test_without_authored_recipes_every_name_is_asked_as_given():
    foon_only = KnownRecipes(frozenset({"best black beans"}), ())
    assert foon_only.planned_as(["potato leek soup"], _embed) == ["potato leek soup"]


def _sample(recipe: str, defined: tuple[str, ...] = ()) -> Sample:
    return Sample(recipe, ("salt",), (Subgoal(("sprinkle",), "salt", "in", "pot"),), "train", (), defined)


def test_known_recipes_are_the_training_splits_and_the_authored_ones_carry_no_reading():
    train = [_sample("tomato soup"), _sample("best black beans", ("pot",)), _sample("tomato soup")]
    known = known_recipes(train)
    assert known == KnownRecipes(frozenset({"tomato soup", "best black beans"}), ("tomato soup",))
    assert KnownRecipes.from_dict(known.to_dict()) == known


def test_a_fine_tuned_model_still_knows_what_its_initial_weights_knew():
    tuned = known_recipes([_sample("a web stew", ("pot",))], init=KNOWN)
    assert tuned.trained == KNOWN.trained | {"a web stew"}
    assert tuned.authored == KNOWN.authored
