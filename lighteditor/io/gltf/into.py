"""Lights written back into the user's own glTF (``export-gltf PRESET --into scene.glb -o
out.glb``, File > Export lights into...): a copy of the file with its KHR_lights_punctual
lights replaced by the preset's, everything else kept as it was.

- The JSON is the original's but for the extension's ``lights`` (and ``extras``, where
  ambient lights, which glTF lacks, ride in ``extras.lighteditor.ambient``), the light
  nodes and ``extensionsUsed``: the old light nodes go (a light node that also holds a
  mesh, a camera, a skin or children, or that an animation or a skin refers to, stays and
  only loses its light), and every node index in the file (scene roots, children, skin
  joints and skeletons, animation targets) follows; the new lights are nodes of their own
  appended under the scene's root, as ``export-gltf`` writes them (io/gltf/lights.py).
- A .glb keeps its binary chunk byte for byte; a .gltf keeps its ``uri``s as written,
  so a copy into another folder is refused while it refers to files by relative path.
- Refused (nothing written): writing over the input unless ``in_place``; another
  extension than the input's. The write is atomic (io/writes.py)."""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

from ...scene.lights import AmbientLight, Light
from ...scene.presets import _light_dict
from ..writes import WriteError, atomic_write
from .check import CHUNK_JSON, GLB_MAGIC
from .lights import EXT, GltfError, export_fits, export_report, read_gltf, to_gltf

__all__ = ["replace_lights", "write_lights_into"]

_KEEP_KEYS = {"name", "translation", "rotation", "scale", "matrix", "extensions", "extras"}


def _referenced_nodes(doc: dict) -> set[int]:
    out = set()
    for skin in doc.get("skins") or []:
        out |= set(skin.get("joints") or [])
        if skin.get("skeleton") is not None:
            out.add(skin["skeleton"])
    for anim in doc.get("animations") or []:
        for ch in anim.get("channels") or []:
            node = (ch.get("target") or {}).get("node")
            if node is not None:
                out.add(node)
    return out


def _remap(doc: dict, new_index: dict[int, int]) -> None:
    """Every node index in ``doc`` through ``new_index`` (removed nodes are not referenced)."""
    for scene in doc.get("scenes") or []:
        if "nodes" in scene:
            scene["nodes"] = [new_index[i] for i in scene["nodes"] if i in new_index]
    for node in doc.get("nodes") or []:
        if "children" in node:
            node["children"] = [new_index[i] for i in node["children"] if i in new_index]
    for skin in doc.get("skins") or []:
        if "joints" in skin:
            skin["joints"] = [new_index[i] for i in skin["joints"]]
        if skin.get("skeleton") is not None:
            skin["skeleton"] = new_index[skin["skeleton"]]
    for anim in doc.get("animations") or []:
        for ch in anim.get("channels") or []:
            t = ch.get("target") or {}
            if t.get("node") is not None:
                t["node"] = new_index[t["node"]]


def replace_lights(doc: dict, lights: list[Light], folder: Path | None = None) -> tuple[dict, int, int]:
    """A copy of the glTF JSON ``doc`` with its lights replaced by ``lights``; also the
    number of light nodes removed and of those kept without their light."""
    doc = json.loads(json.dumps(doc))
    nodes = doc.get("nodes") or []
    referenced = _referenced_nodes(doc)
    drop, stripped = set(), 0
    for i, node in enumerate(nodes):
        ext = node.get("extensions") or {}
        if EXT not in ext:
            continue
        if set(node) - _KEEP_KEYS or i in referenced or {k for k in ext if k != EXT}:
            del ext[EXT]                     # it holds more than the light: keep it, without the light
            if not ext:
                del node["extensions"]
            stripped += 1
        else:
            drop.add(i)
    kept = [i for i in range(len(nodes)) if i not in drop]
    new_index = {old: new for new, old in enumerate(kept)}
    _remap(doc, new_index)
    doc["nodes"] = [nodes[i] for i in kept]
    g = to_gltf([x for x in lights if not isinstance(x, AmbientLight)], export_fits(
        [x for x in lights if not isinstance(x, AmbientLight)]), folder)
    gd = json.loads(g.gltf_to_json())
    new_nodes = gd.get("nodes") or []
    defs = (gd.get("extensions") or {}).get(EXT, {}).get("lights", [])
    ambient = [_light_dict(x) for x in lights if isinstance(x, AmbientLight)]
    exts = doc.setdefault("extensions", {})
    used = doc.get("extensionsUsed") or []
    if defs or ambient:
        block = {"lights": defs}
        if ambient:
            block["extras"] = {"lighteditor": {"ambient": ambient}}
        exts[EXT] = block
        if EXT not in used:
            doc["extensionsUsed"] = [*used, EXT]
    else:
        exts.pop(EXT, None)
        if not exts:
            del doc["extensions"]
        if EXT in used:
            doc["extensionsUsed"] = [u for u in used if u != EXT]
            if not doc["extensionsUsed"]:
                del doc["extensionsUsed"]
    first = len(doc["nodes"])
    doc["nodes"] += new_nodes
    if not doc["nodes"]:
        del doc["nodes"]
    if new_nodes:
        scenes = doc.get("scenes")
        if scenes:
            root = scenes[doc.get("scene", 0) or 0]
            root["nodes"] = [*(root.get("nodes") or []), *range(first, first + len(new_nodes))]
    return doc, len(drop), stripped


