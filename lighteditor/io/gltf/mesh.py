"""The triangles of a glTF 2.0 file (``.gltf`` or ``.glb``) as its file describes them,
read with numpy views of its buffers (no per-vertex Python):

- every node of the scene (``scene``, else the first, else every root node) with a mesh,
  its world matrix the product of its ancestors' (``matrix`` or T * R * S); positions
  transformed by it, ``NORMAL`` by its inverse transpose and renormalised; a node whose
  matrix mirrors (negative determinant) has its triangles' winding reversed (the spec);
- vertices exactly as the file has them: never merged, never re-derived;
- a primitive without ``NORMAL`` gets flat face normals (the spec's MUST); zero-length or
  non-finite normals fall back to their face's normal, counted in a note;
- triangle lists, strips and fans (points and lines are skipped, said in a note);
- each primitive's material: ``baseColorFactor`` (exact floats) and ``baseColorTexture``
  (its image and its ``TEXCOORD_n``, v flipped to point up).

Errors are ModelError naming the file and the glTF path of the bad value."""

from __future__ import annotations

import base64
import io
import struct
from urllib.parse import unquote

import numpy as np

from ...scene.presets import one_line
from ..mesh_common import FormatError as _Bad
from ..mesh_common import bad_normals_note, split_bad_normals
from ..surface import tangents_from_uv
from .check import CHUNK_JSON, glb_json_chunk
from .instances import mesh_instances, node_worlds, place
from .surface import (
    Unsupported,
    check_required,
    finite_number,
    finite_vector,
    primitive_surface,
    texture_slot,
)

__all__ = ["gltf_parts"]

CHUNK_BIN = 0x004E4942
_COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32,
              5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


def _int(v, path: str, minimum: int = 0) -> int:
    if not isinstance(v, int) or isinstance(v, bool) or v < minimum:
        raise _Bad(f"{path}: must be a whole number >= {minimum}, got {one_line(repr(v), 40)}")
    return v


def _item(doc: dict, key: str, i, path: str) -> dict:
    items = doc.get(key) or []
    if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < len(items):
        raise _Bad(f"{path}: no {key}[{one_line(repr(i), 30)}]")
    return items[i]


class Buffers:
    """The document's buffers, read on first use: the GLB's BIN chunk, ``data:`` URIs,
    or files beside the model (``read_file(uri)``, which guards where and how much)."""

    def __init__(self, doc: dict, glb: bytes | None, read_file) -> None:
        self.doc, self.read_file = doc, read_file
        self._bin = _bin_chunk(glb) if glb is not None else None
        self._cache: dict[int, bytes] = {}
        self.images: dict = {}                 # texture index -> its decoded pixels (or None)

    def get(self, i: int) -> bytes:
        if i not in self._cache:
            buf = _item(self.doc, "buffers", i, f"buffers[{i}]")
            uri = buf.get("uri")
            if uri is None:
                if self._bin is None:
                    raise _Bad(f"buffers[{i}]: no uri and no GLB binary chunk")
                data = self._bin
            else:
                data = self.uri(uri, f"buffers[{i}].uri")
            if len(data) < buf.get("byteLength", 0):
                raise _Bad(f"buffers[{i}]: {len(data)} bytes, shorter than its byteLength "
                           f"({buf.get('byteLength')})")
            self._cache[i] = data
        return self._cache[i]

    def uri(self, uri, path: str) -> bytes:
        if not isinstance(uri, str):
            raise _Bad(f"{path}: must be a string")
        if uri.startswith("data:"):
            head, _, body = uri.partition(",")
            try:
                return base64.b64decode(body, validate=False) if head.endswith(";base64") \
                    else unquote(body).encode("latin-1")
            except (ValueError, UnicodeEncodeError):
                raise _Bad(f"{path}: a data URI that does not decode") from None
        return self.read_file(unquote(uri))

    def view(self, i: int, path: str) -> tuple[bytes, int, int, int | None]:
        """(buffer, start, length, byteStride) of bufferViews[i], its bounds checked."""
        v = _item(self.doc, "bufferViews", i, path)
        vp = f"bufferViews[{i}]"
        data = self.get(_int(v.get("buffer"), f"{vp}.buffer"))
        start = _int(v.get("byteOffset", 0), f"{vp}.byteOffset")
        length = _int(v.get("byteLength"), f"{vp}.byteLength", 1)
        if start + length > len(data):
            raise _Bad(f"{vp}: runs past the end of its buffer ({start} + {length} > {len(data)} bytes)")
        stride = v.get("byteStride")
        if stride is not None:
            stride = _int(stride, f"{vp}.byteStride", 4)
        return data, start, length, stride


