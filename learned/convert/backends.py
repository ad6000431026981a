"""The converter backends by name, for the CLI's `--backend`.

Each entry builds a converter from keyword options (the CLI's flags, already parsed);
a new backend is one line in `BACKENDS`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from domains.errors import InvalidInputError, UnknownNameError
from learned.convert import Converter


def _local(**options: Any) -> Converter:
    from learned.convert.local_backend import LocalConverter

    return LocalConverter(**options)


def _openai(**options: Any) -> Converter:
    from learned.convert.openai_backend import OpenAIConverter

    return OpenAIConverter(**options)


def _rules(**options: Any) -> Converter:
    from learned.convert.rules import RulesConverter

    return RulesConverter(**options)


# Imported on demand: the local backend pulls in torch and transformers, the other the client.
BACKENDS: dict[str, Callable[..., Converter]] = {
    "local": _local,
    "openai": _openai,
    "rules": _rules,
}
# The rule-based converter is the default: on this kind of machine it is accepted by the
# filter far more often than the packaged 135M model and takes milliseconds, not minutes
# (docs/text.md). The language models are one option away.
DEFAULT_BACKEND = "rules"


def make_converter(backend: str, **options: Any) -> Converter:
    """The converter `backend` names, built with `options` (its constructor's arguments)."""
    if backend not in BACKENDS:
        raise UnknownNameError(f"unknown converter backend {backend!r}; choose one of "
                               f"{', '.join(sorted(BACKENDS))}")
    try:
        return BACKENDS[backend](**options)
    except TypeError as error:  # an option the backend does not take, or one it needs
        raise InvalidInputError(f"backend {backend!r}: {error}") from error
