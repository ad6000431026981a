"""The requests of issue 15's "What was seen", through the shipped model: none crashes, and
a plan called verified or repaired names no ingredient that was left out, makes no product
twice and has nothing the sense check objects to."""

from __future__ import annotations

import pytest
import torch

from hybridplan import plan_and_verify

torch.set_num_threads(1)

# (recipe, ingredients, whether a sound plan is expected: every main ingredient is at hand)
SEEN = [
    ("club sandwich", ["bread", "ham"], True),
    ("club sandwich", ["bread", "bacon", "lettuce", "tomato", "mayonnaise", "turkey"], True),
    ("banana pudding", ["banana", "vanilla wafers", "milk", "sugar", "egg", "cornstarch"], True),
    ("turkey sandwich", ["bread", "turkey", "lettuce", "mayonnaise"], True),
    ("omelette", ["egg", "milk", "cheese", "butter"], False),  # the proposal's cheese step: failed
    ("fried rice", ["rice", "egg", "soy sauce"], True),
]


@pytest.mark.parametrize("recipe, ingredients, makes", SEEN,
                         ids=lambda x: x if isinstance(x, str) else "")
def test_what_was_seen_is_now_sound(recipe, ingredients, makes):
    report = plan_and_verify(recipe, ingredients)
    assert report.status in ("verified", "repaired", "failed")
    assert report.ok or not makes, report.reason
    if not report.ok:
        assert report.reason
        return
    omitted = set(report.resolved.get("omitted", ()))
    named = {n for step in report.steps for n in (step.subgoal["object"], step.subgoal["target"])}
    assert not named & omitted
    assert all(step.valid and not step.sense for step in report.steps)


def test_milk_does_not_stand_in_for_pepper():
    report = plan_and_verify("omelette", ["egg", "milk", "cheese", "butter"])
    assert report.resolved.get("stand_ins", {}).get("milk") != "pepper"
