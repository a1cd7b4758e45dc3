"""Meshes of the user's own model (glTF/GLB or OBJ, through trimesh), with each mesh's
own base colour (glTF ``pbrMetallicRoughness.baseColorFactor`` and ``baseColorTexture``,
OBJ/MTL ``Kd`` and ``map_Kd``), which the renderer uses as kd where the preset's
``material.model_colors`` says so. Numpy only: the renderer makes the GPU buffers."""

from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..scene.presets import one_line
from .gltf_check import GltfStructureError, check_document, read_document
from .reads import TooLarge, read_limited, read_or_fail

MODEL_SUFFIXES = (".glb", ".gltf", ".obj")


class ModelError(ValueError):
    """A model file that cannot be loaded; the message names the file."""


TEXEL_SHIFT = 12
TEXEL_WIDTH = 1 << TEXEL_SHIFT    # row length of the texel texture (every texture, one after another)
MAX_TEXELS = 64 * 2**20           # texels of all textures together (256 MiB as RGBA8)


@dataclass
class Mesh:
    """The model's triangles, meshes concatenated. Colours (``colors``, ``uvs``, ``tex``,
    ``texels``) are None when no mesh has a material; then every mesh takes the preset's
    diffuse."""

    positions: np.ndarray   # (N, 3) float32, model units
    normals: np.ndarray     # (N, 3) float32, unit
    indices: np.ndarray     # (M,) uint32, triangles
    colors: np.ndarray | None = None   # (N, 3) float32: the vertex's mesh's base colour factor, linear RGB
    uvs: np.ndarray | None = None      # (N, 2) float32: texture coordinates, v up (OpenGL's convention)
    tex: np.ndarray | None = None      # (N, 4) int32, the same for a mesh's vertices: first texel, width,
                                       # height of its texture (width 0: none), 1 if the mesh has its
                                       # own colour (0: the preset's diffuse)
    texels: np.ndarray | None = None   # (T, 4) uint8 sRGB RGBA: every texture row-major, top row first
    kd_lo: np.ndarray | None = None    # (3,) smallest kd per channel of the meshes with their own colour
    kd_hi: np.ndarray | None = None    # (3,) largest (factor times the texture's brightest texel)
    fallback: bool = True              # some mesh has no material (takes the preset's diffuse)

    def kd_bounds(self, diffuse) -> tuple[np.ndarray, np.ndarray]:
        """(smallest, largest) kd per channel over the model, linear RGB, where every mesh
        with a material takes its own colour and the others ``diffuse``."""
        d = np.asarray(diffuse, dtype=np.float64)
        if self.kd_lo is None:
            return d, d
        if not self.fallback:
            return self.kd_lo.copy(), self.kd_hi.copy()
        return np.minimum(self.kd_lo, d), np.maximum(self.kd_hi, d)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.positions.min(axis=0).astype(np.float64), self.positions.max(axis=0).astype(np.float64)


MAX_BYTES = 256 * 2**20          # the largest model file (and glTF buffers, in all) read
MAX_TRIANGLES = 10_000_000        # ~0.5 GB of vertex data on the GPU at most
LARGEST = 1e15                    # coordinates, as the preset's numbers (float32 on the GPU)


