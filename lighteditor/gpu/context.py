"""GL contexts: the headless one the CLI, the API and the tests draw in, and making ours
current before drawing (a window or a second context may be current in this process)."""

from __future__ import annotations

import moderngl
import moderngl_window

__all__ = ["RenderError", "activate", "create_headless_context"]


class RenderError(RuntimeError):
    """A scene the GPU cannot draw (too many lights, shader failure)."""


def create_headless_context() -> moderngl.Context:
    """A standalone GL 3.3+ context on EGL (llvmpipe here, the GPU where there is one)."""
    try:
        return moderngl.create_standalone_context(require=330, backend="egl")
    except Exception as first:  # noqa: BLE001 - report both failures
        try:
            return moderngl.create_standalone_context(require=330)
        except Exception:  # noqa: BLE001
            raise RenderError(f"no OpenGL 3.3 context available (EGL: {first})") from None


def activate(ctx: moderngl.Context) -> None:
    """Make ``ctx`` current (another one in this process, a window or a second headless
    context, may have been made current since), and moderngl-window's active one, in which
    its geometry makes buffers and vertex arrays."""
    try:
        ctx.__enter__()
    except Exception:  # noqa: BLE001 - a window's detected context cannot always be entered
        pass
    try:
        current = moderngl_window.ctx()
    except ValueError:
        current = None
    if current is not ctx:
        moderngl_window.activate_context(ctx=ctx)
