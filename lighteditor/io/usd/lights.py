"""UsdLux lights both ways (docs/interop.md, "USD"): a stage's lights as ours, and ours as
UsdLux prims of a layer of their own (io/usd/layer.py writes it).

Units. UsdLux's ``intensity`` (times ``2^exposure``, the colour and, with
``enableColorTemperature``, the schema's black body colour relative to 6500 K: temperature_tint)
is a luminance in nits by the schema;
Blender's USD exporter writes radiometric values there instead (a point or spot light of P
watts as ``P / pi``, a sun of S W/m^2 as ``S / 4``, ``normalize`` on) and its importer reads
them back the same way. We read every stage as Blender does, and then convert watts as our
glTF route does (683 lm/W, our intensity = candela or lux / pi: io/photometry.py), so a
Blender scene is lit alike whether it arrives as glTF or as USD, and Blender round trips
are exact:

    SphereLight (normalized)  ours = 683 L / (4 pi)        L = intensity * 2^exposure
    DistantLight (normalized) ours = 4 * 683 L / pi
    DomeLight (no texture)    ours = 683 L  (ambient)

An unnormalized SphereLight of radius r > 0 emits ``4 pi r^2`` times its normalized self
(the schema's surface area), an unnormalized DistantLight of angle a ``pi sin^2(a/2)``
times. Falloff: inverse square, as our glTF import (Kc 1e-4, Kl 0, Kq 1). A SphereLight with
``ShapingAPI`` and a cone angle under 90 degrees is a spot: outer = 2 x angle and a smooth edge
with softness as Blender's blend (Blender writes its spot size and blend there; Cycles draws
smoothstep((cos - cos(angle)) / ((1 - cos(angle)) softness)): scene/lighting.py); ours are
written the same way, a linear edge with softness = 1 - inner / outer. Position and direction (-Z) from the
world transform, turned to Y up. Invisible lights are disabled ones. Our fields UsdLux has
no place for (an Ogre attenuation, range, group, the temperature, cast_shadows) ride in the
prim's ``customData["lighteditor"]`` (JSON): a light whose UsdLux values still match it is
read back exactly, as glTF's extras are."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ...scene.area_lights import is_area
from ...scene.lighting import blend_of_cone, inner_of_blend
from ...scene.lights import AmbientLight, Attenuation, DirectionalLight, Light, PointLight, SpotLight
from ...scene.presets import VERSION, _light_dict, _parse_light
from ..ies.interop import profile_axis, read_profiles, rotation_of
from .area_lights import AREA_KINDS, area_from_usd, area_usd_values
from .stage import UsdError, matrix, pxr, pxr_message

__all__ = ["LUMENS_PER_WATT", "from_usd", "read_lights", "temperature_tint", "to_usd_values"]

LUMENS_PER_WATT = 683.0
SPHERE = LUMENS_PER_WATT / (4.0 * math.pi)
DISTANT = 4.0 * LUMENS_PER_WATT / math.pi
DOME = LUMENS_PER_WATT
INVERSE_SQUARE = (1e-4, 0.0, 1.0)
NOT_DRAWN = ("GeometryLight", "PortalLight", "PluginLight")
KEY = "lighteditor"


def _unit(v) -> tuple[float, float, float]:
    v = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(v))
    return tuple(float(x) for x in v / n) if n > 0 else (0.0, -1.0, 0.0)


def _input(prim, name: str, default):
    a = prim.GetAttribute(f"inputs:{name}")
    v = a.Get() if a else None                       # authored, else the schema's fallback
    return default if v is None else v


def read_lights(stage, turn: np.ndarray) -> tuple[list[tuple[str, Light]], list[str]]:
    """Every UsdLux light of the stage we draw, as (prim path, our light), and the notes
    (each light's conversion, what is not drawn)."""
    Usd, UsdGeom, UsdLux, *_ = pxr()
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    found, notes = [], []
    real = stage.GetRootLayer().realPath
    try:
        for prim in Usd.PrimRange.Stage(stage, Usd.TraverseInstanceProxies(Usd.PrimDefaultPredicate)):
            try:
                _light(prim, turn, cache, found, notes)
            except UsdError:
                raise
            except Exception as e:  # noqa: BLE001 - what USD cannot give for one light (a corrupt value)
                notes.append(f"not drawn: {prim.GetPath()}: cannot be read ({pxr_message(e)})")
    except UsdError:
        raise
    except Exception as e:  # noqa: BLE001 - the walk itself failed
        raise UsdError(f"{real or 'the stage'}: cannot be read: {pxr_message(e)}") from None
    read_profiles([x for _, x in found], Path(real).parent if real else Path.cwd(), notes)
    names = [p.rsplit("/", 1)[-1] for p, _ in found]
    for (path, light), name in zip(found, names):
        if not light.name:
            light.name = name if names.count(name) == 1 else path
    return found, notes


def _light(prim, turn, cache, found: list, notes: list[str]) -> None:
    """One prim of the walk: our light appended to ``found`` if it is one we draw, else a note."""
    _, UsdGeom, UsdLux, *_ = pxr()
    kind = str(prim.GetTypeName())
    if not (prim.HasAPI(UsdLux.LightAPI) or kind.endswith("Light")):
        return
    path = str(prim.GetPath())
    if kind in NOT_DRAWN or (kind == "DomeLight" and _input(prim, "texture:file", None)
                             and _input(prim, "texture:file", None).path):
        what = "a textured DomeLight" if kind == "DomeLight" else f"a {kind}"
        notes.append(f"not drawn: {path}: {what} (kept as it is when lights are written back)")
        return
    if kind not in ("SphereLight", "DistantLight", "DomeLight") + AREA_KINDS:
        notes.append(f"not drawn: {path}: a {kind or 'typeless light'}")
        return
    world = turn @ matrix(cache.GetLocalToWorldTransform(prim))
    problem = _problem(prim, world)
    if problem:
        notes.append(f"not drawn: {path}: {problem}")
        return
    light, said = from_usd(prim, kind, world)
    invisible = UsdGeom.Imageable(prim).ComputeVisibility() == UsdGeom.Tokens.invisible
    light.enabled = light.enabled and not invisible
    found.append((path, light))
    notes.append(f"{path}: {said}")


LARGEST = 1e30        # a light's numbers at most (float32 on the GPU), as the preset format's


def _problem(prim, world: np.ndarray) -> str:
    """Why a light prim's numbers cannot be drawn ("" if they can): not finite, negative
    intensity or colour, an exposure whose 2^EV is beyond float32, a light with a size of an
    authored size <= 0, a singular transform."""
    sized = str(prim.GetTypeName()) in AREA_KINDS
    for name, default in (("intensity", 1.0), ("exposure", 0.0), ("color", (1.0, 1.0, 1.0)), ("radius", 0.5),
                          ("angle", 0.53), ("colorTemperature", 6500.0), ("shaping:cone:angle", 180.0),
                          ("shaping:cone:softness", 0.0), ("width", 1.0), ("height", 1.0), ("length", 1.0)):
        v = np.asarray(_input(prim, name, default), dtype=np.float64)
        if not np.all(np.isfinite(v)):
            return f"inputs:{name} is not a finite number"
        if name in ("intensity", "color", "radius") and np.any(v < 0):
            return f"inputs:{name} must be >= 0"
        size = name in ("width", "height", "length", "radius")
        if size and sized and prim.GetAttribute(f"inputs:{name}") and float(v) <= 0:
            return f"inputs:{name} must be > 0 (a light with a size)"
        if size and float(np.max(np.abs(v))) > LARGEST:
            return f"inputs:{name} is beyond {LARGEST:g}"
    ev = float(_input(prim, "exposure", 0.0))
    if abs(ev) > 64 or float(_input(prim, "intensity", 1.0)) * 2.0 ** ev > LARGEST:
        return f"inputs:intensity x 2^exposure is beyond {LARGEST:g}"
    if not np.all(np.isfinite(world)) or abs(np.linalg.det(world[:3, :3])) < 1e-30:
        return "its transform is not finite or is singular"
    return ""


def from_usd(prim, kind: str, world: np.ndarray) -> tuple[Light, str]:
    """One light prim as ours (``world``: its transform in our space), and what was done."""
    L = float(_input(prim, "intensity", 1.0)) * 2.0 ** float(_input(prim, "exposure", 0.0))
    colour = np.asarray(_input(prim, "color", (1.0, 1.0, 1.0)), dtype=np.float64)
    temperature = None
    if bool(_input(prim, "enableColorTemperature", False)):
        temperature = float(_input(prim, "colorTemperature", 6500.0))
        colour = colour * temperature_tint(temperature)
    normalize = bool(_input(prim, "normalize", False))
    said = []
    pos = tuple(float(v) for v in world[:3, 3])
    forward = _unit(world[:3, :3] @ np.array([0.0, 0.0, -1.0]))
    if kind in AREA_KINDS or (kind == "SphereLight" and _sized_sphere(prim)):
        light, said_area = area_from_usd(prim, kind, world, L, colour, normalize)
        said.append(said_area)
    elif kind == "SphereLight":
        radius = float(_input(prim, "radius", 0.5))
        as_point = bool(prim.GetAttribute("treatAsPoint").Get()) if prim.GetAttribute("treatAsPoint") else False
        if not normalize and radius > 0 and not as_point:
            L *= 4.0 * math.pi * radius * radius
            said.append(f"not normalized: x 4 pi r^2 (r {radius:g})")
        sized = radius > 0 and not as_point and not _input(prim, "shaping:ies:file", None)
        if radius > 0 and not as_point and not sized:
            said.append(f"radius {radius:g} drawn as a point (a profile shapes a point)")
        cone = float(_input(prim, "shaping:cone:angle", 180.0))
        att = Attenuation(*INVERSE_SQUARE)
        if cone < 90.0:
            softness = min(max(float(_input(prim, "shaping:cone:softness", 0.0)), 0.0), 1.0)
            outer = 2.0 * cone
            light = SpotLight(color=_rgb(colour), intensity=SPHERE * L, position=pos, direction=forward,
                              attenuation=att, inner_cone_deg=inner_of_blend(outer, softness), outer_cone_deg=outer,
                              cone_falloff="smooth", radius=radius * _scale(world) if sized else 0.0)
            if sized:
                said.append(f"a sphere of radius {light.radius:g} shaped by the cone, no shadow yet")
            said.insert(0, f"spot {L:g} -> intensity {SPHERE * L:.6g} (683 L / 4 pi), cone {outer:g} deg, "
                           f"softness {softness:g} as Blender's blend (smooth edge)")
        else:
            light = PointLight(color=_rgb(colour), intensity=SPHERE * L, position=pos, attenuation=att)
            said.insert(0, f"point {L:g} -> intensity {SPHERE * L:.6g} (683 L / 4 pi)")
        said.append("inverse square (Kc 0.0001, Kl 0, Kq 1)")
        _ies_in(prim, light, world, forward, said)
    elif kind == "DistantLight":
        if not normalize:
            a = math.radians(float(_input(prim, "angle", 0.53)))
            L *= math.pi * math.sin(0.5 * a) ** 2
        light = DirectionalLight(color=_rgb(colour), intensity=DISTANT * L, direction=forward)
        said.append(f"directional {L:g} -> intensity {DISTANT * L:.6g} (4 x 683 L / pi)")
    else:
        light = AmbientLight(color=_rgb(colour), intensity=DOME * L)
        said.append(f"ambient {L:g} -> intensity {DOME * L:.6g} (683 L)")
    if temperature is not None:
        said.append(f"colour x the black body of {temperature:g} K")
    ours = _ours(prim, light)
    if ours is not None:
        return ours, "our own light, read back exactly (customData)"
    return light, ", ".join(said)


def _scale(world: np.ndarray) -> float:
    """The mean scale of a transform's axes (a radius in world units)."""
    return float(np.linalg.norm(world[:3, :3], axis=0).mean())


def _sized_sphere(prim) -> bool:
    """A SphereLight drawn as our sphere light: a radius, not treated as a point, no cone
    (a spot with a radius is a spot: its radius noted)."""
    as_point = prim.GetAttribute("treatAsPoint")
    return (float(_input(prim, "radius", 0.5)) > 0 and not (as_point and as_point.Get())
            and float(_input(prim, "shaping:cone:angle", 180.0)) >= 90.0)


def temperature_tint(kelvin: float) -> np.ndarray:
    """The colour ``enableColorTemperature`` multiplies by: the schema's own black body
    (UsdLux.BlackbodyTemperatureAsRgb, 1000-10000 K) relative to its value at 6500 K, the
    schema's default white point, so that 6500 K changes nothing (Blender writes
    ``enableColorTemperature = 1`` at 6500 K on lights that use no temperature)."""
    _, _, UsdLux, *_ = pxr()
    k = min(max(float(kelvin), 1000.0), 10000.0)
    return np.asarray(UsdLux.BlackbodyTemperatureAsRgb(k)) / np.asarray(UsdLux.BlackbodyTemperatureAsRgb(6500.0))


def _rgb(c) -> tuple[float, float, float]:
    return tuple(max(float(v), 0.0) for v in c)


def _ours(prim, light: Light) -> Light | None:
    """Our exact light from customData, where the UsdLux values still say the same."""
    raw = prim.GetCustomDataByKey(KEY)
    if not isinstance(raw, str):
        return None
    try:
        ours = _parse_light(json.loads(raw), KEY, VERSION)
    except (ValueError, TypeError):
        return None
    if ours.type != light.type or bool(getattr(ours, "ies", None)) != bool(getattr(light, "ies", None)):
        return None
    if getattr(ours, "ies", None):
        ours.ies = light.ies             # the file as the stage resolves it (customData's is the preset's)
    mine = to_usd_values(ours)
    theirs = to_usd_values(light)
    for k, v in mine.items():
        w = theirs.get(k)
        if w is None or not np.allclose(np.asarray(v, dtype=np.float64), np.asarray(w, dtype=np.float64),
                                        rtol=1e-5, atol=1e-6):
            return None
    ours.enabled = light.enabled
    return ours


def to_usd_values(light: Light) -> dict:
    """What a light is in UsdLux terms (the writer's values, and the test that customData
    still describes the prim): intensity, colour, position, direction, cone."""
    out: dict = {"color": tuple(float(c) for c in light.color)}
    if is_area(light):
        out.update(area_usd_values(light))
    elif isinstance(light, AmbientLight):
        out["intensity"] = light.intensity / DOME
    elif isinstance(light, DirectionalLight):
        out["intensity"] = light.intensity / DISTANT
        out["direction"] = _unit(light.direction)
    else:
        out["intensity"] = light.intensity / SPHERE
        out["position"] = tuple(float(v) for v in light.position)
        if isinstance(light, SpotLight) or getattr(light, "ies", None):
            out["direction"] = _unit(light.direction)
        if getattr(light, "ies", None):
            out["ies_axis"] = tuple(float(v) for v in profile_axis(light))
        if isinstance(light, SpotLight):
            out["radius"] = float(light.radius)
            outer = light.outer_cone_deg
            softness = (blend_of_cone(light.inner_cone_deg, outer) if light.cone_falloff == "smooth"
                        else 1.0 - light.inner_cone_deg / outer if outer > 0 else 0.0)
            out["cone"] = (0.5 * outer, softness)
    return out


def light_json(light: Light) -> str:
    """Our light as the customData string."""
    return json.dumps(_light_dict(light), separators=(",", ":"))


def _ies_in(prim, light, world: np.ndarray, forward, said: list) -> None:
    """ShapingAPI's ``inputs:shaping:ies:file``: the light's profile (the file as the stage
    resolves it; read by io/ies/interop.read_profiles), its vertical angle 0 along the
    light's -Z and horizontal angle 0 along its local +X."""
    asset = _input(prim, "shaping:ies:file", None)
    name = getattr(asset, "path", "") if asset is not None else ""
    if not name:
        return
    resolved = getattr(asset, "resolvedPath", "") or ""
    if not resolved:
        from .stage import pxr as _pxr

        Sdf = _pxr()[4]
        for spec in prim.GetAttribute("inputs:shaping:ies:file").GetPropertyStack():
            resolved = Sdf.ComputeAssetPathRelativeToLayer(spec.layer, name)
            break
    light.ies = resolved or name
    if isinstance(light, PointLight):
        light.direction = forward
    x = world[:3, :3] @ np.array([1.0, 0.0, 0.0])
    x = x - np.asarray(forward) * float(x @ np.asarray(forward))
    light.ies_rotation_deg = rotation_of(forward, x) if np.linalg.norm(x) > 1e-12 else 0.0
    said.append(f"IES profile {name} (turned {light.ies_rotation_deg:g} deg)")
