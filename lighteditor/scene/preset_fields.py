"""The preset format's field readers: each checks one value of a decoded JSON document
(a number in range, a 3-vector, a string from a set, a boolean, an object's keys) and
raises :class:`PresetError`'s internal twin with the path of the bad value, for
example ``lights[2].attenuation.linear: must be >= 0``. Used by presets.py (the document)."""

from __future__ import annotations

import math
from typing import Any

LARGEST = 1e15   # magnitude limit of every number: the GPU computes in float32 (d^2 stays finite)


class PresetError(ValueError):
    """A preset that cannot be read or written; the message names file and field."""


class _Invalid(Exception):
    def __init__(self, path: str, message: str) -> None:
        super().__init__(one_line(f"{path}: {message}" if path else message))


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


def _finite_number(v: Any, p: str) -> float:
    """``v`` as a float: a JSON number, finite, at most LARGEST in size (else _Invalid at ``p``)."""
    if not _is_number(v):
        raise _Invalid(p, f"must be a number, got {_kind(v)}")
    if not _finite(v):
        raise _Invalid(p, f"must be a finite number, got {v}")
    if abs(v) > LARGEST:
        raise _Invalid(p, f"must be at most {LARGEST:g} in size (the GPU computes in float32), got {_big(v)}")
    return float(v)


def _present(obj: dict, key: str, p: str, default: Any) -> bool:
    """Whether ``obj`` has ``key``; a required field (no ``default``) that is absent is
    "missing" at ``p``."""
    if key in obj:
        return True
    if default is None:
        raise _Invalid(p, "missing")
    return False


def _number(obj: dict, key: str, path: str, *, default: Any = None, minimum: float | None = None,
            exclusive_min: bool = False, maximum: float | None = None) -> float:
    p = _join(path, key)
    if not _present(obj, key, p, default):
        return default
    v = _finite_number(obj[key], p)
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
    if not _present(obj, key, p, default):
        return default
    v = obj[key]
    if not isinstance(v, list):
        raise _Invalid(p, f"must be a list of 3 numbers, got {_kind(v)}")
    if len(v) != 3:
        raise _Invalid(p, f"must have 3 components, got {len(v)}")
    out = []
    for i, c in enumerate(v):
        x = _finite_number(c, _join(p, i))
        if non_negative and x < 0:
            raise _Invalid(_join(p, i), "must be >= 0")
        out.append(x)
    if non_zero and math.sqrt(sum(c * c for c in out)) < 1e-12:
        raise _Invalid(p, "must not be a zero-length vector")
    return (out[0], out[1], out[2])


def _string(obj: dict, key: str, path: str, default: str | None = None,
            choices: tuple[str, ...] | None = None) -> str:
    p = _join(path, key)
    if not _present(obj, key, p, default):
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


def light_common(v: dict, path: str) -> dict:
    """The fields every light has (colour, intensity, name, enabled; a group and a temperature
    where given), checked: keyword arguments for its dataclass."""
    from .colour import KELVIN_MAX, KELVIN_MIN
    from .groups import group_problem

    common = dict(
        color=_vec3(v, "color", path, non_negative=True),
        intensity=_number(v, "intensity", path, default=1.0, minimum=0.0),
        name=_string(v, "name", path, default=""),
        enabled=_bool(v, "enabled", path, True),
    )
    if "group" in v:
        common["group"] = _string(v, "group", path)
        problem = group_problem(common["group"])
        if problem:
            raise _Invalid(_join(path, "group"), problem)
    if "temperature_k" in v:
        common["temperature_k"] = _number(v, "temperature_k", path, minimum=KELVIN_MIN, maximum=KELVIN_MAX)
    return common


def _close_match(key: str, allowed: set[str]) -> str | None:
    import difflib

    m = difflib.get_close_matches(key, sorted(allowed), n=1, cutoff=0.6)
    return m[0] if m else None