def load_mesh(path: str | Path) -> Mesh:
    """All triangles of the file in one mesh (scene-graph transforms applied). Every
    failure is a :class:`ModelError` naming the file: a folder, an empty, truncated or
    oversized file (limit :data:`MAX_BYTES`, :data:`MAX_TRIANGLES`), a glTF whose nodes
    form a cycle, vertices that are not finite or beyond 1e15, indices out of range."""
    p = Path(path)
    if p.suffix.lower() not in MODEL_SUFFIXES:
        raise ModelError(f"{p}: not a model file (use {', '.join(MODEL_SUFFIXES)})")
    data = read_or_fail(p, MAX_BYTES, "model", ModelError, "model file")
    if p.suffix.lower() in (".glb", ".gltf"):
        try:
            check_document(read_document(data, p.suffix.lower() == ".glb"), MAX_BYTES)
        except GltfStructureError as e:
            raise ModelError(f"{p}: {e}") from None
    elif not data.strip():
        raise ModelError(f"{p}: the file is empty")
    elif b"\x00" in data:
        raise ModelError(f"{p}: not an OBJ file: it contains NUL bytes (not text)")
    factors: list = []
    if p.suffix.lower() in (".glb", ".gltf"):
        data, factors = _tag_materials(data, p.suffix.lower() == ".glb")
    try:
        import logging

        import trimesh

        logging.getLogger("trimesh").setLevel(logging.ERROR)   # its fallbacks are not errors
        with np.errstate(all="ignore"):
            scene = trimesh.load(io.BytesIO(data), file_type=p.suffix.lower()[1:], force="scene",
                                 process=False, resolver=_resolver(p))
            geoms = [g for g in scene.dump() if hasattr(g, "faces") and hasattr(g, "vertices")]
    except MemoryError:
        raise ModelError(f"{p}: cannot load the model: out of memory") from None
    except Exception as e:  # noqa: BLE001 - trimesh raises many kinds for bad files
        raise ModelError(f"{p}: cannot load the model: {one_line(str(e) or type(e).__name__)}") from None
    total = 0
    for mesh in geoms:
        faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))))
        verts = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))))
        total += len(faces)
        if total > MAX_TRIANGLES:
            raise ModelError(f"{p}: too many triangles ({total:,}+; the limit is {MAX_TRIANGLES:,})")
        if len(faces) == 0:
            continue
        if len(verts) == 0 or faces.ndim != 2 or faces.shape[1] != 3 \
                or not np.issubdtype(faces.dtype, np.integer) or faces.min() < 0 or faces.max() >= len(verts):
            raise ModelError(f"{p}: the model has triangles whose vertex indices are out of range")
        if verts.ndim != 2 or verts.shape[1] != 3 or not np.all(np.isfinite(verts)):
            raise ModelError(f"{p}: the model has vertices that are not finite numbers")
        if np.abs(verts).max() > LARGEST:
            raise ModelError(f"{p}: the model has coordinates beyond {LARGEST:g} "
                             "(the GPU computes in float32)")
    geoms = [g for g in geoms if len(g.faces)]
    if total == 0 or not geoms:
        raise ModelError(f"{p}: the model has no triangles")
    parts = []
    try:
        with np.errstate(all="ignore"):
            for mesh in geoms:
                mesh.process()                          # merge vertices within the mesh: smooth normals
                faces = np.asarray(mesh.faces, dtype=np.int64)
                if len(faces) == 0:
                    continue
                verts = np.asarray(mesh.vertices, dtype=np.float64)
                normals = np.asarray(mesh.vertex_normals, dtype=np.float64)
                parts.append((verts, normals, faces, _base_color(mesh, factors)))
    except Exception as e:  # noqa: BLE001
        raise ModelError(f"{p}: cannot load the model: {one_line(str(e) or type(e).__name__)}") from None
    if not parts:
        raise ModelError(f"{p}: the model has no triangles")
    return _assemble(p, parts)


def _tag_materials(data: bytes, binary: bool) -> tuple[bytes, list]:
    """The glTF with each material named by its index (trimesh keeps base colour factors
    only as 8 bits; the exact floats are read here) and the factors, linear RGB (None:
    none given, glTF's default 1). The structure was checked (:func:`check_document`)."""
    import json
    import struct

    from .gltf_check import glb_json_chunk

    doc = read_document(data, binary)
    mats = doc.get("materials")
    if not isinstance(mats, list) or not mats:
        return data, []
    factors = []
    for i, m in enumerate(mats):
        f = None
        if isinstance(m, dict):
            pbr = m.get("pbrMetallicRoughness")
            raw = pbr.get("baseColorFactor") if isinstance(pbr, dict) else None
            if isinstance(raw, list) and len(raw) == 4 and all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                    for v in raw):
                f = tuple(min(max(float(v), 0.0), 1.0) for v in raw[:3])
            m["name"] = f"lighteditor-material-{i}"
        factors.append(f)
    text = json.dumps(doc).encode("utf-8")
    if not binary:
        return text, factors
    old = glb_json_chunk(data)
    rest = data[20 + len(old):]
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body, factors


def _image_rgba(img) -> np.ndarray | None:
    """A PIL image as (H, W, 4) uint8 (its bytes as stored: sRGB), or None."""
    if img is None:
        return None
    try:
        arr = np.asarray(img.convert("RGBA"), dtype=np.uint8)
    except Exception:  # noqa: BLE001 - an image PIL cannot convert: no texture
        return None
    return arr if arr.ndim == 3 and arr.shape[0] > 0 and arr.shape[1] > 0 else None


