"""Our lights written as a USD layer (``lighteditor export-usd``, File > Export lights into):

- alone (``-o lights.usda``): a Y-up layer with every light defined under ``/Lights``;
- over a stage (``--into SCENE -o OUT``): a layer that sublayers SCENE (by a path relative
  to OUT) and holds only the lighting: ``over``s on the stage's own light prims we edited
  (matched by name: io/usd/lights.read_lights names each by its prim's name, or its path
  where two share one), new prims under ``/Lights`` (or ``root``) for added lights,
  ``active = false`` for the stage's lights we no longer have. Lights we do not draw
  (area lights, textured domes) and everything else are left as they are; SCENE's bytes
  are not touched. OUT == SCENE is refused unless ``in_place``, which edits SCENE's own
  layer instead (the same edits, no sublayer).

Each light's transform is one ``xformOp:transform`` in its parent's space (the stage's axes:
a Z-up stage gets Z-up lights); values as io/usd/lights.py converts them, our exact light in
``customData["lighteditor"]``. Written atomically (io/writes.py)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from ...scene.area_lights import is_area
from ...scene.lights import AmbientLight, DirectionalLight, Light, Preset, SpotLight
from ..ies.interop import profile_axis, profile_file
from ..writes import WriteError, atomic_write
from .area_lights import area_frame, area_usd_kind, author_area
from .lights import light_json, read_lights, to_usd_values
from .stage import UsdError, matrix, open_stage, pxr, stage_axes
from .worker import isolated

__all__ = ["write_usd_lights"]

_KIND = {"ambient": "DomeLight", "directional": "DistantLight", "point": "SphereLight", "spot": "SphereLight"}


def write_usd_lights(preset: Preset, out, into=None, in_place: bool = False, root: str = "/Lights") -> list[str]:
    """Write the preset's lights (see the module); returns what was done, a line each."""
    Usd, UsdGeom, _, _, Sdf, _ = pxr()
    out = Path(out)
    if out.suffix.lower() not in (".usda", ".usd", ".usdc"):
        raise UsdError(f"{out}: a lights layer is .usda, .usd or .usdc")
    if not Sdf.Path.IsValidPathString(root) or not root.startswith("/"):
        raise UsdError(f"{root!r}: not an absolute prim path")
    report: list[str] = []
    if into is None:
        layer = Sdf.Layer.CreateAnonymous("lights.usda")
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, 1.0)
        turn = np.eye(4)
        theirs: dict[str, tuple[str, Light]] = {}
    else:
        into = Path(into)
        same = out.resolve() == into.resolve()
        if same and not in_place:
            raise UsdError(f"{out}: is the scene itself: refused (use --in-place to write the lights into it)")
        isolated("lighteditor.io.usd.scene:probe", str(into), str(into))   # (a stage that crashes
        scene = open_stage(into)                                           # usd-core: refused first)
        turn, _ = stage_axes(scene)
        if same:
            stage, layer = scene, scene.GetRootLayer()
        else:
            layer = Sdf.Layer.CreateAnonymous("lights.usda")
            layer.subLayerPaths.append(str(into.resolve()))     # (relative to OUT when written)
            sl = scene.GetRootLayer()
            layer.pseudoRoot.SetInfo("upAxis", UsdGeom.GetStageUpAxis(scene))
            layer.pseudoRoot.SetInfo("metersPerUnit", UsdGeom.GetStageMetersPerUnit(scene))
            if sl.defaultPrim:
                layer.defaultPrim = sl.defaultPrim
            stage = Usd.Stage.Open(layer)
        stage.SetEditTarget(Usd.EditTarget(layer))
        found, _ = read_lights(stage, turn)
        theirs = {light.name: (path, light) for path, light in found}
    back = np.linalg.inv(turn)
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    used = set()
    taken = {str(p.GetPath()) for p in stage.Traverse()}
    for light in preset.lights:
        match = theirs.get(light.name)
        if match is not None and match[0] not in used:
            path, old = match
            used.add(path)
            if _same(old, light):
                continue
            _author(stage, path, light, back, cache, old=old, folder=out.resolve().parent)
            report.append(f"{path}: {light.name}: edited (an over)")
        else:
            path = _free(root, light, taken)
            taken.add(path)
            if not stage.GetPrimAtPath(root):
                UsdGeom.Xform.Define(stage, root)
            _author(stage, path, light, back, cache, folder=out.resolve().parent)
            report.append(f"{path}: {light.name or light.type}: added")
    for name, (path, _) in theirs.items():
        if path not in used:
            stage.OverridePrim(path).SetActive(False)
            report.append(f"{path}: {name}: removed (active = false)")
    if into is not None and out.resolve() != Path(into).resolve():
        del stage, cache                         # (no stage recomposes the layer while its sublayer is renamed)
        layer.subLayerPaths[0] = _relative(Path(into), out)
    _save(layer, out)
    if not report:
        report.append("no light changed: the layer holds only the sublayer")
    return report


