"""Structural checks of a glTF 2.0 document before any library walks it.

Both the model reader (gltf/mesh.py) and the light importer (pygltflib) read glTF; neither
says clearly what is wrong with an empty or truncated GLB, and a node graph whose
children form a cycle can send a walker round forever. :func:`read_document` parses the
JSON (of a ``.gltf``, or the first chunk of a ``.glb``) and :func:`check_document`
checks what the walkers rely on. Errors are :class:`GltfStructureError` with the
path of the bad value and no file name; callers prefix the file.
"""

from __future__ import annotations

import json
import struct
from typing import Any

from ...scene.presets import json_text_depth  # one nesting check for every JSON we read

GLB_MAGIC = b"glTF"
CHUNK_JSON = 0x4E4F534A
MAX_DEPTH = 64      # JSON nesting; extensions and extras nest a little, never this deep


class GltfStructureError(ValueError):
    """The document is not structurally valid glTF; the message has the path."""


def glb_json_chunk(data: bytes) -> bytes:
    """The JSON chunk of a binary glTF, with the header and chunk bounds checked."""
    if len(data) == 0:
        raise GltfStructureError("empty file (0 bytes), not a GLB")
    if len(data) < 20:
        raise GltfStructureError(f"truncated GLB: {len(data)} bytes, shorter than its headers (20)")
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != GLB_MAGIC:
        raise GltfStructureError("not a GLB file (it does not start with 'glTF')")
    if version != 2:
        raise GltfStructureError(f"GLB version {version} (only glTF 2 is read)")
    if length > len(data):
        raise GltfStructureError(f"truncated GLB: the header says {length} bytes, the file has {len(data)}")
    chunk_len, chunk_type = struct.unpack_from("<II", data, 12)
    if chunk_type != CHUNK_JSON:
        raise GltfStructureError("the first GLB chunk is not JSON")
    if 20 + chunk_len > length:
        raise GltfStructureError(f"truncated GLB: its JSON chunk ({chunk_len} bytes) runs past the end")
    return data[20: 20 + chunk_len]


def read_document(data: bytes, binary: bool) -> dict:
    """The glTF JSON of a ``.glb`` (``binary``) or ``.gltf`` file's bytes."""
    raw = glb_json_chunk(data) if binary else data
    raw = raw.rstrip(b"\x00 ") if binary else raw         # GLB pads its JSON chunk
    if not raw.strip():
        raise GltfStructureError("the GLB's JSON chunk is empty" if binary else "empty file, not glTF JSON")
    if b"\x00" in raw:
        raise GltfStructureError("the JSON contains NUL bytes")
    try:
        text = raw.decode("utf-8-sig")
        doc = json.loads(text)
    except UnicodeDecodeError:
        raise GltfStructureError("the JSON is not UTF-8 text") from None
    except RecursionError:
        raise GltfStructureError(f"the JSON is nested deeper than {MAX_DEPTH} levels") from None
    except json.JSONDecodeError as e:
        raise GltfStructureError(f"not valid JSON: {e.msg} (line {e.lineno}, column {e.colno})") from None
    if json_text_depth(raw) > MAX_DEPTH:
        raise GltfStructureError(f"the JSON is nested deeper than {MAX_DEPTH} levels")
    if _long_integer_token(raw) and _huge_integer(doc):      # (an integer of 19+ digits: look closer)
        raise GltfStructureError("the JSON has an integer beyond 2^63 (no glTF number is that large)")
    if not isinstance(doc, dict):
        raise GltfStructureError("the document must be a JSON object")
    return doc




_ARRAYS = ("accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials", "meshes",
           "nodes", "samplers", "scenes", "skins", "textures")
_NODE_NUMBERS = {"translation": 3, "rotation": 4, "scale": 3, "matrix": 16}


def _brief(v: Any) -> str:
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxstring, r.maxother, r.maxlist, r.maxdict = 2, 30, 30, 4, 4
    return r.repr(v)


_NUMBER_TYPES = frozenset((int, float))      # (not bool: type(True) is bool)


def _long_integer_token(raw: bytes) -> bool:
    """Whether the JSON text may hold an integer of 19 or more digits (a run of digits not
    part of a fraction or an exponent), found with numpy over its bytes at once."""
    import numpy as np

    a = np.frombuffer(raw, np.uint8)
    digit = ((a >= 48) & (a <= 57)).view(np.int8)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], digit, [0]])))
    starts, ends = edges[::2], edges[1::2]
    long = (ends - starts) >= 19
    if not long.any():
        return False
    starts, ends = starts[long], ends[long]
    pad = np.concatenate([[32], a, [32]])              # (index + 1: the byte before and after each run)
    before, after = pad[starts], pad[ends + 1]
    sign = before == ord("-")
    before = np.where(sign, pad[np.maximum(starts - 1, 0)], before)
    fraction = (np.isin(before, np.frombuffer(b".eE+", np.uint8))
                | np.isin(after, np.frombuffer(b".eE", np.uint8)))
    return bool((~fraction).any())


