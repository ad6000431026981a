"""Shared fixtures: one torch thread, and the public FOON data when it lies beside the checkout."""

from __future__ import annotations

from pathlib import Path

import pytest

FOON_DIR = Path(__file__).resolve().parents[1].parent / "shared" / "foon"


def pytest_configure(config: pytest.Config) -> None:
    try:
        import torch
    except ImportError:  # pragma: no cover - torch is a dependency
        return
    torch.set_num_threads(1)


@pytest.fixture(scope="session")
def foon_dir() -> Path:
    """../shared/foon, or a skip that says why."""
    if not (FOON_DIR / "subgraphs").is_dir():
        pytest.skip(f"FOON-111 data not found at {FOON_DIR} (it lies beside the checkout in CI)")
    return FOON_DIR
