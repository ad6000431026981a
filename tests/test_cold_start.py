"""What keeps a first call short: the knowledge base's vectors shipped with the model (the
same numbers MiniLM gives, covering every name, used before anything is encoded), and
beam search without torch.unravel_index (whose first call imports sympy)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import torch

from domains.cooking.catalogue import CATALOGUE
from hybridplan.resolve import NameResolver
from learned.embedding_cache import EmbeddingCache, atomic_save
from learned.encoders import get_encoder
from learned.shipped_embeddings import ENCODERS, SHIPPED, knowledge_names, shipped_vectors

ROOT = Path(__file__).resolve().parents[1]


def test_the_shipped_file_covers_every_name_and_stays_small():
    names = knowledge_names()
    for encoder in ENCODERS:
        assert set(shipped_vectors(encoder)) == set(names), (
            f"{SHIPPED.name} is stale for {encoder}: run python -m learned.shipped_embeddings")
    assert SHIPPED.stat().st_size < 1.5e6


@pytest.mark.parametrize("encoder_name", ENCODERS)
def test_shipped_vectors_are_what_minilm_gives(encoder_name):
    names = knowledge_names()[::25]  # a sample across the alphabet
    fresh = get_encoder(encoder_name).encode(names)
    shipped = torch.stack([shipped_vectors(encoder_name)[n] for n in names])
    # the same numbers but for padding in a batch, which moves the last bits
    assert torch.allclose(fresh, shipped, atol=1e-5, rtol=0)


def test_vectors_of_another_minilm_version_are_ignored(tmp_path):
    stale = tmp_path / "stale.pt"
    atomic_save({"package_version": "0.0.0", "names": ["bread"], "vectors": {"minilm": torch.ones(1, 384)}},
                stale)
    assert shipped_vectors("minilm", stale) == {}
    assert shipped_vectors("hash", SHIPPED) == {}


class Counting:
    name, dim = "minilm", 384

    def __init__(self) -> None:
        self.calls: list[list[str]] = []

    def encode(self, phrases):
        self.calls.append(list(phrases))
        return torch.zeros(len(phrases), 384)


def test_a_cache_encodes_only_what_is_neither_cached_nor_shipped(tmp_path):
    counting = Counting()
    cache = EmbeddingCache("minilm", root=tmp_path, factory=lambda _: counting)
    mine = torch.full((384,), 2.0)
    cache.vectors["bread"] = mine  # as the checkpoint's vectors are: they win over the shipped ones
    out = cache.embed(["bread", "ham", "brie"])
    assert counting.calls == [["brie"]]
    assert torch.equal(out[0], mine) and torch.equal(out[1], shipped_vectors("minilm")["ham"])
    assert counting.calls == [["brie"]] and not cache.embed(["ham", "brie"]).isnan().any()


def test_the_resolver_matches_catalogue_names_without_starting_minilm(tmp_path):
    resolver = NameResolver()
    resolver.cache = EmbeddingCache("minilm-mean", root=tmp_path,
                                    factory=lambda _: pytest.fail("MiniLM must not start"))
    match = resolver.nearest("margarine", [n for n in CATALOGUE if n != "margarine"])
    assert match.name.endswith("butter") and 0 < match.similarity < 1


def test_a_beam_search_imports_no_sympy():
    code = ("import sys, torch; from learned.decode import load_proposer; "
            "load_proposer().propose('club sandwich', ['bread', 'ham', 'turkey'], beams=3); "
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def test_a_cache_of_the_earlier_format_still_reads(tmp_path):
    atomic_save({"milk": torch.ones(4), "egg": torch.zeros(4)}, tmp_path / "count.pt")
    again = EmbeddingCache("count", root=tmp_path, shipped=None,
                           factory=lambda _: pytest.fail("must not encode"))
    assert torch.equal(again.embed(["egg", "milk"]), torch.stack([torch.zeros(4), torch.ones(4)]))
