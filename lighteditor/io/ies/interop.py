"""IES profiles through glTF and USD (issue 32): where a profiled light's file is written
relative to the file that names it, how glTF (which has no profiles) gets a profiled point
light as a spot whose cone covers the profile, what the export report says, and profiles
read back on import (relative to the imported file; one that cannot be read is said and
the light drawn without it)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...scene.lighting import profile_frame
from ...scene.lights import Light, PointLight
from .lights import ies_path, load_profile
from .lm63 import IesError

__all__ = ["gltf_cone", "profile_axis", "profile_file", "profile_note", "read_profiles", "rotation_of"]


def profile_file(light: Light, folder: Path | None) -> str | None:
    """The light's IES file as a file in ``folder`` names it: relative where it can be (the
    profile's own file when it was read, else the light's ``ies`` as written)."""
    name = getattr(light, "ies", None)
    if not name:
        return None
    profile = getattr(light, "profile", None)
    target = Path(profile.source) if profile is not None and profile.source else Path(name)
    if folder is None or not target.is_absolute():
        return target.as_posix() if not target.is_absolute() else str(target)
    try:
        return Path(os.path.relpath(target, Path(folder).resolve())).as_posix()
    except ValueError:                          # another drive
        return str(target)


def gltf_cone(light: Light) -> float | None:
    """A profiled point light's glTF spot: the outer cone half-angle (radians) covering its
    vertical range, where that is at most 90 degrees (glTF's widest spot); None otherwise
    (a light without a profile, or one lighting past 90 degrees: written as a point light)."""
    if not isinstance(light, PointLight) or light.profile is None:
        return None
    top = float(light.profile.vertical[-1])
    return math.radians(top) if top <= 90.0 else None


def profile_note(light: Light, label: str, fmt: str = "glTF") -> str | None:
    """The export report's line for a profiled light: what the format gets instead."""
    if not getattr(light, "ies", None):
        return None
    cone = gltf_cone(light) if fmt == "glTF" else None
    what = (f"written as a spot covering its profile (0-{math.degrees(cone):g} degrees)" if cone is not None
            else "written as its own type, unshaped" if fmt == "glTF" else "written with ShapingAPI's ies:file")
    std = "glTF has no IES profiles" if fmt == "glTF" else "USD renderers shape it by the file"
    return f"{label}: IES profile {Path(light.ies).name}: {std}: {what}; the profile is named in extras"


def read_profiles(lights: list[Light], folder: Path, msgs: list[str]) -> None:
    """Lights read from a file in ``folder`` naming IES files: each path made absolute and
    its profile read; one that cannot be read is said in ``msgs`` and dropped (the light is
    drawn unshaped)."""
    for i, light in enumerate(lights):
        name = getattr(light, "ies", None)
        if not name:
            continue
        path = ies_path(name, folder)
        try:
            light.profile = load_profile(path)
            light.ies = str(path.resolve())
        except IesError as e:
            msgs.append(f"{light.name or f'light {i}'}: its IES profile cannot be read ({e}): drawn without it")
            light.ies, light.profile, light.ies_rotation_deg = None, None, 0.0


def profile_axis(light: Light) -> np.ndarray | None:
    """A profiled light's horizontal angle 0 in the world (a USD light's local +X: UsdLux
    has no rule for it; vertical angle 0 is the light's -Z, its direction); None without a profile."""
    if not getattr(light, "ies", None):
        return None
    return profile_frame(light.direction, light.ies_rotation_deg)[0]


def rotation_of(direction, axis) -> float:
    """The ``ies_rotation_deg`` that puts a profile's horizontal angle 0 along ``axis`` (the
    inverse of :func:`profile_axis`), in (-180, 180]."""
    x0, z0, _ = profile_frame(direction, 0.0)
    a = np.asarray(axis, dtype=np.float64)
    r = math.degrees(math.atan2(float(a @ z0), float(a @ x0)))
    return 180.0 if r <= -180.0 else round(r, 9) + 0.0
