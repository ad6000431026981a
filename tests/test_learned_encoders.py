"""Text encoders and the embedding cache, offline: the packaged MiniLM, and BERT,
DistilBERT and CLIP loaders on tiny random models saved to tmp_path with a local vocabulary."""

from __future__ import annotations

import pytest
import torch

from domains.errors import InvalidInputError, UnknownNameError
from learned.embedding_cache import EmbeddingCache
from learned.encoders import get_encoder

WORDS = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", "milk", "oat", "flour", "rice", "bowl", "hot"]


def _bert_tokenizer(folder):
    from transformers import BertTokenizer

    (folder / "vocab.txt").write_text("\n".join(WORDS) + "\n")
    BertTokenizer(str(folder / "vocab.txt")).save_pretrained(folder)


def _save_tiny(folder, family: str) -> str:
    folder.mkdir()
    if family == "bert":
        from transformers import BertConfig, BertModel

        BertModel(BertConfig(vocab_size=len(WORDS), hidden_size=16, num_hidden_layers=1,
                             num_attention_heads=2, intermediate_size=32)).save_pretrained(folder)
        _bert_tokenizer(folder)
    elif family == "distilbert":
        from transformers import DistilBertConfig, DistilBertModel

        DistilBertModel(DistilBertConfig(vocab_size=len(WORDS), dim=16, n_layers=1, n_heads=2,
                                         hidden_dim=32)).save_pretrained(folder)
        _bert_tokenizer(folder)
    else:
        from transformers import CLIPTextConfig, CLIPTextModelWithProjection

        config = CLIPTextConfig(vocab_size=len(WORDS), hidden_size=16, intermediate_size=32,
                                num_hidden_layers=1, num_attention_heads=2, projection_dim=8,
                                max_position_embeddings=32, eos_token_id=3, bos_token_id=2, pad_token_id=0)
        CLIPTextModelWithProjection(config).save_pretrained(folder)
        _bert_tokenizer(folder)
    return str(folder)


@pytest.mark.parametrize("family,dim", [("bert", 16), ("distilbert", 16), ("clip", 8)])
def test_transformers_loaders_work_offline_on_tiny_models(tmp_path, family, dim):
    encoder = get_encoder(f"{family}:{_save_tiny(tmp_path / family, family)}")
    out = encoder.encode(["oat milk", "rice flour", "hot bowl"])
    assert out.shape == (3, dim) and out.dtype == torch.float32 and not out.requires_grad
    assert torch.allclose(out, encoder.encode(["oat milk", "rice flour", "hot bowl"]))
    assert not torch.allclose(out[0], out[1])
    assert not any(p.requires_grad for p in encoder.model.parameters())


def test_mean_pooling_differs_from_cls(tmp_path):
    path = _save_tiny(tmp_path / "b", "bert")
    cls, mean = get_encoder(f"bert:{path}"), get_encoder(f"bert:{path}:mean")
    assert not torch.allclose(cls.encode(["oat milk"]), mean.encode(["oat milk"]))


def test_packaged_minilm_embeds_similar_names_close():
    encoder = get_encoder("minilm")
    v = torch.nn.functional.normalize(encoder.encode(["butter", "margarine", "stove"]), dim=-1)
    assert encoder.dim == 384 and v.shape == (3, 384)
    assert v[0] @ v[1] > v[0] @ v[2]


def test_unknown_encoder_and_bad_phrases_are_named():
    with pytest.raises(UnknownNameError, match="word2vec"):
        get_encoder("word2vec")
    with pytest.raises(InvalidInputError, match="42"):
        EmbeddingCache("x", root=None, factory=lambda n: None).embed(["a", 42])


class CountingEncoder:
    name, dim = "count", 4

    def __init__(self) -> None:
        self.calls: list[list[str]] = []

    def encode(self, phrases):
        self.calls.append(list(phrases))
        return torch.stack([torch.full((4,), float(len(p))) for p in phrases])


def test_cache_encodes_each_phrase_once_and_persists(tmp_path):
    enc = CountingEncoder()
    cache = EmbeddingCache("count/v1", root=tmp_path, factory=lambda n: enc)
    first = cache.embed(["milk", "flour", "milk"])
    assert first.shape == (3, 4) and enc.calls == [["flour", "milk"]]
    cache.embed(["milk", "egg"])
    assert enc.calls[-1] == ["egg"]
    assert list(tmp_path.iterdir()) == [cache.path] and not list(tmp_path.glob("*.tmp"))
    again = EmbeddingCache("count/v1", root=tmp_path, factory=lambda n: pytest.fail("must not encode"))
    assert torch.equal(again.embed(["egg", "milk"]), torch.tensor([[3.0] * 4, [4.0] * 4]))
