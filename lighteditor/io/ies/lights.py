"""A preset's IES profiles: each point or spot light's ``ies`` file found (relative to the
preset's folder, like a model) and read once (cached by path, size and modification time),
into the light's ``profile``; and a file picked in the editor checked before it is taken."""

from __future__ import annotations

from pathlib import Path

from ...scene.lights import Preset
from ...scene.presets import PresetError
from .lm63 import IesError, IesProfile, read_ies

__all__ = ["attach_profiles", "ies_path", "load_profile"]

_CACHE: dict[tuple, IesProfile] = {}
_CACHE_MAX = 64


def ies_path(name: str, base_dir: Path | None) -> Path:
    """The file a light's ``ies`` names: as written, relative to ``base_dir`` when it is not absolute."""
    p = Path(name).expanduser()
    return p if p.is_absolute() or base_dir is None else base_dir / p


def load_profile(path: str | Path) -> IesProfile:
    """The profile in ``path`` (read again only when the file changed); IesError naming the file."""
    p = Path(path)
    try:
        st = p.stat()
        key = (str(p.resolve()), st.st_size, st.st_mtime_ns)
    except OSError:
        key = None
    if key is not None and key in _CACHE:
        return _CACHE[key]
    profile = read_ies(p)
    if key is not None:
        if len(_CACHE) >= _CACHE_MAX:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = profile
    return profile


def attach_profiles(preset: Preset, source: str | None = None, reload: bool = False) -> None:
    """Read the profile of every light with an ``ies`` file and no profile yet (every one with
    ``reload``). A file that cannot be read raises PresetError naming ``source`` (the preset),
    the light's field and the IES file's problem; no light is changed then."""
    found = {}
    for i, light in enumerate(preset.lights):
        name = getattr(light, "ies", None)
        if not name or (light.profile is not None and not reload):
            continue
        try:
            found[i] = load_profile(ies_path(name, preset.base_dir))
        except IesError as e:
            where = f"{source}: " if source else ""
            raise PresetError(f"{where}lights[{i}].ies: {e}") from None
    for i, profile in found.items():
        preset.lights[i].profile = profile
