"""Pictures of the scene: pybullet's TinyRenderer (headless) to PNG, written atomically.

The PNG encoder is the standard library's zlib, so pictures need no imaging package.
"""

from __future__ import annotations

import os
import struct
import tempfile
import zlib
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from verify.motion.bullet import p

WIDTH, HEIGHT = 480, 360


def render(client: int, width: int = WIDTH, height: int = HEIGHT) -> np.ndarray:
    """An RGB image (height, width, 3) looking at the table from the front left."""
    view = p.computeViewMatrix(cameraEyePosition=(1.45, 0.9, 1.1),
                               cameraTargetPosition=(0.25, 0.0, 0.05),
                               cameraUpVector=(0, 0, 1), physicsClientId=client)
    projection = p.computeProjectionMatrixFOV(55, width / height, 0.05, 5.0,
                                              physicsClientId=client)
    _, _, rgba, _, _ = p.getCameraImage(width, height, view, projection,
                                        renderer=p.ER_TINY_RENDERER, physicsClientId=client)
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]


def encode_png(rgb: np.ndarray) -> bytes:
    """A truecolour 8-bit PNG of an (h, w, 3) uint8 array."""
    height, width, _ = rgb.shape
    rows = b"".join(b"\x00" + rgb[y].tobytes() for y in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b""))


def write_atomic(path: Path, data: bytes) -> None:
    """Write to a temporary file beside `path`, then rename, so readers never see half."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def render_png(client: int, path: Path) -> None:
    write_atomic(path, encode_png(render(client)))


def save_after_steps(check: Callable, snapshot: Callable[[Path], None], steps: Iterable,
                     folder: Path, chosen: set[int] | None = None) -> list:
    """Check each step; after each chosen one (all when None) save `step_NN.png` in folder.

    `check` and `snapshot` are a MotionChecker's methods; the verdicts are returned.
    """
    verdicts = []
    for index, step in enumerate(steps):
        verdicts.append(check(step))
        if chosen is None or index in chosen:
            snapshot(Path(folder) / f"step_{index:02d}.png")
    return verdicts
