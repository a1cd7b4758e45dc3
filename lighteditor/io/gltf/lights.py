"""Lights in and out of glTF 2.0 with the KHR_lights_punctual extension (pygltflib).

The photometry (lighteditor/io/photometry.py, docs/interop.md): our intensity = glTF intensity / pi
(candela for point and spot lights, lux for directional ones), a glTF light falls off as
the inverse square, ours as 1 / (Kc + Kl d + Kq d^2).

Export: directional, point and spot lights become nodes (translation, and a rotation
taking the node's -Z to the light's direction) that use lights of the extension.
Cones become half-angles in radians (ours are full opening angles in degrees); colours
are linear in both formats. Intensity and ``range`` are those of :func:`interop.fit_light`:
exact for an inverse-square light (Kl = 0), a least-squares fit of the picture for any
other; :func:`export_report` says how far each is off. The exact light, as in our preset
format, goes in the light's ``extras`` (ambient lights, which glTF lacks, in the asset's
``extras``), so a round trip through our own importer is exact.

Import: every node of the default scene (or all scenes) with a light, its world
transform applied to position and direction (-Z forward), the extension's defaults for
missing fields, intensity / pi, inverse square (Kc = interop.IMPORT_KC, Kl = 0, Kq = 1),
``range`` kept, and a message naming every light that is not taken as written (the
glTF-Validator's rules for the extension are the checklist). A file whose lights are all
unusable, or that has none, is a :class:`GltfError`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...scene.area_lights import is_area
from ...scene.attenuation import OGRE_TABLE, one_step_linear, reach
from ...scene.lights import AmbientLight, Attenuation, DirectionalLight, Light, PointLight, SpotLight
from ...scene.presets import VERSION, PresetError, _brief, _Invalid, _light_dict, _parse_light, one_line
from ..ies.interop import gltf_cone, profile_file, profile_note, read_profiles
from ..models import MAX_BYTES
from ..photometry import IMPORT_KC, Fit, fit_light, from_gltf_intensity
from ..reads import read_or_fail
from ..writes import WriteError, atomic_write
from .area_lights import area_agrees, area_gltf, area_report
from .check import GltfStructureError, check_document, read_document
from .cones import cone_report, from_blender, gltf_spot, spot_from_gltf

EXT = "KHR_lights_punctual"


class GltfError(ValueError):
    """A glTF file that cannot be read or written; the message names file and field."""


# ---- rotations ------------------------------------------------------------------------------
def quaternion_from_minus_z(direction) -> list[float]:
    """Unit quaternion (x, y, z, w) rotating (0, 0, -1) onto ``direction``."""
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    a = np.array([0.0, 0.0, -1.0])
    dot = float(np.clip(a @ d, -1.0, 1.0))
    if dot < -1.0 + 1e-12:                       # opposite: half a turn about +y
        return [0.0, 1.0, 0.0, 0.0]
    axis = np.cross(a, d)
    q = np.array([axis[0], axis[1], axis[2], 1.0 + dot])
    q /= np.linalg.norm(q)
    return [float(x) for x in q]


def _quat_matrix(q) -> np.ndarray:
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0:
        raise ValueError("zero-length rotation quaternion")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def node_matrix(node) -> np.ndarray:
    """Local 4x4 (column-vector convention) of a glTF node: matrix, or T * R * S."""
    if node.matrix is not None and list(node.matrix) != [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]:
        m = np.asarray(node.matrix, dtype=np.float64)
        if m.shape != (16,):
            raise ValueError("matrix must have 16 numbers")
        return m.reshape(4, 4).T                 # glTF stores column-major
    m = np.eye(4)
    s = np.asarray(node.scale if node.scale is not None else [1, 1, 1], dtype=np.float64)
    r = _quat_matrix(node.rotation if node.rotation is not None else [0, 0, 0, 1])
    m[:3, :3] = r * s[None, :]
    m[:3, 3] = np.asarray(node.translation if node.translation is not None else [0, 0, 0], dtype=np.float64)
    return m


# ---- export ---------------------------------------------------------------------------------
def gltf_range(light) -> float | None:
    """Distance where the light's largest contribution falls below one 8-bit step (sRGB)."""
    a = light.attenuation
    r = reach(a.constant, a.linear, a.quadratic, light.intensity * max(light.color), one_step_linear("srgb"))
    return r if math.isfinite(r) and r > 0 else None


