"""The preset format (JSON, versions 1 to 5): strict validation of text or parsed JSON
into a :class:`~lighteditor.scene.lights.Preset`, and back to indented JSON. Files are read
and written by lighteditor/io/preset_files.py.

The format is documented in docs/preset-format.md. Every error is a
:class:`PresetError` whose message names the file and the path of the bad value,
for example ``scene.json: lights[2].attenuation.linear: must be >= 0``.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

import numpy as np

from .area_lights import AREA_TYPES, SIZE_FIELDS, is_area, parse_area
from .lighting import CONE_FALLOFFS
from .lights import (
    ENCODINGS,
    SCENES,
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Light,
    Material,
    PointLight,
    Preset,
    SpotLight,
)
from .preset_fields import (
    LARGEST,  # noqa: F401 - part of the format (docs/preset-format.md)
    PresetError,
    _bool,
    _brief,
    _fmt,
    _Invalid,
    _is_number,
    _join,
    _kind,
    _number,
    _object,
    _string,
    _vec3,
    light_common,
    one_line,
)

FORMAT = "lighteditor-preset"
VERSION = 6          # the newest version this build writes; it reads every version in VERSIONS
VERSIONS = (1, 2, 3, 4, 5, 6)  # 2 adds "cast_shadows", "range", "material.model_colors"; 3 a light's "group",
                      # "output.exposure_ev" and "scene.ground"; 4 a point or spot light's "ies" profile,
                      # "ies_rotation_deg" and a profiled point light's "direction"; 5 a spot's "cone_falloff" and
                      # the rect, disk, sphere and tube lights; 6 the output's view transform ("view",
                      # "look", "display", "config": lighteditor/color/);
                      # a file is saved as the lowest version that holds it


MAX_BYTES = 16 * 1024 * 1024   # the largest preset file read (the biggest shipped one is ~30 KB)
MAX_DEPTH = 32                 # JSON nesting limit (a preset needs 4: lights[i].attenuation.linear)


_TOP = {"format", "version", "name", "scene", "camera", "material", "output", "background", "lights",
        "recovery"}
_RECOVERY = {"source", "saved_at"}   # an editor's crash-recovery copy: where it came from, when
_CAMERA = {"position", "target", "up", "fov_y_deg", "near", "far"}
_MATERIAL = {"diffuse", "specular", "shininess"}
_ATT = {"constant", "linear", "quadratic"}
_COMMON = {"type", "name", "enabled", "color", "intensity", "temperature_k"}
_LIGHT_KEYS = {
    "ambient": _COMMON,
    "directional": _COMMON | {"direction"},
    "point": _COMMON | {"position", "attenuation"},
    "spot": _COMMON | {"position", "direction", "attenuation", "inner_cone_deg", "outer_cone_deg"},
    # version 5: lights with a size (scene/area_lights.py); every one has a group
    "rect": _COMMON | {"group", "position", "direction", "tangent", "width", "height", "normalize"},
    "disk": _COMMON | {"group", "position", "direction", "radius", "normalize"},
    "sphere": _COMMON | {"group", "position", "radius", "normalize"},
    "tube": _COMMON | {"group", "position", "direction", "length", "radius", "normalize"},
}
_V2_LIGHT_KEYS = {"cast_shadows"}   # directional, point and spot lights, from version 2
_V2_RANGE = {"range"}               # point and spot lights, from version 2 (glTF's window)
_V2_MATERIAL = {"model_colors"}     # from version 2: a model's own base colours
_V3_LIGHT_KEYS = {"group"}          # every light, from version 3: its light group (scene/groups.py)
_V4_IES = {"ies", "ies_rotation_deg"}   # point and spot lights, from version 4 (an IES profile)
_V5_SPOT = {"cone_falloff", "radius"}   # spot lights, from version 5: "linear" or "smooth" (Blender's blend), a radius
_OUTPUT = {"encoding"}
_V3_OUTPUT = {"exposure_ev"}        # from version 3
_V6_OUTPUT = {"view", "look", "display", "config"}   # from version 6: a view transform through OpenColorIO
EXPOSURE_LIMIT = 32.0               # |exposure_ev| at most: 2^32 keeps float32 radiance finite


def _parse_attenuation(obj: dict, path: str) -> Attenuation:
    if "attenuation" not in obj:
        return Attenuation.ogre()
    p = _join(path, "attenuation")
    a = _object(obj["attenuation"], p, _ATT)
    return Attenuation(
        constant=_number(a, "constant", p, minimum=0.0, exclusive_min=True),
        linear=_number(a, "linear", p, minimum=0.0),
        quadratic=_number(a, "quadratic", p, minimum=0.0),
    )


def _parse_light(v: Any, path: str, version: int = 1) -> Light:
    if not isinstance(v, dict):
        raise _Invalid(path, f"must be an object, got {_kind(v)}")
    kind = _string(v, "type", path, choices=tuple(_LIGHT_KEYS))
    if kind in AREA_TYPES:
        return parse_area(v, path, kind, version, _LIGHT_KEYS[kind])       # scene/area_lights.py
    if "cast_shadows" in v:
        if kind == "ambient":
            raise _Invalid(_join(path, "cast_shadows"), "ambient lights cast no shadows")
        if version < 2:
            raise _Invalid(_join(path, "cast_shadows"), f'needs "version": 2 (this file says {version})')
    if "range" in v:
        if kind not in ("point", "spot"):
            raise _Invalid(_join(path, "range"), f"{kind} lights have no range (point and spot lights only)")
        if version < 2:
            raise _Invalid(_join(path, "range"), f'needs "version": 2 (this file says {version})')
    if "group" in v and version < 3:
        raise _Invalid(_join(path, "group"), f'needs "version": 3 (this file says {version})')
    for key in ("cone_falloff", "radius"):
        if key in v and kind == "spot" and version < 5:
            raise _Invalid(_join(path, key), f'needs "version": 5 (this file says {version})')
    profile_keys = _check_ies_keys(v, path, kind, version)
    _object(v, path, _LIGHT_KEYS[kind] | (_V2_LIGHT_KEYS if version >= 2 and kind != "ambient" else set())
            | (_V2_RANGE if version >= 2 and kind in ("point", "spot") else set())
            | (_V3_LIGHT_KEYS if version >= 3 else set()) | profile_keys
            | (_V5_SPOT if version >= 5 and kind == "spot" else set()))
    common = light_common(v, path)
    if kind == "ambient":
        return AmbientLight(**common)
    if kind != "ambient":
        common["cast_shadows"] = _bool(v, "cast_shadows", path, False)
    if kind == "directional":
        return DirectionalLight(direction=_vec3(v, "direction", path, non_zero=True), **common)
    position = _vec3(v, "position", path)
    att = _parse_attenuation(v, path)
    if "range" in v:
        common["range"] = _number(v, "range", path, minimum=0.0, exclusive_min=True)
    if "ies" in v:
        common["ies"] = _string(v, "ies", path)
        if not common["ies"].strip():
            raise _Invalid(_join(path, "ies"), "must name an IES file")
        common["ies_rotation_deg"] = _number(v, "ies_rotation_deg", path, default=0.0, minimum=-360.0,
                                             maximum=360.0)
    if kind == "point":
        if "ies" in v:
            common["direction"] = _vec3(v, "direction", path, default=(0.0, -1.0, 0.0), non_zero=True)
        return PointLight(position=position, attenuation=att, **common)
    inner = _number(v, "inner_cone_deg", path, minimum=0.0, maximum=180.0)
    outer = _number(v, "outer_cone_deg", path, minimum=0.0, exclusive_min=True, maximum=180.0)
    if inner > outer:
        raise _Invalid(_join(path, "inner_cone_deg"),
                       f"must be <= outer_cone_deg ({_fmt(outer)}), got {_fmt(inner)}")
    falloff = _string(v, "cone_falloff", path, default="linear", choices=CONE_FALLOFFS)
    radius = _number(v, "radius", path, default=0.0, minimum=0.0)
    if radius > 0 and common.get("cast_shadows"):
        raise _Invalid(_join(path, "cast_shadows"), "a spot with a radius casts no shadows yet (its soft shadows are "
                                                    "to come)")
    if radius > 0 and "ies" in common:
        raise _Invalid(_join(path, "radius"), "a spot with an IES profile has no radius (a profile shapes a point)")
    return SpotLight(position=position, direction=_vec3(v, "direction", path, non_zero=True),
                     attenuation=att, inner_cone_deg=inner, outer_cone_deg=outer, cone_falloff=falloff,
                     radius=radius, **common)


def _check_ies_keys(v: dict, path: str, kind: str, version: int) -> set:
    """The profile's keys this light may hold (format v4, point and spot lights; a point
    light's direction only with a profile), or _Invalid naming the first out of place."""
    for key in sorted(_V4_IES & set(v)):
        if kind not in ("point", "spot"):
            raise _Invalid(_join(path, key), f"{kind} lights take no IES profile (point and spot lights only)")
        if version < 4:
            raise _Invalid(_join(path, key), f'needs "version": 4 (this file says {version})')
    if "ies_rotation_deg" in v and "ies" not in v:
        raise _Invalid(_join(path, "ies_rotation_deg"), 'turns a profile: only with "ies"')
    if kind == "point" and "direction" in v and "ies" not in v:
        raise _Invalid(_join(path, "direction"), 'a point light has a direction only with an "ies" profile')
    if kind == "point" and version >= 4:
        return _V4_IES | {"direction"}
    return _V4_IES if kind == "spot" and version >= 4 else set()


