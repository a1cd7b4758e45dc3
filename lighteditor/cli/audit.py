"""``lighteditor audit PRESET [--size WxH] [--json]``: each light's visible footprint
(lighteditor/audit/footprint.py): a table, lights with no visible effect marked, or one JSON object."""

from __future__ import annotations

import json

from .common import CliError, load_preset, renderer, size_arg

__all__ = ["add_audit_parser", "run_audit"]


def add_audit_parser(sub) -> None:
    a = sub.add_parser("audit", help="which lights visibly change the image, and by how much")
    a.add_argument("preset")
    a.add_argument("--size", type=size_arg, default=(640, 360), help="WxH (default 640x360)")
    a.add_argument("--json", action="store_true", help="one JSON object instead of the table")


def run_audit(args) -> int:
    from ..footprints import audit
    from ..gpu.renderer import RenderError

    preset = load_preset(args.preset)
    try:
        result = audit(renderer(), preset, args.size)
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    print(json.dumps(result.to_dict()) if args.json else result.table())
    return 0