def _base_color(mesh, factors: list):
    """(factor or None, texture or None, uv or None) of one trimesh geometry: glTF
    baseColorFactor (exact, from ``factors``) and baseColorTexture, OBJ Kd and map_Kd.
    (None, None, None): no material (the preset's diffuse)."""
    from trimesh.visual.texture import TextureVisuals

    visual = getattr(mesh, "visual", None)
    mat = getattr(visual, "material", None) if isinstance(visual, TextureVisuals) else None
    if mat is None:                                           # no material (or glTF COLOR_0 only)
        return None, None, None
    uv = getattr(visual, "uv", None)
    name = getattr(mat, "name", None) or ""
    if hasattr(mat, "baseColorFactor"):                       # glTF (PBRMaterial)
        factor = None
        if name.startswith("lighteditor-material-"):
            try:
                factor = factors[int(name.rsplit("-", 1)[1])]
            except (ValueError, IndexError):
                factor = None
        elif mat.baseColorFactor is not None:
            factor = tuple(float(v) / 255.0 for v in np.asarray(mat.baseColorFactor)[:3])
        image = _image_rgba(getattr(mat, "baseColorTexture", None))
        if factor is None and image is None and not name.startswith("lighteditor-material-"):
            return None, None, None
        factor = factor if factor is not None else (1.0, 1.0, 1.0)
    else:                                                     # OBJ (SimpleMaterial)
        kd = (getattr(mat, "kwargs", None) or {}).get("kd")
        image = _image_rgba(getattr(mat, "image", None))
        try:
            values = np.asarray(kd, dtype=np.float64).reshape(-1)[:3]
            factor = tuple(min(max(float(v), 0.0), 1.0) for v in values)
            if len(factor) != 3 or not all(math.isfinite(v) for v in factor):
                factor = None
        except (TypeError, ValueError):
            factor = None
        if factor is None and image is None:
            return None, None, None
        factor = factor if factor is not None else (1.0, 1.0, 1.0)
    if image is not None:
        uv = None if uv is None else np.asarray(uv, dtype=np.float64)
        if uv is None or uv.shape != (len(mesh.vertices), 2) or not np.all(np.isfinite(uv)):
            image = None                                      # a texture without coordinates: the factor
    return factor, image, uv if image is not None else None


def srgb_decode(c: np.ndarray) -> np.ndarray:
    """sRGB-encoded values in [0, 1] to linear (float64); GLSL twin in shaders/include/model_kd.glsl."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4))


def _assemble(p: Path, parts) -> Mesh:
    """Concatenate the meshes; colours per vertex, textures one after another."""
    verts = np.concatenate([x[0] for x in parts])
    normals = np.concatenate([x[1] for x in parts])
    base, faces = 0, []
    for v, _, f, _ in parts:
        faces.append(f + base)
        base += len(v)
    faces = np.concatenate(faces)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    ok = np.isfinite(length) & (length > 0)
    normals = np.where(ok, normals / np.where(ok, length, 1.0), [0.0, 1.0, 0.0])
    out = Mesh(verts.astype(np.float32), normals.astype(np.float32), faces.reshape(-1).astype(np.uint32))
    if all(x[3][0] is None for x in parts):
        return out
    n = len(verts)
    colors = np.ones((n, 3), np.float32)
    uvs = np.zeros((n, 2), np.float32)
    tex = np.zeros((n, 4), np.int32)
    texels, seen, offset = [], {}, 0
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    fallback = False
    start = 0
    for v, _, _, (factor, image, uv) in parts:
        sl = slice(start, start + len(v))
        start += len(v)
        if factor is None:
            fallback = True
            continue
        f = np.asarray(factor, dtype=np.float64)
        colors[sl] = f
        tex[sl, 3] = 1
        k_lo = k_hi = f
        if image is not None:
            key = (image.shape, hash(image.tobytes()))
            if key not in seen:
                if offset + image.shape[0] * image.shape[1] > MAX_TEXELS:
                    raise ModelError(f"{p}: the model's textures are too large "
                                     f"(more than {MAX_TEXELS:,} texels together)")
                dec = srgb_decode(image[..., :3].reshape(-1, 3) / 255.0)
                seen[key] = (offset, dec.min(axis=0), dec.max(axis=0))
                texels.append(image.reshape(-1, 4))
                offset += image.shape[0] * image.shape[1]
            first, t_lo, t_hi = seen[key]
            tex[sl, 0], tex[sl, 1], tex[sl, 2] = first, image.shape[1], image.shape[0]
            uvs[sl] = uv
            k_lo, k_hi = f * t_lo, f * t_hi
        lo, hi = np.minimum(lo, k_lo), np.maximum(hi, k_hi)
    out.colors, out.uvs, out.tex = colors, uvs, tex
    out.texels = np.concatenate(texels) if texels else None
    out.kd_lo, out.kd_hi, out.fallback = lo, hi, fallback
    return out


def _resolver(p: Path):
    """Files a model refers to (glTF buffers, OBJ materials): inside its folder, regular
    files within the size limit only (never a pipe, a device or /dev/zero)."""
    from trimesh.resolvers import FilePathResolver

    class Guarded(FilePathResolver):
        def get(self, name: str):
            path = None
            for candidate in (name.strip(), name.strip().lstrip("/"), Path(name).name):
                try:
                    path = Path(self.absolute(candidate))
                except ValueError:
                    continue
                if os.path.lexists(path):
                    break
            if path is None:
                raise ValueError(f"it refers to {one_line(name)!r}, outside the model's folder")
            try:
                return read_limited(path, MAX_BYTES, "model's file")
            except TooLarge as e:
                raise ValueError(str(e)) from None
            except OSError as e:
                raise FileNotFoundError(f"{name}: {e.strerror or e}") from None

    return Guarded(str(p.resolve().parent))