def preset_from_dict(data: Any) -> Preset:
    """Validate a decoded JSON document; raises PresetError (without a file name)."""
    try:
        return _parse(data)
    except _Invalid as e:
        raise PresetError(str(e)) from None


def _parse(data: Any) -> Preset:
    if not isinstance(data, dict):
        raise _Invalid("", f"the document must be a JSON object, got {_kind(data)}")
    if "format" not in data:
        raise _Invalid("format", f"missing (expected {FORMAT!r})")
    if data["format"] != FORMAT:
        raise _Invalid("format", f"must be {FORMAT!r}, got {_brief(data['format'])}")
    if "version" not in data:
        raise _Invalid("version", f"missing (expected {VERSION})")
    if not _is_number(data["version"]) or data["version"] not in VERSIONS:
        raise _Invalid("version", f"unsupported version {_brief(data['version'])} (this build reads "
                       f"{', '.join(str(x) for x in VERSIONS[:-1])} and {VERSIONS[-1]})")
    version = int(data["version"])
    _object(data, "", _TOP)
    if "recovery" in data:                       # checked, not kept: see editor/recovery.py
        r = _object(data["recovery"], "recovery", _RECOVERY)
        if r.get("source") is not None:
            _string(r, "source", "recovery")
        _string(r, "saved_at", "recovery", default="")
    preset = Preset(
        name=_string(data, "name", "", default="Untitled"),
        background=_vec3(data, "background", "", default=(0.05, 0.05, 0.07), non_negative=True),
    )
    if isinstance(data.get("scene"), dict):
        if "ground" in data["scene"] and version < 3:
            raise _Invalid("scene.ground", f'needs "version": 3 (this file says {version})')
        sc = _object(data["scene"], "scene", {"model"} | ({"ground"} if version >= 3 else set()))
        model = _string(sc, "model", "scene")
        if not model.strip():
            raise _Invalid("scene.model", "must name a model file")
        preset.scene, preset.model = "model", model
        preset.ground = _bool(sc, "ground", "scene", False)
    else:
        preset.scene = _string(data, "scene", "", default="showcase", choices=SCENES)
    if "camera" in data:
        c = _object(data["camera"], "camera", _CAMERA)
        d = Camera()
        cam = Camera(
            position=_vec3(c, "position", "camera", default=d.position),
            target=_vec3(c, "target", "camera", default=d.target),
            up=_vec3(c, "up", "camera", default=d.up, non_zero=True),
            fov_y_deg=_number(c, "fov_y_deg", "camera", default=d.fov_y_deg, minimum=0.0,
                              exclusive_min=True),
            near=_number(c, "near", "camera", default=d.near, minimum=0.0, exclusive_min=True),
            far=_number(c, "far", "camera", default=d.far, minimum=0.0, exclusive_min=True),
        )
        if cam.fov_y_deg >= 180.0:
            raise _Invalid("camera.fov_y_deg", "must be < 180")
        if cam.far <= cam.near:
            raise _Invalid("camera.far", f"must be > near ({_fmt(cam.near)})")
        fwd = [t - p for t, p in zip(cam.target, cam.position)]
        n = math.sqrt(sum(x * x for x in fwd))
        if n < 1e-9:
            raise _Invalid("camera.target", "must differ from camera.position")
        up = cam.up
        cross = (fwd[1] * up[2] - fwd[2] * up[1], fwd[2] * up[0] - fwd[0] * up[2],
                 fwd[0] * up[1] - fwd[1] * up[0])
        if math.sqrt(sum(x * x for x in cross)) < 1e-9 * n * math.sqrt(sum(x * x for x in up)):
            raise _Invalid("camera.up", "must not be parallel to the view direction")
        preset.camera = cam
    if "material" in data:
        if isinstance(data["material"], dict) and "model_colors" in data["material"] and version < 2:
            raise _Invalid("material.model_colors", f'needs "version": 2 (this file says {version})')
        m = _object(data["material"], "material", _MATERIAL | (_V2_MATERIAL if version >= 2 else set()))
        d = Material()
        preset.material = Material(
            diffuse=_vec3(m, "diffuse", "material", default=d.diffuse, non_negative=True),
            specular=_vec3(m, "specular", "material", default=d.specular, non_negative=True),
            shininess=_number(m, "shininess", "material", default=d.shininess, minimum=0.0,
                              exclusive_min=True),
            model_colors=_bool(m, "model_colors", "material", False),
        )
    if "output" in data:
        if isinstance(data["output"], dict) and "exposure_ev" in data["output"] and version < 3:
            raise _Invalid("output.exposure_ev", f'needs "version": 3 (this file says {version})')
        if isinstance(data["output"], dict) and version < 6:
            for key in sorted(_V6_OUTPUT & set(data["output"])):
                raise _Invalid(f"output.{key}", f'needs "version": 6 (this file says {version})')
        o = _object(data["output"], "output", _OUTPUT | (_V3_OUTPUT if version >= 3 else set())
                    | (_V6_OUTPUT if version >= 6 else set()))
        preset.encoding = _string(o, "encoding", "output", default="srgb", choices=ENCODINGS)
        preset.exposure_ev = _number(o, "exposure_ev", "output", default=0.0, minimum=-EXPOSURE_LIMIT,
                                     maximum=EXPOSURE_LIMIT)
        preset.view = _string(o, "view", "output", default="standard") or "standard"
        preset.look = _string(o, "look", "output", default="")
        preset.display = _string(o, "display", "output", default="")
        preset.color_config = _string(o, "config", "output", default="")
    if "lights" in data:
        if not isinstance(data["lights"], list):
            raise _Invalid("lights", f"must be a list, got {_kind(data['lights'])}")
        preset.lights = [_parse_light(v, f"lights[{i}]", version) for i, v in enumerate(data["lights"])]
    return preset


