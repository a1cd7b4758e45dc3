"""The preset format (JSON, versions 1 and 2): strict validation of text or parsed JSON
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

from .colour import KELVIN_MAX, KELVIN_MIN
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

FORMAT = "lighteditor-preset"
VERSION = 2          # the newest version this build writes; it reads every version in VERSIONS
VERSIONS = (1, 2)    # 2 adds "cast_shadows", "range", "material.model_colors"; a file is saved as the lowest version that holds it
LARGEST = 1e15   # magnitude limit of every number: the GPU computes in float32 (d^2 stays finite)


class PresetError(ValueError):
    """A preset that cannot be read or written; the message names file and field."""


class _Invalid(Exception):
    def __init__(self, path: str, message: str) -> None:
        super().__init__(one_line(f"{path}: {message}" if path else message))


MAX_BYTES = 16 * 1024 * 1024   # the largest preset file read (the biggest shipped one is ~30 KB)
MAX_DEPTH = 32                 # JSON nesting limit (a preset needs 4: lights[i].attenuation.linear)


def one_line(text: str, limit: int = 300) -> str:
    """``text`` with control characters escaped, shortened in the middle past ``limit``."""
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return text if len(text) <= limit else f"{text[: limit - 60]} ... {text[-50:]}"


def _brief(v: Any) -> str:
    """A short repr of a value from the file, for messages (deep or huge values cut)."""
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxstring, r.maxother, r.maxlist, r.maxdict = 2, 40, 40, 4, 4
    return r.repr(v)


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def _finite(v: float | int) -> bool:
    """Finite; an int is (JSON integers have any number of digits: no float conversion)."""
    return isinstance(v, int) or math.isfinite(v)


def _big(v: float | int) -> str:
    if isinstance(v, int):
        return f"{v:g}" if abs(v) < 1e300 else f"an integer of {len(str(abs(v)))} digits"
    return f"{v:g}"


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(obj: dict, key: str, path: str, *, default: Any = None, minimum: float | None = None,
            exclusive_min: bool = False, maximum: float | None = None) -> float:
    p = _join(path, key)
    if key not in obj:
        if default is None:
            raise _Invalid(p, "missing")
        return default
    v = obj[key]
    if not _is_number(v):
        raise _Invalid(p, f"must be a number, got {_kind(v)}")
    if not _finite(v):
        raise _Invalid(p, f"must be a finite number, got {v}")
    if abs(v) > LARGEST:
        raise _Invalid(p, f"must be at most {LARGEST:g} in size (the GPU computes in float32), got {_big(v)}")
    v = float(v)
    if minimum is not None:
        if exclusive_min and v <= minimum:
            raise _Invalid(p, f"must be > {_fmt(minimum)}")
        if not exclusive_min and v < minimum:
            raise _Invalid(p, f"must be >= {_fmt(minimum)}")
    if maximum is not None and v > maximum:
        raise _Invalid(p, f"must be <= {_fmt(maximum)}")
    return v


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else str(x)


def _kind(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    return {str: "a string", list: "a list", dict: "an object", int: "a number",
            float: "a number"}.get(type(v), type(v).__name__)


def _vec3(obj: dict, key: str, path: str, *, default: Any = None, non_negative: bool = False,
          non_zero: bool = False) -> tuple[float, float, float]:
    p = _join(path, key)
    if key not in obj:
        if default is None:
            raise _Invalid(p, "missing")
        return default
    v = obj[key]
    if not isinstance(v, list):
        raise _Invalid(p, f"must be a list of 3 numbers, got {_kind(v)}")
    if len(v) != 3:
        raise _Invalid(p, f"must have 3 components, got {len(v)}")
    out = []
    for i, c in enumerate(v):
        if not _is_number(c):
            raise _Invalid(_join(p, i), f"must be a number, got {_kind(c)}")
        if not _finite(c):
            raise _Invalid(_join(p, i), f"must be a finite number, got {c}")
        if abs(c) > LARGEST:
            raise _Invalid(_join(p, i), f"must be at most {LARGEST:g} in size (the GPU computes in float32), "
                                        f"got {_big(c)}")
        if non_negative and c < 0:
            raise _Invalid(_join(p, i), "must be >= 0")
        out.append(float(c))
    if non_zero and math.sqrt(sum(c * c for c in out)) < 1e-12:
        raise _Invalid(p, "must not be a zero-length vector")
    return (out[0], out[1], out[2])


def _string(obj: dict, key: str, path: str, default: str | None = None,
            choices: tuple[str, ...] | None = None) -> str:
    p = _join(path, key)
    if key not in obj:
        if default is None:
            raise _Invalid(p, "missing")
        return default
    v = obj[key]
    if not isinstance(v, str):
        raise _Invalid(p, f"must be a string, got {_kind(v)}")
    if choices is not None and v not in choices:
        raise _Invalid(p, f"must be one of {', '.join(repr(c) for c in choices)}, got {_brief(v)}")
    return v


def _bool(obj: dict, key: str, path: str, default: bool) -> bool:
    if key not in obj:
        return default
    v = obj[key]
    if not isinstance(v, bool):
        raise _Invalid(_join(path, key), f"must be true or false, got {_kind(v)}")
    return v


def _object(v: Any, path: str, allowed: set[str]) -> dict:
    if not isinstance(v, dict):
        raise _Invalid(path, f"must be an object, got {_kind(v)}")
    unknown = sorted(set(v) - allowed)
    if unknown:
        key = unknown[0]
        hint = _close_match(key, allowed)
        raise _Invalid(_join(path, key), "unknown key" + (f" (did you mean {hint!r}?)" if hint else ""))
    return v


def _close_match(key: str, allowed: set[str]) -> str | None:
    import difflib

    m = difflib.get_close_matches(key, sorted(allowed), n=1, cutoff=0.6)
    return m[0] if m else None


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
}
_V2_LIGHT_KEYS = {"cast_shadows"}   # directional, point and spot lights, from version 2
_V2_RANGE = {"range"}               # point and spot lights, from version 2 (glTF's window)
_V2_MATERIAL = {"model_colors"}     # from version 2: a model's own base colours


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
    _object(v, path, _LIGHT_KEYS[kind] | (_V2_LIGHT_KEYS if version >= 2 and kind != "ambient" else set())
            | (_V2_RANGE if version >= 2 and kind in ("point", "spot") else set()))
    common = dict(
        color=_vec3(v, "color", path, non_negative=True),
        intensity=_number(v, "intensity", path, default=1.0, minimum=0.0),
        name=_string(v, "name", path, default=""),
        enabled=_bool(v, "enabled", path, True),
    )
    if "temperature_k" in v:
        common["temperature_k"] = _number(v, "temperature_k", path, minimum=KELVIN_MIN, maximum=KELVIN_MAX)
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
    if kind == "point":
        return PointLight(position=position, attenuation=att, **common)
    inner = _number(v, "inner_cone_deg", path, minimum=0.0, maximum=180.0)
    outer = _number(v, "outer_cone_deg", path, minimum=0.0, exclusive_min=True, maximum=180.0)
    if inner > outer:
        raise _Invalid(_join(path, "inner_cone_deg"),
                       f"must be <= outer_cone_deg ({_fmt(outer)}), got {_fmt(inner)}")
    return SpotLight(position=position, direction=_vec3(v, "direction", path, non_zero=True),
                     attenuation=att, inner_cone_deg=inner, outer_cone_deg=outer, **common)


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
                       f"{' and '.join(str(x) for x in VERSIONS)})")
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
        sc = _object(data["scene"], "scene", {"model"})
        model = _string(sc, "model", "scene")
        if not model.strip():
            raise _Invalid("scene.model", "must name a model file")
        preset.scene, preset.model = "model", model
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
        o = _object(data["output"], "output", {"encoding"})
        preset.encoding = _string(o, "encoding", "output", default="srgb", choices=ENCODINGS)
    if "lights" in data:
        if not isinstance(data["lights"], list):
            raise _Invalid("lights", f"must be a list, got {_kind(data['lights'])}")
        preset.lights = [_parse_light(v, f"lights[{i}]", version) for i, v in enumerate(data["lights"])]
    return preset


def _reject_constant(token: str) -> float:
    raise ValueError(f"{token} is not valid JSON (numbers must be finite)")


def _too_deep(data: Any, limit: int) -> bool:
    """True when lists/objects nest deeper than ``limit`` (iterative: no recursion)."""
    stack = [(data, 1)]
    while stack:
        v, depth = stack.pop()
        if isinstance(v, (list, dict)):
            if depth > limit:
                return True
            stack.extend((c, depth + 1) for c in (v.values() if isinstance(v, dict) else v))
    return False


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
    if getattr(light, "cast_shadows", False):
        d["cast_shadows"] = True
    if getattr(light, "range", None) is not None:
        d["range"] = light.range
    return d


def format_version(preset: Preset) -> int:
    """The lowest format version that holds ``preset`` (1 unless a light casts shadows or
    has a range, or the material takes a model's own colours), so that files without the
    newer fields stay readable by older builds."""
    v2 = preset.material.model_colors or any(getattr(x, "cast_shadows", False) or getattr(x, "range", None)
                                             is not None for x in preset.lights)
    return 2 if v2 else 1


def preset_to_dict(preset: Preset) -> dict:
    c, m = preset.camera, preset.material
    return {
        "format": FORMAT,
        "version": format_version(preset),
        "name": preset.name,
        "scene": {"model": preset.model} if preset.scene == "model" else preset.scene,
        "camera": {"position": list(c.position), "target": list(c.target), "up": list(c.up),
                   "fov_y_deg": c.fov_y_deg, "near": c.near, "far": c.far},
        "material": {"diffuse": list(m.diffuse), "specular": list(m.specular),
                     "shininess": m.shininess, **({"model_colors": True} if m.model_colors else {})},
        "output": {"encoding": preset.encoding},
        "background": list(preset.background),
        "lights": [_light_dict(light) for light in preset.lights],
    }


_NUM = r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?"
_SHORT_ARRAY = re.compile(rf"\[\n\s*({_NUM}(?:,\n\s*{_NUM}){{0,3}})\n\s*\]")


def _one_line_arrays(text: str) -> str:
    """Put arrays of up to 4 numbers (vectors, colours) on one line in indented JSON. Only
    JSON's own line breaks match: a string value cannot hold a raw newline."""
    return _SHORT_ARRAY.sub(lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)


def dumps(preset: Preset) -> str:
    """Indented JSON, with vectors and colours on one line each."""
    data = preset_to_dict(preset)
    text = _one_line_arrays(json.dumps(data, indent=2, allow_nan=False))
    # Refuse to write what we could not read back.
    preset_from_dict(json.loads(text))
    return text + "\n"