def export_fits(lights: list[Light]) -> list[Fit | None]:
    """Per light, the glTF intensity and range it is exported with (None: ambient, not glTF)."""
    return [None if isinstance(x, AmbientLight) or is_area(x) else fit_light(x) for x in lights]


def export_report(lights: list[Light], fits: list[Fit | None] | None = None) -> list[str]:
    """One line per exported light: what it became and how far a KHR viewer's picture is off."""
    fits = export_fits(lights) if fits is None else fits
    out = []
    for i, (light, f) in enumerate(zip(lights, fits)):
        label = light.name or f"lights[{i}] ({light.type})"
        if is_area(light):
            out.append(area_report(light, label))       # io/gltf/area_lights.py
            continue
        if f is None:
            out.append(f"{label}: ambient: glTF has no ambient light; kept in the asset's extras only")
            continue
        line = f"{label}: {f.describe()}"
        if isinstance(light, SpotLight):
            line += "; " + cone_report(light)
        out.append(line)
        note = profile_note(light, label)
        if note:
            out.append(note)
    return out


def to_gltf(lights: list[Light], fits: list[Fit | None] | None = None, folder: Path | None = None):
    """A pygltflib GLTF2 holding ``lights`` as KHR_lights_punctual nodes (``fits``: from
    :func:`export_fits`, computed when not given). ``folder``: where the file goes (IES
    files are named relative to it); a profiled point light lighting at most 90 degrees from
    its direction is a spot covering its profile (io/ies/interop.py)."""
    from pygltflib import GLTF2, Asset, Node, Scene

    fits = export_fits(lights) if fits is None else fits
    g = GLTF2(asset=Asset(version="2.0", generator="lighteditor"))
    defs, nodes, ambient = [], [], []
    for light, fit in zip(lights, fits):
        if isinstance(light, AmbientLight):
            ambient.append(_light_dict(light))
            continue
        ours = _light_dict(light)
        if is_area(light):                            # the nearest punctual light (io/gltf/area_lights.py)
            d, faced = area_gltf(light)
            d["extras"] = {"lighteditor": ours}
            if light.name:
                d["name"] = light.name
            node = Node(name=light.name or light.type, extensions={EXT: {"light": len(defs)}},
                        translation=[float(v) for v in light.position])
            if faced:
                node.rotation = quaternion_from_minus_z(light.direction)
            defs.append(d)
            nodes.append(node)
            continue
        if profile_file(light, folder):
            ours["ies"] = profile_file(light, folder)
        cone = gltf_cone(light)
        d = {"type": "spot" if cone is not None else light.type, "color": [float(c) for c in light.color],
             "intensity": float(fit.intensity), "extras": {"lighteditor": ours}}
        if light.name:
            d["name"] = light.name
        node = Node(name=light.name or light.type, extensions={EXT: {"light": len(defs)}})
        if isinstance(light, (PointLight, SpotLight)):
            if fit.range is not None:
                d["range"] = float(fit.range)
            node.translation = [float(v) for v in light.position]
        if isinstance(light, (DirectionalLight, SpotLight)) or cone is not None:
            node.rotation = quaternion_from_minus_z(light.direction)
        if cone is not None:
            d["spot"] = {"innerConeAngle": cone * (1 - 1e-9), "outerConeAngle": cone}
        if isinstance(light, SpotLight):
            d["spot"] = gltf_spot(light)            # io/gltf/cones.py: Blender's convention for a smooth edge
        defs.append(d)
        nodes.append(node)
    g.nodes = nodes
    g.scenes = [Scene(name="lights", nodes=list(range(len(nodes))))]
    g.scene = 0
    g.extensionsUsed = [EXT]
    g.extensions = {EXT: {"lights": defs}}
    if ambient:
        g.extras = {"lighteditor": {"ambient": ambient}}
    return g