def _reject_constant(token: str) -> float:
    raise ValueError(f"{token} is not valid JSON (numbers must be finite)")


def _too_deep(data: Any, limit: int) -> bool:
    """True when lists/objects nest deeper than ``limit`` (iterative: no recursion; only
    containers are visited)."""
    stack = [(data, 1)] if isinstance(data, (list, dict)) else []
    while stack:
        v, depth = stack.pop()
        if depth > limit:
            return True
        children = v.values() if isinstance(v, dict) else v
        stack.extend([(c, depth + 1) for c in children if isinstance(c, (list, dict))])
    return False


def json_text_depth(raw: bytes) -> int:
    """How deep lists and objects nest in valid JSON text, read from its bytes at once
    (numpy): brackets outside strings, a string's quotes being those not escaped by an odd
    run of backslashes."""
    import numpy as np

    a = np.frombuffer(raw, np.uint8)
    lut = np.zeros(256, np.int8)
    lut[[91, 123]], lut[[93, 125]], lut[34] = 1, -1, 2
    code = lut[a]
    at = np.flatnonzero(code)
    code = code[at]
    quote = code == 2
    slashes = np.flatnonzero(a == 92)
    if len(slashes) and quote.any():          # a quote after an odd run of backslashes is escaped
        q = at[quote]
        start = np.concatenate([[True], np.diff(slashes) != 1])
        run_first = slashes[np.maximum.accumulate(np.where(start, np.arange(len(slashes)), 0))]
        k = np.searchsorted(slashes, q) - 1
        before = (k >= 0) & (slashes[np.maximum(k, 0)] == q - 1)
        run = np.where(before, q - run_first[np.maximum(k, 0)], 0)
        real = np.zeros(len(at), bool)
        real[np.flatnonzero(quote)] = run % 2 == 0
        quote = real
    inside = (np.cumsum(quote) % 2 == 1) & ~quote
    step = np.where(inside | quote, 0, code).astype(np.int64)
    return int(np.cumsum(step).max(initial=0))


