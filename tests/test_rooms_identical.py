"""io/ by format, the API and the benchmarks one module per job (issue 40) changed nothing for
users: the command line of the commit before the move (``git archive`` of BEFORE_ROOMS, run in
its own process) and today's write the same bytes and print the same lines, side by side on
this machine and GL, for

- every shipped preset rendered to PNG, single-sample and anti-aliased (the IES luminaires
  included), and one as linear EXR;
- a model scene of each format with shadows: an OBJ with its materials (fuze.obj) and a GLB
  (BoxInterleaved.glb) on a ground, both from tests/data;
- a USD stage made here with usd-core (a mesh, a sphere and a distant light, a rect light that
  is not drawn, a camera): ``import-usd --scene`` and its render, ``import-usd`` of its lights,
  ``export-usd`` alone and ``--into`` the stage;
- glTF: ``export-gltf``, ``import-gltf``, ``export-gltf --into`` the GLB and that file opened
  whole with ``import-gltf --scene`` and rendered;
- ``check`` of every preset and ``audit --json`` of one.

The progress bar (stderr, now tqdm's) is not compared: it is the one thing item 5 changes.
Where the clone has no git or not that commit (a shallow clone), the test skips. Outputs a later
issue changes on purpose leave the comparison then, saying why (as tests/test_move_identical.py
did for models): the stage's rect light, noted and not drawn then, is the first such (#41:
CHANGED_ON_PURPOSE).
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.test_move_identical import _cli, _old_tree

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
BEFORE_ROOMS = "a8bedb1"     # main before issue 40: io/ flat, api/ and bench/ one __init__ each


def _inputs(tmp: Path) -> Path:
    """The files both trees read: model presets, a USD stage (made once, read by both)."""
    pytest.importorskip("pxr")
    from pxr import Gf, Usd, UsdGeom, UsdLux
    inputs = tmp / "inputs"
    inputs.mkdir()
    base = json.loads((ROOT / "presets" / "three_lights.json").read_text(encoding="utf-8"))
    for name, model, ground in (("obj_model", "fuze.obj", False), ("glb_model", "BoxInterleaved.glb", True)):
        for f in DATA.glob(model.split(".")[0] + "*"):
            shutil.copy(f, inputs / f.name)
        preset = dict(base, name=name, scene={"model": model, "ground": ground} if ground else {"model": model})
        preset["version"] = max(preset["version"], 3)
        for light in preset["lights"]:
            if light["type"] != "ambient":
                light["cast_shadows"] = True
        (inputs / f"{name}.json").write_text(json.dumps(preset, indent=2), encoding="utf-8")

    stage = Usd.Stage.CreateNew(str(inputs / "stage.usda"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(stage.GetPrimAtPath("/World"))
    for path, z, size in (("/World/floor", 0.0, 4.0), ("/World/top", 1.0, 0.6)):
        m = UsdGeom.Mesh.Define(stage, path)
        s = size
        m.CreatePointsAttr([Gf.Vec3f(-s, -s, z), Gf.Vec3f(s, -s, z), Gf.Vec3f(s, s, z), Gf.Vec3f(-s, s, z)])
        m.CreateFaceVertexCountsAttr([4])
        m.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
        m.CreateSubdivisionSchemeAttr("none")
    sphere = UsdLux.SphereLight.Define(stage, "/World/key")
    sphere.CreateIntensityAttr(40.0)
    sphere.CreateRadiusAttr(0.1)
    sphere.CreateColorAttr(Gf.Vec3f(1.0, 0.8, 0.6))
    UsdGeom.Xformable(sphere).AddTranslateOp().Set(Gf.Vec3d(1.0, -1.0, 2.5))
    sun = UsdLux.DistantLight.Define(stage, "/World/sun")
    sun.CreateIntensityAttr(2.0)
    UsdGeom.Xformable(sun).AddRotateXYZOp().Set(Gf.Vec3f(30.0, 10.0, 0.0))
    rect = UsdLux.RectLight.Define(stage, "/World/panel")
    rect.CreateWidthAttr(1.0)
    rect.CreateHeightAttr(0.5)
    cam = UsdGeom.Camera.Define(stage, "/World/camera")
    UsdGeom.Xformable(cam).AddTranslateOp().Set(Gf.Vec3d(0.0, -6.0, 4.0))
    UsdGeom.Xformable(cam).AddRotateXYZOp().Set(Gf.Vec3f(55.0, 0.0, 0.0))
    stage.GetRootLayer().Save()
    return inputs


def _outputs(tree: Path, work: Path, inputs: Path) -> dict[str, bytes]:
    """Every file the commands write, by name, and what they print on stdout (with the
    folders named alike)."""
    work.mkdir()
    out: dict[str, bytes] = {}

    def run(key: str, *args: str, ok: bool = True) -> subprocess.CompletedProcess:
        r = _cli(tree, *args, cwd=work)
        if ok:
            assert r.returncode == 0, f"{key}: {r.stderr}"
        out[f"{key} stdout"] = (str(r.returncode) + r.stdout).replace(str(work), "<work>").replace(
            str(inputs), "<inputs>").encode()
        return r

    def keep(key: str, path: Path) -> None:
        out[key] = path.read_bytes()

    presets = [str(p) for p in sorted((ROOT / "presets").glob("*.json"))]
    models = [str(inputs / "obj_model.json"), str(inputs / "glb_model.json")]
    for samples in ("1", "4"):
        folder = work / f"s{samples}"
        folder.mkdir()
        run(f"render s{samples}", "render", *presets, *models, "-o", str(folder), "--size", "320x180",
            "--samples", samples)
        for f in sorted(folder.iterdir()):
            keep(f"render s{samples}/{f.name}", f)
    run("render exr", "render", presets[-1], "-o", str(work / "linear.exr"), "--size", "160x90")
    keep("render exr", work / "linear.exr")

    stage = str(inputs / "stage.usda")
    run("import-usd --scene", "import-usd", stage, "--scene", "-o", str(work / "usd_scene.json"))
    keep("import-usd --scene", work / "usd_scene.json")
    run("render usd scene", "render", str(work / "usd_scene.json"), "-o", str(work / "usd_scene.png"),
        "--size", "320x180")
    keep("render usd scene", work / "usd_scene.png")
    run("import-usd", "import-usd", stage, "-o", str(work / "usd_lights.json"))
    keep("import-usd", work / "usd_lights.json")
    run("export-usd", "export-usd", str(ROOT / "presets" / "three_lights.json"), "-o", str(work / "lights.usda"))
    keep("export-usd", work / "lights.usda")
    run("export-usd --into", "export-usd", str(work / "usd_scene.json"), "--into", stage,
        "-o", str(work / "over.usda"))
    keep("export-usd --into", work / "over.usda")

    spot = str(ROOT / "presets" / "spot_stage.json")
    run("export-gltf", "export-gltf", spot, "-o", str(work / "lights.gltf"))
    keep("export-gltf", work / "lights.gltf")
    run("import-gltf", "import-gltf", str(work / "lights.gltf"), "-o", str(work / "imported.json"))
    keep("import-gltf", work / "imported.json")
    run("export-gltf --into", "export-gltf", spot, "--into", str(inputs / "BoxInterleaved.glb"),
        "-o", str(work / "lit.glb"))
    keep("export-gltf --into", work / "lit.glb")
    run("import-gltf --scene", "import-gltf", str(work / "lit.glb"), "--scene", "-o", str(work / "lit.json"))
    keep("import-gltf --scene", work / "lit.json")
    run("render gltf scene", "render", str(work / "lit.json"), "-o", str(work / "lit.png"), "--size", "320x180")
    keep("render gltf scene", work / "lit.png")

    run("check", "check", *presets, *models, ok=False)
    run("audit", "audit", str(ROOT / "presets" / "spot_stage.json"), "--json", "--size", "160x90")
    return out


def test_every_output_is_as_before_io_by_format(tmp_path):
    old = _old_tree(tmp_path, BEFORE_ROOMS)
    inputs = _inputs(tmp_path)
    before = _outputs(old, tmp_path / "before", inputs)
    after = _outputs(ROOT, tmp_path / "after", inputs)
    assert sorted(before) == sorted(after)
    shipped = len(list((ROOT / "presets").glob("*.json")))
    assert len([k for k in before if k.startswith("render s")]) == 2 * (1 + shipped + 2)   # + stdout
    usd = json.loads(after["import-usd --scene"])        # the stage really opened: its meshes and two lights
    assert usd["scene"]["model"].endswith("stage.usda") and len(usd["lights"]) >= 2
    assert len({after[k] for k in after if k.startswith("render s1/")}) == shipped + 2   # every image its own
    differ = {k: (before[k][:300], after[k][:300]) for k in before if before[k] != after[k]}
    on_purpose = {k: why for k, why in CHANGED_ON_PURPOSE.items() if k in differ}
    assert set(on_purpose) == set(CHANGED_ON_PURPOSE), "each output changed on purpose did change"
    for k in on_purpose:
        del differ[k]
    assert differ == {}, f"changed by the move: {differ}"


# Outputs a later issue changed on purpose, and why: they leave the comparison (and must differ).
_AREA = "#41: the stage's rect light and its sphere of radius 0.1 are drawn now, as a rect and a sphere light"
CHANGED_ON_PURPOSE = {
    "import-usd --scene": _AREA,
    "render usd scene": _AREA,
    "import-usd": _AREA,
    "import-usd stdout": _AREA,
    "export-usd --into stdout": _AREA,
}
