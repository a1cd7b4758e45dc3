"""PNG output, written atomically through :func:`lighteditor.io.writes.atomic_write`."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from PIL import Image

from .writes import atomic_write


def save_png(image: np.ndarray, path: str | os.PathLike) -> Path:
    """Write an (H, W, 3) uint8 image; returns ``path``. Raises
    :class:`~lighteditor.io.writes.WriteError` (an OSError whose text is one line naming the file)."""
    atomic_write(path, lambda f: Image.fromarray(image).save(f, format="PNG"))
    return Path(path)
