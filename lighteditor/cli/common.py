"""What the command line's modules share: the one error they raise (printed as one line,
exit 1), argument types, reading a preset, a renderer on the shared headless context."""

from __future__ import annotations

import argparse

__all__ = ["CliError", "load_preset", "renderer", "size_arg"]


class CliError(Exception):
    pass


def size_arg(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 640x360, got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"size must be between 1x1 and 16384x16384, got {text!r}")
    return w, h


def load_preset(path: str):
    from ..api import PresetError, load

    try:
        return load(path)
    except PresetError as e:
        raise CliError(str(e)) from None


def renderer():
    """A renderer of its own (bench sets its strategy) on the API's shared headless context."""
    from ..api import NoContextError, _context
    from ..gpu.renderer import Renderer, RenderError

    try:
        return Renderer(_context())
    except (NoContextError, RenderError) as e:
        raise CliError(str(e)) from None
