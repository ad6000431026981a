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


def _written(path, data: bytes):
    path.write_bytes(data)
    return path


def _saved(path, data):
    import torch

    torch.save(data, path)
    return path


def _shipped_data():
    import torch

    return torch.load(DEFAULT_CHECKPOINT, map_location="cpu", weights_only=True)


@pytest.mark.parametrize("make, says", [
    (lambda p: _written(p, b"not a checkpoint\n"), "torch cannot read it (Unsupported operand"),
    (lambda p: _written(p, DEFAULT_CHECKPOINT.read_bytes()[:1000]), "failed reading zip archive"),
    (lambda p: _saved(p, {"a": 1}), "it holds no config, vocab, encoder, state_dict, embeddings"),
    (lambda p: _saved(p, [1, 2]), "it holds no config"),
    (lambda p: _saved(p, {**_shipped_data(), "state_dict": {}}), "Missing key(s) in state_dict"),
    (lambda p: _saved(p, {**_shipped_data(), "config": {"kind": "ours", "bogus": 1}}), "'bogus'"),
])
def test_a_file_that_is_not_a_checkpoint_is_named_in_one_line(tmp_path, make, says):
    from domains.errors import InvalidInputError
    from learned.checkpoint import load_checkpoint

    path = make(tmp_path / "model.pt")
    with pytest.raises(InvalidInputError) as caught:
        load_checkpoint(path)
    message = str(caught.value)
    assert str(path) in message and says in message and "\n" not in message, message