def _bin_chunk(glb: bytes) -> bytes | None:
    at = 20 + len(glb_json_chunk(glb))
    if at + 8 > len(glb):
        return None
    length, kind = struct.unpack_from("<II", glb, at)
    if kind == CHUNK_JSON or kind != CHUNK_BIN:
        return None
    if at + 8 + length > len(glb):
        raise _Bad(f"truncated GLB: its binary chunk ({length} bytes) runs past the end")
    return glb[at + 8: at + 8 + length]


def _typed(buffers: Buffers, view: int, offset: int, count: int, width: int, dtype, path: str,
           attribute: bool) -> np.ndarray:
    """(count, width) of ``dtype`` from a buffer view, through its stride, copied."""
    data, start, length, stride = buffers.view(view, path)
    item = np.dtype(dtype).itemsize
    size = width * item
    step = stride if (stride and attribute) else size
    need = offset + step * (count - 1) + size if count else 0
    if need > length:
        raise _Bad(f"{path}: {count} elements from byte {offset} run past the end of bufferViews[{view}] "
                   f"({need} > {length} bytes)")
    if count == 0:
        return np.zeros((0, width), dtype)
    raw = np.frombuffer(data, np.uint8, count=need - offset, offset=start + offset)
    if step == size:                # tightly packed (numpy views unaligned bytes too; the copy aligns)
        return raw[: count * size].view(dtype).reshape(count, width).copy()
    rows = np.lib.stride_tricks.as_strided(raw, shape=(count, size), strides=(step, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(count, width)


def accessor(doc: dict, buffers: Buffers, i, path: str, attribute: bool = True) -> np.ndarray:
    """accessors[i] as (count, width): float64 for floats and normalized integers (the
    spec's conversion), int64 for indices; sparse substitution applied."""
    a = _item(doc, "accessors", i, path)
    ap = f"accessors[{i}]"
    ctype = a.get("componentType")
    if ctype not in _COMPONENT:
        raise _Bad(f"{ap}.componentType: {one_line(repr(ctype), 30)} is not a glTF component type")
    width = _WIDTH.get(a.get("type"))
    if width is None:
        raise _Bad(f"{ap}.type: {one_line(repr(a.get('type')), 30)} is not a glTF accessor type")
    count = _int(a.get("count"), f"{ap}.count", 1)
    dtype = _COMPONENT[ctype]
    if a.get("bufferView") is None:
        out = np.zeros((count, width), dtype)
    else:
        out = _typed(buffers, a["bufferView"], _int(a.get("byteOffset", 0), f"{ap}.byteOffset"), count, width,
                     dtype, ap, attribute)
    sparse = a.get("sparse")
    if isinstance(sparse, dict):
        n = _int(sparse.get("count"), f"{ap}.sparse.count", 1)
        ind, val = sparse.get("indices") or {}, sparse.get("values") or {}
        itype = _COMPONENT.get(ind.get("componentType"))
        if itype not in (np.uint8, np.uint16, np.uint32):
            raise _Bad(f"{ap}.sparse.indices.componentType: must be an unsigned integer type")
        idx = _typed(buffers, ind.get("bufferView"), _int(ind.get("byteOffset", 0), f"{ap}.sparse.indices"),
                     n, 1, itype, f"{ap}.sparse.indices", False).reshape(-1).astype(np.int64)
        vals = _typed(buffers, val.get("bufferView"), _int(val.get("byteOffset", 0), f"{ap}.sparse.values"),
                      n, width, dtype, f"{ap}.sparse.values", False)
        if len(idx) and (idx.min() < 0 or idx.max() >= count):
            raise _Bad(f"{ap}.sparse.indices: an index beyond count ({count})")
        out = out.copy()
        out[idx] = vals
    if dtype == np.float32:
        return out.astype(np.float64)
    if a.get("normalized"):
        info = np.iinfo(dtype)
        return np.maximum(out.astype(np.float64) / info.max, -1.0)
    return out.astype(np.int64)


def scene_nodes(doc: dict):
    """(node index, world matrix) of every node of the default scene, depth first in file
    order (io/gltf/instances.py computes them all at once)."""
    order, world = node_worlds(doc)
    yield from zip(order, world)


def _triangles(idx: np.ndarray, mode: int) -> np.ndarray | None:
    if mode == 4:
        return idx[: len(idx) // 3 * 3].reshape(-1, 3)
    if mode == 5 and len(idx) >= 3:      # strip: every other triangle reversed
        k = np.arange(len(idx) - 2)
        even = (k % 2) == 0
        return np.stack([idx[k], np.where(even, idx[k + 1], idx[k + 2]), np.where(even, idx[k + 2], idx[k + 1])], 1)
    if mode == 6 and len(idx) >= 3:      # fan
        k = np.arange(1, len(idx) - 1)
        return np.stack([np.full(len(k), idx[0]), idx[k], idx[k + 1]], 1)
    return None


def _image(doc: dict, buffers: Buffers, tex_index, path: str):
    """The RGBA uint8 pixels (sRGB bytes) of textures[i]'s image, or None if unreadable."""
    from PIL import Image

    tex = _item(doc, "textures", tex_index, path)
    src = tex.get("source")
    if src is None:
        return None
    img = _item(doc, "images", src, f"textures[{tex_index}].source")
    if img.get("bufferView") is not None:
        data, start, length, _ = buffers.view(img["bufferView"], f"images[{src}].bufferView")
        raw = data[start: start + length]
    elif img.get("uri") is not None:
        raw = buffers.uri(img["uri"], f"images[{src}].uri")
    else:
        return None
    try:
        with Image.open(io.BytesIO(raw)) as im:
            arr = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    except Exception:  # noqa: BLE001 - an image Pillow cannot read: the factor alone
        return None
    return arr if arr.ndim == 3 and arr.shape[0] and arr.shape[1] else None


def _unit_number(v, default: float) -> float:
    return min(max(finite_number(v, default), 0.0), 1.0)


def phong_from_pbr(base, metallic: float, roughness: float) -> tuple[tuple, tuple, float]:
    """(kd, ks, shininess) of glTF's metallic-roughness (docs/lighting-model.md): the
    spec's diffuse colour base * (1 - metallic) and F0 = mix(0.04, base, metallic) as ks;
    the exponent from roughness through GGX alpha = roughness^2: Blinn-Phong's
    2 / alpha^2 - 2 (Karis 2013), a quarter of it for Phong's R.V (Giesen 2009), within
    [1, MAX_SHININESS]."""
    kd = tuple(float(c) * (1.0 - metallic) for c in base)
    ks = tuple(0.04 * (1.0 - metallic) + float(c) * metallic for c in base)
    alpha = max(roughness * roughness, 1e-4)
    return kd, ks, min(max((2.0 / (alpha * alpha) - 2.0) / 4.0, 1.0), MAX_SHININESS)


MAX_SHININESS = 10_000.0


def _material(doc: dict, buffers: Buffers, prim: dict, path: str, attr, unsupported):
    """(kd factor or None, base colour Slot or None, (ks, shininess) or None, Surface) of a
    primitive: no material, Nones (the preset's material) and a Surface of its sides and
    COLOR_0 alone."""
    def image(index, where):                   # each texture decoded once, however many primitives use it
        key = index if isinstance(index, int) else repr(index)
        if key not in buffers.images:
            buffers.images[key] = _image(doc, buffers, index, where)
        return buffers.images[key]

    mat = None if prim.get("material") is None else _item(doc, "materials", prim["material"], f"{path}.material")
    surf = primitive_surface(doc, mat, prim.get("material"), attr, image, path, unsupported)
    if mat is None:
        return None, None, None, surf
    pbr = mat.get("pbrMetallicRoughness") or {}
    raw = finite_vector(pbr.get("baseColorFactor"), 4, (1.0, 1.0, 1.0, 1.0))
    base = tuple(min(max(v, 0.0), 1.0) for v in raw[:3])
    metallic = _unit_number(pbr.get("metallicFactor", 1.0), 1.0)
    roughness = _unit_number(pbr.get("roughnessFactor", 1.0), 1.0)
    factor, ks, shininess = phong_from_pbr(base, metallic, roughness)
    surf.base, surf.metallic, surf.roughness = base, metallic, roughness
    slot = texture_slot(doc, pbr.get("baseColorTexture"), attr, image, f"{path}.material.baseColorTexture",
                        unsupported, prim.get("material"))
    return factor, slot, (ks, shininess), surf


class _Attributes:
    """A primitive's attributes by name, float64 (n, width), None where absent or not one
    per position (as a texture without coordinates: not drawn)."""

    def __init__(self, doc, buffers, attrs: dict, path: str, n: int) -> None:
        self.doc, self.buffers, self.attrs, self.path, self.n = doc, buffers, attrs, path, n
        self._seen: dict[str, np.ndarray | None] = {}

    def __call__(self, name: str):
        if name not in self._seen:
            a = None
            if name in self.attrs:
                a = accessor(self.doc, self.buffers, self.attrs[name], f"{self.path}.attributes.{name}")
                a = a.astype(np.float64) if len(a) == self.n else None    # not one per vertex: unread
            self._seen[name] = a
        return self._seen[name]


def gltf_parts(doc: dict, glb: bytes | None, read_file, notes: list[str],
               max_triangles: int | None = None) -> list[tuple]:
    """Every primitive drawn, as (positions, normals, triangles, (factor, image, uv, spec),
    surface.Surface), world space, float64: each mesh's primitive read once and placed at
    all of its instances at once (io/gltf/instances.py); ``doc`` was checked by
    gltf/check.check_document. More than ``max_triangles`` at their instances is refused
    before they are placed (a million instances of a box: no 12M triangles built first)."""
    check_required(doc)
    buffers = Buffers(doc, glb, read_file)
    parts, counts = [], {"bad": 0, "skipped": 0, "singular": 0, "triangles": 0, "limit": max_triangles}
    unsupported = Unsupported()
    try:
        for mesh, worlds, node in mesh_instances(doc, lambda i, path: accessor(doc, buffers, i, path)):
            m = _item(doc, "meshes", mesh, f"nodes[{node}].mesh")
            prims = m.get("primitives") or []
            for k, prim in enumerate(prims if isinstance(prims, list) else []):
                part = _primitive(doc, buffers, prim, f"meshes[{mesh}].primitives[{k}]", worlds, unsupported, counts)
                if part is not None:
                    parts.append(part)
    except _Bad:
        raise
    except (KeyError, TypeError, IndexError, AttributeError) as e:
        raise _Bad(f"not a glTF this reader understands ({one_line(type(e).__name__ + ': ' + str(e), 120)})") \
            from None
    if counts["bad"]:
        notes.append(bad_normals_note(counts["bad"]))
    if counts["skipped"]:
        notes.append(f"{counts['skipped']} primitives of points or lines are not drawn")
    singular = counts["singular"]
    if singular:
        notes.append(f"{singular} node{'s' if singular != 1 else ''} with a singular transform (a scale of 0) "
                     f"{'are' if singular != 1 else 'is'} not drawn")
    notes.extend(unsupported.notes(doc))
    return parts


def _primitive(doc, buffers, prim, path: str, worlds: np.ndarray, unsupported, counts: dict):
    """One primitive read in its mesh's space and placed at ``worlds`` (K, 4, 4): a part, or
    None (no POSITION, points or lines, no triangles, every instance singular)."""
    attrs = prim.get("attributes") or {}
    if not isinstance(prim, dict) or "POSITION" not in attrs:
        return None
    pos = accessor(doc, buffers, attrs["POSITION"], f"{path}.attributes.POSITION")
    if pos.shape[1] != 3:
        raise _Bad(f"{path}.attributes.POSITION: must be VEC3")
    if prim.get("indices") is not None:
        acc = _item(doc, "accessors", prim["indices"], f"{path}.indices")
        if acc.get("type") != "SCALAR" or acc.get("componentType") not in (5121, 5123, 5125):
            raise _Bad(f"{path}.indices: accessors[{prim['indices']}] must be a SCALAR of unsigned bytes, "
                       f"shorts or ints (it is {one_line(str(acc.get('type')), 20)} of componentType "
                       f"{one_line(str(acc.get('componentType')), 20)})")
        if acc.get("normalized", False) is not False:
            raise _Bad(f"{path}.indices: accessors[{prim['indices']}].normalized: indices are never normalized")
        idx = accessor(doc, buffers, prim["indices"], f"{path}.indices", attribute=False).reshape(-1)
        if len(idx) and (idx.min() < 0 or idx.max() >= len(pos)):
            raise _Bad(f"{path}.indices: vertex index {int(idx.max())} out of range ({len(pos)} vertices)")
    else:
        idx = np.arange(len(pos))
    tri = _triangles(idx, prim.get("mode", 4))
    if tri is None:
        counts["skipped"] += 1
        return None
    if len(tri) == 0:
        return None
    counts["triangles"] += len(tri) * len(worlds)
    if counts["limit"] is not None and counts["triangles"] > counts["limit"]:
        raise _Bad(f"too many triangles ({counts['triangles']:,}+ at their instances; "
                   f"the limit is {counts['limit']:,})")
    nrm = None
    if "NORMAL" in attrs:
        nrm = accessor(doc, buffers, attrs["NORMAL"], f"{path}.attributes.NORMAL")
        if nrm.shape != pos.shape:
            raise _Bad(f"{path}.attributes.NORMAL: must be VEC3, one per position")
    attr = _Attributes(doc, buffers, attrs, path, len(pos))
    factor, slot, spec, surf = _material(doc, buffers, prim, path, attr, unsupported)
    extra = [] if slot is None else [slot.uv]
    named = surf.per_vertex()
    extra += [a for _, a in named]
    pos, nrm, tri, extra, bad = split_bad_normals(pos, nrm, tri, extra)
    uv = extra.pop(0) if slot is not None else None
    surf.set_per_vertex([(name, a) for (name, _), a in zip(named, extra)])
    if surf.normal is not None and surf.tangents is None:
        surf.tangents = tangents_from_uv(pos, nrm, tri, surf.normal.uv)
    pos, nrm, tri, surf.tangents, keep = place(pos, nrm, tri, surf.tangents, worlds)
    counts["singular"] += int((~keep).sum())
    copies = int(keep.sum())
    if copies == 0:
        return None
    counts["bad"] += bad * copies
    if copies > 1:                                 # the per-vertex arrays, once per instance
        uv = None if uv is None else np.tile(uv, (copies, 1))
        surf.set_per_vertex([(name, np.tile(a, (copies,) + (1,) * (a.ndim - 1)))
                             for name, a in surf.per_vertex() if name != "tangents"])
    if slot is not None and surf.alpha_mode != "OPAQUE":   # its alpha cuts out or blends
        surf.alpha_tex = type(slot)(slot.image, uv, slot.sampler)
    return pos, nrm, tri, (factor, None if slot is None else slot.image, uv, spec), surf