def loads(text: str, source: str = "<string>") -> Preset:
    """Parse and validate preset JSON text; ``source`` names it in messages. Every failure,
    hostile input included (deep nesting, NUL bytes, trailing data), is a PresetError."""
    if len(text) > MAX_BYTES:
        raise PresetError(f"{source}: too large for a preset ({len(text) / 2**20:.1f} MiB; "
                          f"the limit is {MAX_BYTES // 2**20} MiB)")
    if "\x00" in text:
        raise PresetError(f"{source}: not valid JSON: the file contains NUL bytes (not a text file)")
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        what = "data after the end of the JSON document" if e.msg == "Extra data" else e.msg
        raise PresetError(f"{source}: not valid JSON: {what} (line {e.lineno}, column {e.colno})") from None
    except RecursionError:
        raise PresetError(f"{source}: not a preset: nested deeper than {MAX_DEPTH} levels") from None
    except ValueError as e:
        raise PresetError(f"{source}: {one_line(str(e))}") from None
    if _too_deep(data, MAX_DEPTH):
        raise PresetError(f"{source}: not a preset: nested deeper than {MAX_DEPTH} levels")
    try:
        return _parse(data)
    except _Invalid as e:
        raise PresetError(f"{source}: {e}") from None


def _light_dict(light: Light) -> dict:
    d: dict[str, Any] = {"type": light.type}
    if light.name:
        d["name"] = light.name
    if not light.enabled:
        d["enabled"] = False
    d["color"] = list(light.color)
    if light.temperature_k is not None:
        d["temperature_k"] = light.temperature_k
    d["intensity"] = light.intensity
    if is_area(light):
        d["position"] = list(light.position)
        if light.type != "sphere":
            d["direction"] = list(light.direction)
        if light.type == "rect":
            d["tangent"] = list(light.tangent)
        for key in SIZE_FIELDS[light.type]:
            d[key] = getattr(light, key)
        if not light.normalize:
            d["normalize"] = False
        if light.group:
            d["group"] = light.group
        return d
    if isinstance(light, DirectionalLight):
        d["direction"] = list(light.direction)
    if isinstance(light, (PointLight, SpotLight)):
        d["position"] = list(light.position)
    if isinstance(light, SpotLight):
        d["direction"] = list(light.direction)
    if isinstance(light, (PointLight, SpotLight)):
        a = light.attenuation
        d["attenuation"] = {"constant": a.constant, "linear": a.linear, "quadratic": a.quadratic}
    if isinstance(light, SpotLight):
        d["inner_cone_deg"] = light.inner_cone_deg
        d["outer_cone_deg"] = light.outer_cone_deg
        if light.cone_falloff != "linear":
            d["cone_falloff"] = light.cone_falloff
        if light.radius > 0:
            d["radius"] = light.radius
    if getattr(light, "cast_shadows", False):
        d["cast_shadows"] = True
    if getattr(light, "range", None) is not None:
        d["range"] = light.range
    if light.group:
        d["group"] = light.group
    if getattr(light, "ies", None):
        d["ies"] = light.ies
        if light.ies_rotation_deg:
            d["ies_rotation_deg"] = light.ies_rotation_deg
        if isinstance(light, PointLight):
            d["direction"] = list(light.direction)
    return d