def _huge_integer(data: Any) -> bool:
    stack = [data]
    while stack:
        v = stack.pop()
        if isinstance(v, int) and not isinstance(v, bool) and abs(v) >= 2**63:
            return True
        if isinstance(v, (list, dict)):
            stack.extend(v.values() if isinstance(v, dict) else v)
    return False


def _index(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _list(doc: dict, key: str) -> list:
    v = doc.get(key, [])
    if v is None:
        return []
    if not isinstance(v, list):
        raise GltfStructureError(f"{key}: must be a list")
    return v


def check_document(doc: dict, max_buffer_bytes: int | None = None) -> None:
    """Nodes, children and scenes refer to nodes that exist; no node is its own ancestor
    (no cycles) and none has two parents (the spec's strict tree); the buffers declare
    at most ``max_buffer_bytes`` in all."""
    for key in ("asset", "extensions", "extras"):     # (extras may be anything; readers need objects)
        if doc.get(key) is not None and not isinstance(doc[key], dict):
            raise GltfStructureError(f"{key}: must be an object")
    for key in ("extensionsUsed", "extensionsRequired"):
        v = doc.get(key)
        if v is not None and not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
            raise GltfStructureError(f"{key}: must be a list of names")
    for key in _ARRAYS:
        for i, item in enumerate(_list(doc, key)):
            if not isinstance(item, dict):
                raise GltfStructureError(f"{key}[{i}]: must be an object")
            for sub in ("extensions", "extras"):
                if item.get(sub) is not None and not isinstance(item[sub], dict):
                    raise GltfStructureError(f"{key}[{i}].{sub}: must be an object")
    nodes = _list(doc, "nodes")
    parent: dict[int, int] = {}
    for i, node in enumerate(nodes):
        for key, n in _NODE_NUMBERS.items():
            v = node.get(key)
            if v is not None and not (type(v) is list and len(v) == n and set(map(type, v)) <= _NUMBER_TYPES):
                raise GltfStructureError(f"nodes[{i}].{key}: must be a list of {n} numbers, got {_brief(v)}")
        if node.get("name") is not None and not isinstance(node["name"], str):
            raise GltfStructureError(f"nodes[{i}].name: must be a string")
        children = node.get("children") or []
        if not isinstance(children, list):
            raise GltfStructureError(f"nodes[{i}].children: must be a list")
        for c in children:
            if not _index(c) or not 0 <= c < len(nodes):
                raise GltfStructureError(f"nodes[{i}].children: no node {_brief(c)}")
            if c == i:
                raise GltfStructureError(f"nodes[{i}].children: the node is its own child (a cycle)")
            if c in parent and parent[c] != i:
                raise GltfStructureError(f"nodes[{c}]: has two parents (nodes {parent[c]} and {i})")
            parent[c] = i
    # with one parent each, a cycle is a walk up the parents that comes back
    done: set[int] = set()
    for start in list(parent):                        # (a root has no parent: nothing to walk)
        path, n = [], start
        on_path: set[int] = set()
        while n in parent and n not in done:
            if n in on_path:
                loop = path[path.index(n):] + [n]
                raise GltfStructureError("nodes: the children form a cycle ("
                                         + " -> ".join(f"nodes[{k}]" for k in reversed(loop)) + ")")
            on_path.add(n)
            path.append(n)
            n = parent[n]
        done.update(path)
    scenes = _list(doc, "scenes")
    for s, scene in enumerate(scenes):
        if not isinstance(scene, dict):
            raise GltfStructureError(f"scenes[{s}]: must be an object")
        roots = scene.get("nodes") or []
        if not isinstance(roots, list):
            raise GltfStructureError(f"scenes[{s}].nodes: must be a list")
        if roots and set(map(type, roots)) <= {int} and 0 <= min(roots) and max(roots) < len(nodes):
            continue                                  # (all good, checked at once)
        for r in roots:
            if not _index(r) or not 0 <= r < len(nodes):
                raise GltfStructureError(f"scenes[{s}].nodes: no node {_brief(r)}")
    scene = doc.get("scene")
    if scene is not None and (not _index(scene) or not 0 <= scene < len(scenes)):
        raise GltfStructureError(f"scene: no scene {_brief(scene)}")
    total = 0
    for b, buf in enumerate(_list(doc, "buffers")):
        if not isinstance(buf, dict):
            raise GltfStructureError(f"buffers[{b}]: must be an object")
        n = buf.get("byteLength")
        if not _index(n) or n < 0:
            raise GltfStructureError(f"buffers[{b}].byteLength: must be a whole number >= 0")
        total += n
    if max_buffer_bytes is not None and total > max_buffer_bytes:
        raise GltfStructureError(f"buffers: {total / 2**20:.1f} MiB declared, over the limit of "
                                 f"{max_buffer_bytes / 2**20:g} MiB")


__all__ = ["GltfStructureError", "check_document", "glb_json_chunk", "read_document"]