def export_lights(lights: list[Light], path: str | os.PathLike) -> Path:
    """Write ``.gltf`` (JSON, no buffers) or ``.glb`` (binary), atomically; returns ``path``."""
    p = Path(path)
    if p.suffix.lower() not in (".gltf", ".glb"):
        raise GltfError(f"{p}: the file name must end in .gltf or .glb")
    g = to_gltf(lights, folder=p.parent)
    content = b"".join(g.save_to_bytes()) if p.suffix.lower() == ".glb" else g.gltf_to_json()
    try:
        atomic_write(p, content)
    except WriteError as e:
        raise GltfError(str(e)) from None
    return p


GROUND_NOT_EXPORTED = "the ground under the model is not exported: it is not the model's geometry"


# ---- import ---------------------------------------------------------------------------------
def nearest_ogre(range_: float | None):
    """The Ogre row whose distance is nearest to ``range_`` (log scale); None: the longest."""
    if range_ is None:
        return OGRE_TABLE[-1]
    return min(OGRE_TABLE, key=lambda r: abs(math.log(r.distance / range_)))


def _number(d: dict, key: str, path: str, default: float) -> float:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise _Invalid(f"{path}.{key}", f"must be a finite number, got {_brief(v)}")
    return float(v)


def read_gltf(path: str | os.PathLike) -> tuple[bytes, bool, dict]:
    """(the file's bytes, whether it is binary, its checked JSON document) of a .gltf or
    .glb file; GltfError naming the file when it cannot be read (what every reader of a
    user's glTF here calls first: lights, a scene whole, lights written back)."""
    p = Path(path)
    data = read_or_fail(p, MAX_BYTES, "glTF file", GltfError, "glTF file")
    binary = p.suffix.lower() == ".glb" or data[:4] == b"glTF"
    try:
        doc = read_document(data, binary)
        check_document(doc)
    except GltfStructureError as e:
        raise GltfError(f"{p}: not a readable glTF file: {e}") from None
    return data, binary, doc


def import_lights(path: str | os.PathLike, read: tuple | None = None) -> tuple[list[Light], list[str]]:
    """Lights of a .gltf or .glb file, and messages about mappings and skipped content.
    ``read``: what :func:`read_gltf` gave for it already (not read again)."""
    from pygltflib import GLTF2

    p = Path(path)
    data, binary, _ = read if read is not None else read_gltf(p)     # checked before pygltflib walks it
    try:
        g = GLTF2.load_from_bytes(data) if binary else GLTF2.gltf_from_json(data.decode("utf-8-sig"))
    except Exception as e:  # noqa: BLE001 - pygltflib raises many kinds for bad files
        raise GltfError(f"{p}: not a readable glTF file: {one_line(str(e) or type(e).__name__)}") from None
    if g is None:
        raise GltfError(f"{p}: not a readable glTF file")
    try:
        return _import(g, p)
    except GltfError:
        raise
    except _Invalid as e:
        raise GltfError(f"{p}: {e}") from None
    except (TypeError, ValueError, AttributeError, KeyError, IndexError) as e:
        # pygltflib keeps whatever types the JSON had: a field of the wrong kind ends here
        raise GltfError(f"{p}: malformed glTF: {one_line(str(e) or type(e).__name__)}") from None


