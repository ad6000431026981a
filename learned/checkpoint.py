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
_FIELDS = ("config", "vocab", "encoder", "state_dict", "embeddings")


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


def set_meta(path: Path, key: str, value: object) -> Path:
    """Rewrite the checkpoint at `path` with `meta[key] = value`, its weights as stored."""
    data = _read(Path(path))
    data["meta"] = {**data.get("meta", {}), key: value}
    atomic_save(data, Path(path))
    return Path(path)


def load_checkpoint(path: Path) -> Checkpoint:
    """The proposer saved at `path`; InvalidInputError, naming the file, for anything else."""
    path = Path(path)
    if not path.is_file():
        raise UnknownNameError(f"no checkpoint at {path}")
    data = _read(path)
    try:
        model = build_model(config_from_dict(data["config"]))
        model.load_state_dict({k: v.float() if v.is_floating_point() else v
                               for k, v in data["state_dict"].items()})
        vocab = Vocab.from_dict(data["vocab"])
        embeddings = {k: v.float() for k, v in data["embeddings"].items()}
    except (AttributeError, KeyError, TypeError, ValueError, RuntimeError) as error:
        raise InvalidInputError(f"{path} is not a proposer checkpoint this version can load: "
                                f"{_reason(error)}") from error
    model.eval()
    return Checkpoint(model, vocab, data["encoder"], embeddings, data.get("meta", {}))


def _read(path: Path) -> dict:
    """The stored dict, with every field a checkpoint must hold."""
    try:
        data = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises many kinds for a file it cannot unpickle
        raise InvalidInputError(f"{path} is not a proposer checkpoint: torch cannot read it "
                                f"({_reason(error)})") from error
    missing = [f for f in _FIELDS if not isinstance(data, dict) or f not in data]
    if missing:
        raise InvalidInputError(f"{path} is not a proposer checkpoint: it holds no {', '.join(missing)}")
    return data


def _reason(error: BaseException) -> str:
    """An error's cause in one line: torch's messages run to paragraphs of advice."""
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    for i, line in enumerate(lines[:-1]):
        if line.endswith("WeightsUnpickler error:"):  # what a weights-only load could not read
            return lines[i + 1]
    if not lines:
        return type(error).__name__
    first = lines[0].split(". ")[0]
    return f"{first} {lines[1]}" if first.endswith(":") and len(lines) > 1 else first