def _relative(scene: Path, out: Path) -> str:
    rel = os.path.relpath(scene.resolve(), out.resolve().parent)
    return rel.replace(os.sep, "/") if rel.startswith(".") else "./" + rel.replace(os.sep, "/")


def _free(root: str, light: Light, taken: set) -> str:
    base = re.sub(r"[^A-Za-z0-9_]", "_", light.name or light.type) or light.type
    if base[0].isdigit():
        base = "_" + base
    path, k = f"{root}/{base}", 1
    while path in taken:
        k += 1
        path = f"{root}/{base}_{k}"
    return path


def _same(old: Light, new: Light) -> bool:
    """Whether ``new`` says in UsdLux what ``old`` (read from the stage) says, and nothing of
    ours beyond it changed (customData would)."""
    a, b = to_usd_values(old), to_usd_values(new)
    if a.keys() != b.keys() or old.enabled != new.enabled or old.type != new.type:
        return False
    if any(_differs(a[k], b[k]) for k in a):
        return False
    return light_json(old) == light_json(new) or _plain(new)


def _plain(light: Light) -> bool:
    """A light with nothing UsdLux cannot say (our import of a UsdLux light, unedited)."""
    att = getattr(light, "attenuation", None)
    return ((att is None or (att.constant, att.linear, att.quadratic) == (1e-4, 0.0, 1.0))
            and getattr(light, "range", None) is None and not light.group and not getattr(light, "cast_shadows", False)
            and not getattr(light, "ies", None))


def _frame(light: Light) -> np.ndarray:
    """Our world transform of a light: its position, -Z along its direction."""
    m = np.eye(4)
    if is_area(light):
        return area_frame(light)
    if isinstance(light, AmbientLight):
        return m
    if not isinstance(light, DirectionalLight):
        m[:3, 3] = light.position
    if isinstance(light, (DirectionalLight, SpotLight)) or getattr(light, "ies", None):
        d = np.asarray(light.direction, dtype=np.float64)
        z = -d / np.linalg.norm(d)
        hint = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
        x = np.cross(hint, z)
        x /= np.linalg.norm(x)
        if getattr(light, "ies", None):          # local +X: the profile's horizontal angle 0
            x = profile_axis(light)
        m[:3, 0], m[:3, 1], m[:3, 2] = x, np.cross(z, x), z
    return m


def _differs(a, b) -> bool:
    return a is None or b is None or not np.allclose(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64),
                                                     rtol=1e-6, atol=1e-7)