def _import(g, p: Path) -> tuple[list[Light], list[str]]:
    msgs: list[str] = []
    ext = (g.extensions or {}).get(EXT)
    if ext is None:
        raise GltfError(f"{p}: no {EXT} lights in this file")
    defs = ext.get("lights") if isinstance(ext, dict) else None
    if not isinstance(defs, list):
        raise _Invalid(f"extensions.{EXT}.lights", "must be a list")
    if EXT not in (g.extensionsUsed or []):
        msgs.append(f"extensionsUsed: does not name {EXT} (the glTF-Validator's error): read anyway")
    lights: list[Light] = []
    extras = (g.extras or {}).get("lighteditor", {}) if isinstance(g.extras, dict) else {}
    if not isinstance(extras, dict) or not isinstance(extras.get("ambient", []), list):
        raise _Invalid("extras.lighteditor", "must be an object with a list of ambient lights")
    for i, d in enumerate(extras.get("ambient", [])):
        lights.append(_parse_light(d, f"extras.lighteditor.ambient[{i}]", VERSION))
    # lights written into a user's file (io/gltf/into.py) keep ambient ones in the extension's extras
    inner = ext.get("extras") if isinstance(ext.get("extras"), dict) else {}
    inner = inner.get("lighteditor", {})
    if not isinstance(inner, dict) or not isinstance(inner.get("ambient", []), list):
        raise _Invalid(f"extensions.{EXT}.extras.lighteditor", "must be an object with a list of ambient lights")
    for i, d in enumerate(inner.get("ambient", [])):
        lights.append(_parse_light(d, f"extensions.{EXT}.extras.lighteditor.ambient[{i}]", VERSION))
    nodes = g.nodes or []
    if g.scenes:
        scene_ids = [g.scene] if g.scene is not None else list(range(len(g.scenes)))
        roots = [n for s in scene_ids for n in (g.scenes[s].nodes or [])]
    else:
        children = {c for n in nodes for c in (n.children or [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    stack = [(i, np.eye(4)) for i in roots]
    seen = set()
    used: set[int] = set()
    taken = 0
    while stack:
        i, parent = stack.pop(0)
        if not (isinstance(i, int) and 0 <= i < len(nodes)):
            raise _Invalid("nodes", f"no node {i!r}")
        if i in seen:
            raise _Invalid(f"nodes[{i}]", "is reached twice (a cycle or a shared child)")
        seen.add(i)
        node = nodes[i]
        try:
            with np.errstate(all="ignore"):          # overflow and NaN: the light's checks say which
                world = parent @ node_matrix(node)
        except (ValueError, TypeError) as e:
            raise _Invalid(f"nodes[{i}]", f"bad transform: {e}") from None
        stack += [(c, world) for c in (node.children or [])]
        ref_ = (node.extensions or {}).get(EXT)
        if ref_ is None:
            continue
        k = ref_.get("light") if isinstance(ref_, dict) else None
        where = f"nodes[{i}].extensions.{EXT}.light"
        if not isinstance(k, int) or isinstance(k, bool) or not (0 <= k < len(defs)):
            msgs.append(f"{where}: no light {k!r} (an unresolved reference): node skipped")
            continue
        used.add(k)
        path = f"extensions.{EXT}.lights[{k}]"
        try:
            light = _light_from(defs[k], path, world, node.name, msgs, from_blender(g))
        except _Invalid as e:
            name = defs[k].get("name") if isinstance(defs[k], dict) else None
            msgs.append(f"{e}: {f'light {name!r} ' if isinstance(name, str) and name else ''}skipped")
            continue
        lights.append(light)
        taken += 1
    for k, d in enumerate(defs):
        if k not in used:
            msgs.append(f"{_label(d, f'extensions.{EXT}.lights[{k}]')}: on no node of the scene "
                        f"(a light needs a node for its place): skipped")
    if taken == 0 and not lights:
        skipped = [m for m in msgs if m.endswith("skipped")]
        why = "; ".join(skipped + [m for m in msgs if m not in skipped]) if msgs else "the file defines no lights"
        raise GltfError(f"{p}: no light could be imported: {why}")
    read_profiles(lights, p.parent, msgs)        # IES files named in our extras: beside the file
    return lights, msgs


def _label(d, path: str) -> str:
    name = d.get("name") if isinstance(d, dict) else None
    return f"{path} ({name!r})" if isinstance(name, str) and name else path


def _light_from(d, path: str, world: np.ndarray, node_name, msgs: list[str], blender: bool = False) -> Light:
    """The light, checked as a preset's light would be (finite, within 1e15, cones);
    raises _Invalid naming the field for a light that cannot be taken."""
    light = _light_from_gltf(d, path, world, node_name, msgs, blender)
    _parse_light(_light_dict(light), path, VERSION)   # raises _Invalid naming the field
    return light


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _ours_agrees(ours: Light, d: dict, world: np.ndarray) -> str | None:
    """None when the glTF fields are what we would export for ``ours`` (the file was not
    edited elsewhere since), else what differs."""
    if is_area(ours):
        return area_agrees(ours, d, world)
    # a profiled point light is written as a spot covering its profile (not read yet here)
    shaped = isinstance(ours, PointLight) and bool(ours.ies) and d.get("type") == "spot"
    if ours.type != d.get("type") and not shaped:
        return "type"
    fit = fit_light(ours)
    want = {"color": list(ours.color), "intensity": fit.intensity}
    if not np.allclose(d.get("color", [1, 1, 1]), want["color"], rtol=1e-6, atol=1e-9):
        return "color"
    if not math.isclose(float(d.get("intensity", 1.0)), want["intensity"], rel_tol=1e-6, abs_tol=1e-12):
        return "intensity"
    if isinstance(ours, (PointLight, SpotLight)):
        rng = d.get("range")
        if (rng is None) != (fit.range is None) or (rng is not None and not math.isclose(rng, fit.range, rel_tol=1e-6)):
            return "range"
        scale = 1.0 + float(np.abs(ours.position).max())
        if not np.allclose(world[:3, 3], ours.position, rtol=0, atol=1e-9 * scale):
            return "position"
    if isinstance(ours, (DirectionalLight, SpotLight)) or shaped:
        f = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
        if np.linalg.norm(f) < 1e-12 or np.dot(f / np.linalg.norm(f), np.asarray(ours.direction) /
                                                np.linalg.norm(ours.direction)) < 1 - 1e-9:
            return "direction"
    if isinstance(ours, SpotLight):
        spot = d.get("spot") if isinstance(d.get("spot"), dict) else {}
        if not math.isclose(spot.get("outerConeAngle", -1.0), math.radians(ours.outer_cone_deg) / 2, rel_tol=1e-6):
            return "spot.outerConeAngle"
        if not math.isclose(spot.get("innerConeAngle", -1.0), gltf_spot(ours)["innerConeAngle"],
                            rel_tol=1e-6, abs_tol=1e-9):
            return "spot.innerConeAngle"
    return None


def _light_from_gltf(d, path: str, world: np.ndarray, node_name, msgs: list[str], blender: bool = False) -> Light:
    if not isinstance(d, dict):
        raise _Invalid(path, "not an object")
    ours = (d.get("extras") or {}).get("lighteditor") if isinstance(d.get("extras"), dict) else None
    if isinstance(ours, dict):
        light = _parse_light(ours, f"{path}.extras.lighteditor", VERSION)   # exact round trip
        try:
            differs = _ours_agrees(light, d, world)
        except (TypeError, ValueError):
            differs = "a field of the wrong kind"
        if differs is None:
            return light
        msgs.append(f"{_label(d, path)}: extras.lighteditor (our exact light) disagrees with the glTF "
                    f"{differs} (edited elsewhere?): the glTF fields are used")
    kind = d.get("type")
    if kind is None:
        raise _Invalid(f"{path}.type", "missing (the light has no type)")
    if kind not in ("directional", "point", "spot"):
        raise _Invalid(f"{path}.type", f"unknown light type {_brief(kind)}")
    name = d.get("name") or node_name or kind
    if not isinstance(name, str):
        name = kind
    label = _label(d, path)
    color = d.get("color", [1.0, 1.0, 1.0])
    if not isinstance(color, list) or len(color) != 3 or not all(_finite(c) and c >= 0 for c in color):
        raise _Invalid(f"{path}.color", f"must be 3 finite numbers >= 0, got {_brief(color)}")
    if max(color) > 1:
        msgs.append(f"{label}: color {_brief(color)} is above 1 (glTF's colours are 0..1): taken as written")
    intensity = _number(d, "intensity", path, 1.0)
    if intensity < 0:
        raise _Invalid(f"{path}.intensity", "must be >= 0")
    common = dict(color=tuple(float(c) for c in color), intensity=from_gltf_intensity(intensity), name=str(name))
    position = tuple(float(v) for v in world[:3, 3])
    forward = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
    n = np.linalg.norm(forward)
    if not n >= 1e-12:
        raise _Invalid(path, "the node's transform collapses its direction")
    direction = tuple(float(v) for v in forward / n)
    if kind != "spot" and "spot" in d:
        msgs.append(f"{label}: a {kind} light with a spot object: the spot object is ignored")
    unit = "lux" if kind == "directional" else "cd"
    if kind == "directional":
        if "range" in d:
            msgs.append(f"{label}: a directional light has no range (the glTF-Validator's rule): range ignored")
        msgs.append(f"{name}: directional {intensity:g} {unit} -> intensity {common['intensity']:.6g} (lux / pi)")
        return DirectionalLight(direction=direction, **common)
    rng = d.get("range")
    if rng is not None:
        rng = _number(d, "range", path, 0.0)
        if rng <= 0:
            raise _Invalid(f"{path}.range", "must be > 0")
    att = Attenuation(IMPORT_KC, 0.0, 1.0)
    mapped = (f"{name}: {kind} {intensity:g} {unit} -> intensity {common['intensity']:.6g} (cd / pi), inverse square "
              f"(Kc {IMPORT_KC:g}, Kl 0, Kq 1), {'no range' if rng is None else f'range {rng:g}'}")
    if kind == "point":
        msgs.append(mapped)
        return PointLight(position=position, attenuation=att, range=rng, **common)
    spot = d.get("spot")
    if spot is None:
        msgs.append(f"{label}: a spot light without its spot object (the schema requires one): "
                    f"the extension's defaults (innerConeAngle 0, outerConeAngle pi/4) used")
        spot = {}
    if not isinstance(spot, dict):
        raise _Invalid(f"{path}.spot", "must be an object")
    outer = _number(spot, "outerConeAngle", f"{path}.spot", math.pi / 4)
    inner = _number(spot, "innerConeAngle", f"{path}.spot", 0.0)
    if not (0 <= inner <= outer <= math.pi / 2 and outer > 0):
        raise _Invalid(f"{path}.spot", f"needs 0 <= innerConeAngle < outerConeAngle <= pi/2, got {inner:g}, {outer:g}")
    if inner == outer:
        msgs.append(f"{label}: innerConeAngle = outerConeAngle (the validator wants inner < outer): a hard edge")
    inner_deg, outer_deg, falloff, what = spot_from_gltf(inner, outer, blender)
    msgs.append(f"{mapped}; {what}")
    return SpotLight(position=position, direction=direction, attenuation=att, range=rng,
                     inner_cone_deg=inner_deg, outer_cone_deg=outer_deg, cone_falloff=falloff, **common)


__all__ = ["GltfError", "export_lights", "import_lights", "to_gltf", "nearest_ogre", "gltf_range", "export_fits",
           "export_report",
           "PresetError"]