def format_version(preset: Preset) -> int:
    """The lowest format version that holds ``preset`` (5 with a smooth spot cone or a light with a size; 4 with an IES profile; 3 with a light group, an exposure
    or a ground under the model; else 1 unless a light casts shadows or has a range, or the material takes a
    model's own colours), so that files without the newer fields stay readable by older
    builds."""
    if _view_fields(preset):
        return 6
    if any(getattr(x, "cone_falloff", "linear") != "linear" or is_area(x) or getattr(x, "radius", 0.0) > 0
           for x in preset.lights):
        return 5
    if any(getattr(x, "ies", None) for x in preset.lights):
        return 4
    if preset.exposure_ev != 0.0 or any(x.group for x in preset.lights) or _has_ground(preset):
        return 3
    v2 = preset.material.model_colors or any(getattr(x, "cast_shadows", False) or getattr(x, "range", None)
                                             is not None for x in preset.lights)
    return 2 if v2 else 1


def _view_fields(preset: Preset) -> dict:
    """The output's view transform fields that differ from the defaults (format v6)."""
    fields = {"view": (preset.view, "standard"), "look": (preset.look, ""), "display": (preset.display, ""),
              "config": (preset.color_config, "")}
    return {k: v for k, (v, default) in fields.items() if v != default}


