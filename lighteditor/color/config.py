"""Where an OCIO config comes from, and loading it (PyOpenColorIO, ``opencolorio`` 2.x).

A preset's ``output.config`` names it: "" (the default) is the editor's settings' config where
one is set (``set_user_config``: Settings.ocio_config), else ``$OCIO`` where that is set, else
OCIO's built-in CG config (ACES 2.0 and Un-tone-mapped views of a Linear Rec.709 scene);
"builtin" is that built-in config always; "blender" is Blender's own (AgX, Filmic, Khronos PBR
Neutral, Standard, their looks), found where Blender or its ``bpy`` wheel keeps it
(``datafiles/colormanagement/config.ocio``); anything else is a path to a ``config.ocio``
(relative to the preset's folder). A missing or broken config raises ViewError naming it."""

from __future__ import annotations

import glob
import importlib.util
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

BUILTIN = "cg-config-latest"
# the names a Linear Rec.709 (linear sRGB primaries) scene space goes by in the configs we know
LINEAR_709 = ("Linear Rec.709 (sRGB)", "lin_rec709_srgb", "Linear Rec.709", "lin_rec709", "Linear", "linear")


class ViewError(ValueError):
    """A view transform that cannot be applied: the message names the config and the field."""


@dataclass(frozen=True)
class ConfigSource:
    """A config resolved to what loads it: ``kind`` "builtin" (``where`` OCIO's name for it) or
    "file" (``where`` an absolute path); ``label`` says it in a status line."""

    kind: str
    where: str
    label: str


def blender_config_path() -> Path | None:
    """Blender's config.ocio: ``$LIGHTEDITOR_BLENDER_OCIO``, an importable ``bpy`` wheel, the
    ``bpy`` of ``$LIGHTEDITOR_BPY_PYTHON``'s environment (.ci/bpy-venv), or a Blender install
    under /usr/share, /opt or the home folder; None where there is none."""
    env = os.environ.get("LIGHTEDITOR_BLENDER_OCIO")
    if env:
        return Path(env) if Path(env).is_file() else None
    roots: list[str] = []
    try:
        spec = importlib.util.find_spec("bpy")
    except (ImportError, ValueError):
        spec = None
    if spec is not None and spec.submodule_search_locations:
        roots += list(spec.submodule_search_locations)
    bpy_python = os.environ.get("LIGHTEDITOR_BPY_PYTHON")
    if bpy_python:
        venv = Path(bpy_python).absolute().parent.parent          # (not resolved: a venv's python is a link)
        roots += glob.glob(str(venv / "lib" / "python3*" / "site-packages" / "bpy"))
    here = Path(__file__).resolve().parents[2]
    roots += glob.glob(str(here / ".ci" / "bpy-venv" / "lib" / "python3*" / "site-packages" / "bpy"))
    roots += glob.glob("/usr/share/blender") + glob.glob("/opt/blender*") + glob.glob(str(Path.home() / "blender*"))
    for root in roots:
        hits = sorted(glob.glob(os.path.join(root, "*", "datafiles", "colormanagement", "config.ocio")), reverse=True)
        hits += glob.glob(os.path.join(root, "datafiles", "colormanagement", "config.ocio"))
        if hits:
            return Path(hits[0])
    return None


_USER = {"config": ""}


def set_user_config(path: str) -> None:
    """The config a preset's default ("") means before $OCIO: the editor's settings' path ("": none)."""
    _USER["config"] = str(path or "")


def user_config() -> str:
    return _USER["config"]


def source_of(config: str, base_dir: Path | None = None) -> ConfigSource:
    """What ``output.config`` names (see the module's docstring); ViewError if it names nothing here."""
    if config in ("", None) and _USER["config"]:
        p = Path(_USER["config"]).expanduser()
        return ConfigSource("file", str(p.resolve()), f"the settings' config ({_USER['config']})")
    if config in ("", None):
        env = os.environ.get("OCIO")
        if env:
            return ConfigSource("file", str(Path(env).expanduser().resolve()), f"$OCIO ({env})")
        return ConfigSource("builtin", BUILTIN, "OCIO's built-in CG config")
    if config == "builtin":
        return ConfigSource("builtin", BUILTIN, "OCIO's built-in CG config")
    if config == "blender":
        p = blender_config_path()
        if p is None:
            raise ViewError('output.config: "blender": no Blender config.ocio found here (install Blender or '
                            "the bpy wheel, or set LIGHTEDITOR_BLENDER_OCIO to its datafiles/colormanagement/config.ocio)")
        return ConfigSource("file", str(p), f"Blender's config ({p.parent.parent.parent.name})")
    p = Path(config).expanduser()
    if not p.is_absolute() and base_dir is not None:
        p = base_dir / p
    return ConfigSource("file", str(p.resolve()), str(config))


def load_config(source: ConfigSource):
    """The PyOpenColorIO Config of ``source`` (cached by path and modification time)."""
    try:
        import PyOpenColorIO  # noqa: F401
    except ImportError as e:  # pragma: no cover - a dependency
        raise ViewError(f"output.view: OpenColorIO is not installed ({e}): pip install opencolorio") from None
    if source.kind == "builtin":
        return _load("builtin", source.where, 0.0)
    p = Path(source.where)
    if not p.is_file():
        raise ViewError(f"output.config: {source.label}: no such file {p}")
    return _load("file", str(p), p.stat().st_mtime)


@lru_cache(maxsize=8)
def _load(kind: str, where: str, mtime: float):
    import PyOpenColorIO as OCIO
    try:
        if kind == "builtin":
            cfg = OCIO.Config.CreateFromBuiltinConfig(where)
        else:
            cfg = OCIO.Config.CreateFromFile(where)
        cfg.validate()
    except Exception as e:  # OCIO raises its own Exception type with the reason
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ViewError(f"output.config: {where}: not a usable OCIO config: {first}") from None
    return cfg


def input_space(cfg) -> str:
    """The config's colour space for our radiance (linear, sRGB primaries): by the names it goes
    by; ViewError if the config has none of them."""
    for name in LINEAR_709:
        cs = cfg.getColorSpace(name)
        if cs is not None:
            return cs.getName()
    raise ViewError("output.config: the config has no Linear Rec.709 colour space (looked for "
                    + ", ".join(repr(n) for n in LINEAR_709) + ")")


__all__ = ["BUILTIN", "ConfigSource", "ViewError", "blender_config_path", "input_space", "load_config",
           "set_user_config", "source_of", "user_config"]