def _glb(doc: dict, original: bytes) -> bytes:
    """A GLB of ``doc`` with every chunk of ``original`` after its JSON kept byte for byte."""
    text = json.dumps(doc, ensure_ascii=False, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    rest, offset = b"", 12
    _, length = struct.unpack_from("<II", original, 4)
    chunk_len, _ = struct.unpack_from("<II", original, offset)
    offset += 8 + chunk_len                              # past the JSON chunk
    rest = original[offset:length]
    body = struct.pack("<II", len(text), CHUNK_JSON) + text + rest
    return struct.pack("<4sII", GLB_MAGIC, 2, 12 + len(body)) + body


def _relative_uris(doc: dict) -> list[str]:
    out = []
    for key in ("buffers", "images"):
        for item in doc.get(key) or []:
            uri = item.get("uri")
            if isinstance(uri, str) and not uri.startswith("data:") and "://" not in uri:
                out.append(uri)
    return out


def write_lights_into(lights: list[Light], src: str | os.PathLike, dst: str | os.PathLike,
                      in_place: bool = False) -> list[str]:
    """Write a copy of ``src`` with its lights replaced by ``lights`` to ``dst`` (see the
    module); returns the report (one line per light, then what was kept). GltfError
    (one line naming the file) and nothing written when it cannot."""
    s, d = Path(src), Path(dst)
    if s.suffix.lower() not in (".gltf", ".glb"):
        raise GltfError(f"{s}: --into needs a .gltf or .glb file")
    if d.suffix.lower() != s.suffix.lower():
        raise GltfError(f"{d}: must end in {s.suffix.lower()}, as {s.name} does (the file is copied, not converted)")
    same = d.exists() and s.exists() and os.path.samefile(s, d)
    if same and not in_place:
        raise GltfError(f"{d}: is the input file itself: give --in-place to replace it, or another -o")
    data, binary, doc = read_gltf(s)
    uris = _relative_uris(doc)
    if uris and d.resolve().parent != s.resolve().parent:
        raise GltfError(f"{d}: {s.name} refers to {uris[0]!r} by a relative path: write the copy into "
                        f"{s.resolve().parent} (or use a .glb)")
    new, removed, stripped = replace_lights(doc, lights, d.resolve().parent)
    content = _glb(new, data) if binary else (json.dumps(new, indent=2, ensure_ascii=False) + "\n").encode()
    try:
        atomic_write(d, content)
    except WriteError as e:
        raise GltfError(str(e)) from None
    kept = ", ".join(f"{len(doc.get(k) or [])} {k}" for k in ("meshes", "materials", "textures", "cameras",
                                                              "animations", "skins") if doc.get(k))
    report = export_report(lights)
    report.append(f"replaced {len(((doc.get('extensions') or {}).get(EXT) or {}).get('lights') or [])} lights "
                  f"of {s.name} ({removed} light nodes removed, {stripped} kept without their light); "
                  f"kept {kept or 'everything else'} as they were")
    return report
