"""What the command line's modules share: the one error they raise (printed as one line,
exit 1), argument types, reading a preset, a renderer on the shared headless context."""

from __future__ import annotations

import argparse

__all__ = ["CliError", "add_export_args", "add_import_args", "check_export_args", "check_import_args", "load_preset",
           "renderer", "size_arg"]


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
    from ..api.rendering import NoContextError, _context
    from ..gpu.renderer import Renderer, RenderError

    try:
        return Renderer(_context())
    except (NoContextError, RenderError) as e:
        raise CliError(str(e)) from None


# ---- export-gltf / export-usd and import-gltf / import-usd share their options ----------
def add_export_args(p, output: str, into: str, in_place: str) -> None:
    """PRESET, -o, --into SCENE, --in-place (the help of each as the format says it)."""
    p.add_argument("preset")
    p.add_argument("-o", "--output", required=True, help=output)
    p.add_argument("--into", metavar="SCENE", help=into)
    p.add_argument("--in-place", action="store_true", help=in_place)


def check_export_args(args) -> None:
    if args.in_place and not args.into:
        raise CliError("--in-place goes with --into SCENE")


def add_import_args(p, source: str, scene: str, camera_metavar: str, camera: str) -> None:
    """The file (``source``), -o, --into, --scene, --camera."""
    p.add_argument(source)
    p.add_argument("-o", "--output", required=True, help="preset file to write")
    p.add_argument("--into", help="add the lights to this preset (default: a new preset)")
    p.add_argument("--scene", action="store_true", help=scene)
    p.add_argument("--camera", metavar=camera_metavar, help=camera)


def check_import_args(args) -> None:
    if args.camera and not args.scene:
        raise CliError("--camera goes with --scene")
    if args.scene and args.into:
        raise CliError("--scene makes a preset of its own: not with --into")