def _has_ground(preset: Preset) -> bool:
    return preset.scene == "model" and preset.ground


def preset_to_dict(preset: Preset) -> dict:
    c, m = preset.camera, preset.material
    return {
        "format": FORMAT,
        "version": format_version(preset),
        "name": preset.name,
        "scene": ({"model": preset.model, **({"ground": True} if preset.ground else {})}
                  if preset.scene == "model" else preset.scene),
        "camera": {"position": list(c.position), "target": list(c.target), "up": list(c.up),
                   "fov_y_deg": c.fov_y_deg, "near": c.near, "far": c.far},
        "material": {"diffuse": list(m.diffuse), "specular": list(m.specular),
                     "shininess": m.shininess, **({"model_colors": True} if m.model_colors else {})},
        "output": {"encoding": preset.encoding, **({"exposure_ev": preset.exposure_ev} if preset.exposure_ev else {}),
                   **_view_fields(preset)},
        "background": list(preset.background),
        "lights": [_light_dict(light) for light in preset.lights],
    }


_NUM = r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?"
_SHORT_ARRAY = re.compile(rf"\[\n\s*({_NUM}(?:,\n\s*{_NUM}){{0,3}})\n\s*\]")


def _one_line_arrays(text: str) -> str:
    """Put arrays of up to 4 numbers (vectors, colours) on one line in indented JSON. Only
    JSON's own line breaks match: a string value cannot hold a raw newline."""
    return _SHORT_ARRAY.sub(lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)


def _tidy(value):
    """Numbers as the user set them: a float that a float32 holds exactly (what the panel's
    widgets give, 48.47999954223633) is written as float32's shortest form (48.48), which reads
    back to the same float32; every other number as it is."""
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_tidy(v) for v in value]
    if isinstance(value, float) and math.isfinite(value) and abs(value) < 3e38 and float(np.float32(value)) == value:
        return float(str(np.float32(value)))
    return value


def dumps(preset: Preset) -> str:
    """Indented JSON, with vectors and colours on one line each (numbers :func:`_tidy`)."""
    data = _tidy(preset_to_dict(preset))
    text = _one_line_arrays(json.dumps(data, indent=2, allow_nan=False))
    # Refuse to write what we could not read back.
    preset_from_dict(json.loads(text))
    return text + "\n"
