"""Light groups: which layer of a render's passes each light's contribution goes to
(compositing: Blender's light groups, V-Ray's Light Select). A light with a ``group`` is
in that group; a light without one is a group of its own, named after the light (its
name, else its type and number, ``"point 3"``), with ``_2``, ``_3``... added where that
name is taken by a group or by another light's. ``beauty`` and ``background`` are the
names of the passes beside the groups, so no group may take them."""

from __future__ import annotations

RESERVED = ("beauty", "background")
MAX_NAME = 64            # characters in a group name


def group_problem(name: str) -> str | None:
    """Why ``name`` cannot be a light group (None when it can): the format's check."""
    if not name.strip():
        return "must not be empty (leave the key out for a group of the light's own)"
    if len(name) > MAX_NAME:
        return f"must be at most {MAX_NAME} characters, got {len(name)}"
    if not name.isprintable():
        return "must hold printable characters only"
    if "." in name:
        return "must not contain '.' (it separates a layer from its channel: <group>.R)"
    if name != name.strip():
        return "must not start or end with a space"
    if name.lower() in RESERVED:
        return f"{name!r} is the name of a pass of its own ({', '.join(RESERVED)})"
    return None


def _own_name(light, index: int) -> str:
    name = (light.name or "").strip().replace(".", "_")[:MAX_NAME]
    if not name or not name.isprintable() or name.lower() in RESERVED:
        name = f"{light.type} {index}"
    return name


def light_groups(lights) -> dict[str, list[int]]:
    """Group name -> the indices of its lights, groups in the order their first light
    comes (every light in exactly one group; disabled lights too: their passes are 0)."""
    named = {x.group for x in lights if x.group}
    out: dict[str, list[int]] = {}
    for i, x in enumerate(lights):
        if x.group:
            out.setdefault(x.group, []).append(i)
            continue
        base = _own_name(x, i)
        name, k = base, 2
        while name in out or name in named:
            name, k = f"{base}_{k}", k + 1
        out[name] = [i]
    return out
