"""``lighteditor import-usd`` and ``export-usd``: a USD stage's UsdLux lights (or the stage
whole, ``--scene``) as a preset, and a preset's lights as a USD layer, alone or over the
user's stage (``--into``: docs/interop.md, "USD"). Without usd-core each says in one line
how to install it."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

from .common import (
    CliError,
    add_export_args,
    add_import_args,
    check_export_args,
    check_import_args,
    load_preset,
)


def add_usd_parsers(sub) -> None:
    e = sub.add_parser("export-usd", help="write a preset's lights as a USD layer (UsdLux)")
    add_export_args(e, ".usda (or .usd, .usdc) layer to write",
                    "a layer over this stage (sublayered by a relative path) holding only the lighting: "
                    "overs on its edited lights, new ones under --root, active = false for removed ones",
                    "--into: -o may be SCENE itself (edits its own layer)")
    e.add_argument("--root", default="/Lights", metavar="PRIM_PATH", help="where added lights go (default /Lights)")
    i = sub.add_parser("import-usd", help="read the UsdLux lights of a USD stage into a preset")
    add_import_args(i, "usd", "the stage whole: its meshes as the model, its camera and its lights",
                    "PRIM_PATH", "--scene: the stage's camera of this path or name")


def export_usd_command(args) -> int:
    from ..api import export_usd
    from ..io.usd.stage import UsdError

    preset = load_preset(args.preset)
    check_export_args(args)
    try:
        report = export_usd(preset, args.output, into=args.into, in_place=args.in_place, root=args.root)
    except UsdError as e:
        raise CliError(str(e)) from None
    where = f" over {args.into}" if args.into else ""
    print(f"wrote {args.output}: a layer of {len(preset.lights)} lights{where}")
    for line in report:
        print(f"  {line}", file=sys.stderr)
    return 0


def import_usd_command(args) -> int:
    from ..api import UsdImportWarning, import_usd, open_usd
    from ..io.preset_files import save
    from ..io.usd.stage import UsdError
    from ..scene.presets import PresetError

    check_import_args(args)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always", UsdImportWarning)
        try:
            if args.scene:
                preset = open_usd(args.usd, args.camera)
            else:
                preset = import_usd(args.usd, load_preset(args.into) if args.into else None)
        except UsdError as e:
            raise CliError(str(e)) from None
    for w in said:
        print(f"  {w.message}", file=sys.stderr)
    try:
        written = save(preset, args.output)
    except PresetError as e:
        raise CliError(str(e)) from None
    what = "the stage" if args.scene else f"{len(preset.lights)} lights"
    print(f"wrote {written.describe()}: {what} from {Path(args.usd).name}")
    return 0
