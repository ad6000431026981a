"""The shipped checkpoint: small, quick to load, and it plans with a held-out substitute."""

from __future__ import annotations

import time

import pytest

from learned.checkpoint import DEFAULT_CHECKPOINT
from learned.decode import load_proposer


@pytest.fixture(scope="module")
def shipped():
    assert DEFAULT_CHECKPOINT.is_file(), \
        f"the shipped checkpoint {DEFAULT_CHECKPOINT} is missing: run `hybridplan train`"
    began = time.perf_counter()
    proposer = load_proposer()
    return proposer, time.perf_counter() - began


def test_shipped_checkpoint_is_small_and_loads_fast(shipped):
    proposer, seconds = shipped
    assert DEFAULT_CHECKPOINT.stat().st_size < 30e6
    assert seconds < 2.0, f"loading took {seconds:.2f} s"
    config = proposer.model.config
    assert config.kind == "ours" and config.hidden == 512 and config.object_records


def test_club_sandwich_uses_a_held_out_substitute(shipped):
    from domains.cooking.substitutions import HELD_OUT

    proposer, _ = shipped
    assert "gouda" in HELD_OUT
    ingredients = ["bread", "bacon", "tomato", "gouda", "mayonnaise", "lettuce", "turkey", "ham"]
    [best] = proposer.propose("club sandwich", ingredients)
    objects = [g.object for g in best.subgoals]
    assert "gouda" in objects and "cheddar cheese" not in objects
    assert 15 <= len(best.subgoals) <= 40
    assert {g.object for g in best.subgoals} >= {"bread", "bacon", "lettuce"}