def _author(stage, path: str, light: Light, back: np.ndarray, cache, old: Light | None = None,
            folder: Path | None = None) -> None:
    """Define the light at ``path``, or (``old``: the stage's light there, as we read it) an
    ``over`` with only what changed. ``folder``: the layer's (IES files are named relative to it)."""
    _, UsdGeom, UsdLux, _, Sdf, Gf = pxr()
    kind = area_usd_kind(light) if is_area(light) else _KIND[light.type]
    prim = stage.DefinePrim(path, kind) if old is None else stage.OverridePrim(path)
    new = to_usd_values(light)
    was = {} if old is None else to_usd_values(old)
    lux = UsdLux.LightAPI(prim)
    if old is None or _differs(was.get("intensity"), new["intensity"]):
        lux.CreateIntensityAttr().Set(float(new["intensity"]))
        lux.CreateExposureAttr().Set(0.0)
        if old is None or is_area(light):
            lux.CreateNormalizeAttr().Set(bool(getattr(light, "normalize", True)))
    if old is None or _differs(was.get("color"), new["color"]):
        lux.CreateColorAttr().Set(Gf.Vec3f(*new["color"]))
        lux.CreateEnableColorTemperatureAttr().Set(False)
    if is_area(light):
        if old is None or _differs(was.get("size"), new.get("size")):
            author_area(prim, light, UsdLux)
    elif kind == "SphereLight":
        sphere = UsdLux.SphereLight(prim)
        radius = float(getattr(light, "radius", 0.0))
        if old is None or _differs(was.get("radius"), new.get("radius")):
            sphere.CreateRadiusAttr().Set(radius)                 # a spot with a radius: its sphere
            sphere.CreateTreatAsPointAttr().Set(radius <= 0.0)
        if ("cone" in new or "cone" in was) and (old is None or _differs(was.get("cone"), new.get("cone"))):
            shaping = UsdLux.ShapingAPI.Apply(prim)
            angle, softness = new.get("cone", (180.0, 0.0))
            shaping.CreateShapingConeAngleAttr().Set(float(angle))
            shaping.CreateShapingConeSoftnessAttr().Set(float(softness))
        ies_new = profile_file(light, folder) or ""
        ies_old = "" if old is None else (profile_file(old, folder) or "")
        if ies_new != ies_old or (old is None and ies_new):
            shaping = UsdLux.ShapingAPI.Apply(prim)
            shaping.CreateShapingIesFileAttr().Set(Sdf.AssetPath(ies_new))
            shaping.CreateShapingIesNormalizeAttr().Set(True)     # the profile shapes; the intensity is the light's
    shadows = bool(getattr(light, "cast_shadows", False))
    if kind != "DomeLight" and (old is None or shadows != bool(getattr(old, "cast_shadows", False))):
        UsdLux.ShadowAPI.Apply(prim).CreateShadowEnableAttr().Set(shadows)
    if kind != "DomeLight" and (old is None or _differs(was.get("position"), new.get("position"))
                                or _differs(was.get("direction"), new.get("direction"))
                                or _differs(was.get("ies_axis"), new.get("ies_axis"))
                                or _differs(was.get("tangent"), new.get("tangent"))):
        world = back @ _frame(light)
        parent = prim.GetParent()
        pw = matrix(cache.GetLocalToWorldTransform(parent)) if parent and not parent.IsPseudoRoot() else np.eye(4)
        local = np.linalg.inv(pw) @ world
        xf = UsdGeom.Xformable(prim)
        op = xf.AddTransformOp(opSuffix="lighteditor")
        xf.SetXformOpOrder([op])
        op.Set(Gf.Matrix4d(*[float(v) for v in local.T.reshape(-1)]))
    if old is None or old.enabled != light.enabled:
        UsdGeom.Imageable(prim).CreateVisibilityAttr().Set(UsdGeom.Tokens.inherited if light.enabled
                                                          else UsdGeom.Tokens.invisible)
    if old is None or not _plain(light):
        prim.SetCustomDataByKey("lighteditor", light_json(light))


def _save(layer, out: Path) -> None:
    """The layer to ``out`` atomically (io/writes.py): text as it is; binary (.usd, .usdc)
    through USD's own writer into a scratch folder first."""
    if out.suffix.lower() == ".usda":
        data = layer.ExportToString()
    else:
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            scratch = Path(d) / f"layer{out.suffix}"
            if not layer.Export(str(scratch)):
                raise UsdError(f"{out}: USD could not write it")
            data = scratch.read_bytes()
    try:
        atomic_write(out, data)
    except WriteError as e:
        raise UsdError(str(e)) from None
