"""An on-disk cache of phrase embeddings, keyed by encoder name and phrase.

Training and evaluation embed the same few hundred names again and again; encoding them
once and reading them back keeps the language model out of the training loop entirely.
One file per encoder, replaced atomically so a crash never leaves half a cache.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import torch

from learned.encoders import TextEncoder, _check_phrases, get_encoder
from learned.shipped_embeddings import shipped_vectors

# HYBRIDPLAN_CACHE_DIR moves the caches out of the checkout (a read-only install, or a
# benchmark of a first call on a fresh machine).
CACHE_DIR = Path(os.environ.get("HYBRIDPLAN_CACHE_DIR")
                 or Path(__file__).resolve().parents[1] / "data" / "cache")
DEFAULT_ROOT = CACHE_DIR / "embeddings"


def _file_for(root: Path, encoder_name: str) -> Path:
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", encoder_name).strip("_")
    return root / f"{safe}.pt"


def atomic_save(obj: object, path: Path) -> None:
    """torch.save to a temporary file beside `path`, then rename over it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    os.close(fd)
    try:
        torch.save(obj, tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _write(vectors: dict[str, torch.Tensor], path: Path) -> None:
    """The cache as one matrix and its row names: loading hundreds of small tensors from a
    dict took 0.1 to 0.25 s of every cold call, one matrix a few milliseconds."""
    names = list(vectors)
    atomic_save({"names": names, "vectors": torch.stack([vectors[n].float() for n in names])}, path)


def _read(path: Path) -> dict[str, torch.Tensor]:
    """What _write wrote, or a cache of the earlier format (a dict of phrase -> vector)."""
    stored = torch.load(path, map_location="cpu", weights_only=True)
    if isinstance(stored.get("names"), list) and isinstance(stored.get("vectors"), torch.Tensor):
        return dict(zip(stored["names"], stored["vectors"], strict=True))
    return stored


@dataclass
class EmbeddingCache:
    """Phrase -> vector for one encoder. The encoder is built only when a phrase is missing,
    so a warm cache never loads the language model. `root=None` keeps it in memory only.
    A phrase missing from the cache is looked up in `shipped` (name -> vector; by default
    the knowledge base's names shipped beside the model) before anything is encoded."""

    encoder_name: str
    root: Path | None = DEFAULT_ROOT
    factory: Callable[[str], TextEncoder] = get_encoder
    shipped: Callable[[str], dict[str, torch.Tensor]] | None = shipped_vectors
    vectors: dict[str, torch.Tensor] = field(default_factory=dict)
    _encoder: TextEncoder | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        path = self.path
        if path is not None and path.exists():
            self.vectors.update(_read(path))

    @property
    def path(self) -> Path | None:
        return None if self.root is None else _file_for(Path(self.root), self.encoder_name)

    @property
    def encoder(self) -> TextEncoder:
        if self._encoder is None:
            self._encoder = self.factory(self.encoder_name)
        return self._encoder

    def embed(self, phrases: Sequence[str]) -> torch.Tensor:
        """(len(phrases), dim) float32; encodes and stores only the phrases not cached yet."""
        phrases = _check_phrases(phrases)
        missing = sorted({p for p in phrases if p not in self.vectors})
        if missing and self.shipped is not None:
            known = self.shipped(self.encoder_name)
            self.vectors.update({p: known[p] for p in missing if p in known})
            missing = [p for p in missing if p not in known]
        if missing:
            encoded = self.encoder.encode(missing)
            self.vectors.update({p: v.clone() for p, v in zip(missing, encoded, strict=True)})
            if self.path is not None:
                _write(self.vectors, self.path)
        if not phrases:
            return torch.zeros(0, self.dim)
        return torch.stack([self.vectors[p] for p in phrases]).float()

    @property
    def dim(self) -> int:
        if self.vectors:
            return int(next(iter(self.vectors.values())).shape[-1])
        return self.encoder.dim
