"""Saving and loading proposer checkpoints.

A shipped checkpoint holds fp16 weights, the model config, the encoder's name, the
vocabularies and the frozen embeddings of every name it trained on, so loading it never
has to start the language model. The optimizer state for resuming lives in a separate,
git-ignored file beside the dataset cache.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import torch

from domains.errors import InvalidInputError, UnknownNameError
from learned.baselines import build_model
from learned.dataset import ROOT, Vocab
from learned.embedding_cache import atomic_save
from learned.model import ModelConfig, Proposal

MODELS_DIR = ROOT / "data" / "models"
DEFAULT_CHECKPOINT = MODELS_DIR / "ours.pt"
# the shipped model retrained on pseudo-data (Table I's Pseudo column, after; docs/pseudo.md)
PSEUDO_CHECKPOINT = MODELS_DIR / "ours-pseudo.pt"

# what the models of configs written before these fields existed had
_LEGACY = {"step_positions": False, "gate_reads_query": False, "object_records": False}


def config_from_dict(stored: dict) -> ModelConfig:
    """A stored config; a field it predates takes the value its model was trained with."""
    return ModelConfig(**{**_LEGACY, **stored})


@dataclass
class Checkpoint:
    model: Proposal
    vocab: Vocab
    encoder: str
    embeddings: dict[str, torch.Tensor]
    meta: dict = field(default_factory=dict)


def resume_path(out: Path) -> Path:
    """Where the optimizer state for resuming training towards `out` is kept: beside it
    (data/models/.gitignore keeps it out of the repository)."""
    out = Path(out)
    return out.with_name(out.name + ".resume")


def save_checkpoint(path: Path, ckpt: Checkpoint) -> Path:
    weights = {k: (v.half() if v.is_floating_point() else v) for k, v in ckpt.model.state_dict().items()}
    atomic_save({"config": ckpt.model.config.to_dict(), "vocab": ckpt.vocab.to_dict(),
                 "encoder": ckpt.encoder, "state_dict": weights,
                 "embeddings": {k: v.half() for k, v in ckpt.embeddings.items()},
                 "meta": ckpt.meta}, Path(path))
    return Path(path)


def load_checkpoint(path: Path) -> Checkpoint:
    path = Path(path)
    if not path.is_file():
        raise UnknownNameError(f"no checkpoint at {path}")
    try:
        data = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # a file that is not a torch checkpoint
        raise InvalidInputError(f"{path} is not a proposer checkpoint: {error}") from error
    model = build_model(config_from_dict(data["config"]))
    model.load_state_dict({k: v.float() if v.is_floating_point() else v
                           for k, v in data["state_dict"].items()})
    model.eval()
    return Checkpoint(model, Vocab.from_dict(data["vocab"]), data["encoder"],
                      {k: v.float() for k, v in data["embeddings"].items()}, data.get("meta", {}))
