"""The user's own model (glTF/GLB, OBJ or a USD stage) as one mesh, as its file describes it: the
readers in gltf/mesh.py and obj/mesh.py take the file's vertices and normals as written
(flat where it has none), and each mesh's own base colour (glTF ``baseColorFactor`` and
``baseColorTexture``, OBJ/MTL ``Kd`` and ``map_Kd``), which the renderer uses as kd where
the preset's ``material.model_colors`` says so. Numpy only: the renderer makes the GPU
buffers."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..scene.presets import one_line
from .gltf.check import GltfStructureError, check_document, read_document
from .gltf.mesh import gltf_parts
from .mesh_common import FormatError
from .obj.mesh import obj_parts
from .reads import TooLarge, read_limited, read_or_fail
from .surface_table import Atlas, pack_surfaces, twin_faces
from .texels import srgb_decode
from .usd.mesh import read_parts
from .usd.stage import USD_SUFFIXES, UsdError

MODEL_SUFFIXES = (".glb", ".gltf", ".obj", *USD_SUFFIXES)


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

    positions: np.ndarray   # (N, 3) float32, model units, relative to ``origin``
    normals: np.ndarray     # (N, 3) float32, unit
    indices: np.ndarray     # (M,) uint32, triangles
    colors: np.ndarray | None = None   # (N, 3) float32: the vertex's mesh's base colour factor, linear RGB
    uvs: np.ndarray | None = None      # (N, 2) float32: texture coordinates, v up (OpenGL's convention)
    tex: np.ndarray | None = None      # (N, 4) int32, the same for a mesh's vertices: first texel, width,
                                       # height of its texture (width 0: none), w: bit 0 the mesh has its
                                       # own colour (else the preset's diffuse), bit 1 the colour tints
                                       # the preset's diffuse (COLOR_0 alone), bits 2-6 the sampler
    texels: np.ndarray | None = None   # (T, 4) uint8 sRGB RGBA: every texture row-major, top row first
    kd_lo: np.ndarray | None = None    # (3,) smallest kd per channel of the meshes with their own colour
    kd_hi: np.ndarray | None = None    # (3,) largest (factor times the texture's brightest texel)
    fallback: bool = True              # some mesh has no material (takes the preset's diffuse)
    spec: np.ndarray | None = None     # (N, 4) float32: the mesh's own ks (rgb) and exponent (w),
                                       # -1 where it has none (the preset's specular, shininess)
    ks_hi: np.ndarray | None = None    # (3,) largest own ks per channel (None: no mesh has its own)
    ks_fallback: bool = True           # some mesh takes the preset's specular
    notes: list = field(default_factory=list)   # what the reader noted (normals replaced, parts skipped)
    single: int = 0                    # the first ``single`` triangles are single-sided (not drawn from
                                       # behind); the rest are drawn from both sides, the normal reversed
    opaque: int = 0                    # faces before the blended ones (alphaMode BLEND: the last faces)
    blended: list = field(default_factory=list)   # per blended mesh: (first face, faces, of them
                                       # single-sided (first), centre (3,)): drawn after the opaque
                                       # faces, back to front
    surface: object = None             # io/surface_table.SurfaceTable: normal maps, emission, the rest of
                                       # metallic-roughness, occlusion (None: none of them)
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))   # (3,) float64: where ``positions``
                                       # are relative to (the box's centre for a model far from
                                       # the file's origin, e.g. survey coordinates; else 0)
    tint: tuple | None = None          # (lo, hi) of COLOR_0 on meshes without a material (tex.w bit 1:
                                       # it multiplies the preset's diffuse)

    def kd_bounds(self, diffuse) -> tuple[np.ndarray, np.ndarray]:
        """(smallest, largest) kd per channel over the model, linear RGB, where every mesh
        with a material takes its own colour and the others ``diffuse``."""
        d = np.asarray(diffuse, dtype=np.float64)
        f_lo, f_hi = (d, d) if self.tint is None else (d * self.tint[0], d * np.maximum(self.tint[1], 1.0))
        if self.kd_lo is None:
            return f_lo, f_hi
        if not self.fallback:
            return self.kd_lo.copy(), self.kd_hi.copy()
        return np.minimum(self.kd_lo, f_lo), np.maximum(self.kd_hi, f_hi)

    def ks_bound(self, specular) -> np.ndarray:
        """The largest ks per channel over the model, linear RGB, where meshes with their
        own specular take it and the others ``specular``."""
        s = np.asarray(specular, dtype=np.float64)
        if self.ks_hi is None:
            return s
        return np.maximum(self.ks_hi, s) if self.ks_fallback else self.ks_hi.astype(np.float64)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) of the vertices, world space, float64."""
        return (self.positions.min(axis=0).astype(np.float64) + self.origin,
                self.positions.max(axis=0).astype(np.float64) + self.origin)

    def world_positions(self) -> np.ndarray:
        """(N, 3) float64 world positions: the float32 ones the GPU draws, plus ``origin``."""
        return self.positions.astype(np.float64) + self.origin


MAX_BYTES = 256 * 2**20          # the largest model file (and glTF buffers, in all) read
MAX_TRIANGLES = 10_000_000        # ~0.5 GB of vertex data on the GPU at most
LARGEST = 1e15                    # coordinates, as the preset's numbers (float32 on the GPU)


def load_mesh(path: str | Path) -> Mesh:
    """All triangles of the file in one mesh, as the file describes them (io/gltf/mesh.py,
    io/obj/mesh.py: scene-graph transforms applied, vertices and normals as written, flat
    where none). Read once per file version: a second call for the same file, unchanged
    (same size and modification time), returns the same Mesh (do not modify it). Every
    failure is a :class:`ModelError` naming the file: a folder, an empty, truncated or
    oversized file (limit :data:`MAX_BYTES`, :data:`MAX_TRIANGLES`), a glTF whose nodes
    form a cycle, vertices that are not finite or beyond 1e15, indices out of range."""
    p = Path(path)
    if p.suffix.lower() not in MODEL_SUFFIXES:
        raise ModelError(f"{p}: not a model file (use {', '.join(MODEL_SUFFIXES)})")
    key = _key(p)
    if key is not None and key in _CACHE:
        return _CACHE[key]
    mesh = _load(p)
    remember(p, mesh, key)
    return mesh


def _key(p: Path):
    try:
        st = p.stat()
        return str(p.resolve()), st.st_mtime_ns, st.st_size, st.st_ino
    except OSError:
        return None


def remember(path: str | Path, mesh: Mesh, key=None) -> None:
    """``mesh`` as what :func:`load_mesh` returns for ``path`` while the file is unchanged (a
    stage's mesh read by the worker that read its scene: io/usd/scene.py)."""
    key = key if key is not None else _key(Path(path))
    if key is not None:
        _CACHE.clear()                          # one model at a time: a million triangles is ~100 MB
        _CACHE[key] = mesh


_CACHE: dict[tuple, Mesh] = {}


def _load(p: Path) -> Mesh:
    suffix = p.suffix.lower()
    notes: list[str] = []
    if suffix in USD_SUFFIXES:                   # Pixar's bindings read the stage (and what it composes)
        try:
            with np.errstate(all="ignore"):
                parts, notes = read_parts(str(p), MAX_TRIANGLES)     # (in a worker: io/usd/worker.py)
        except UsdError as e:
            raise ModelError(str(e)) from None
        except FormatError as e:
            raise ModelError(f"{p}: cannot load the model: {one_line(str(e))}") from None
        return _checked(p, parts, notes)
    data = read_or_fail(p, MAX_BYTES, "model", ModelError, "model file")
    try:
        if suffix in (".glb", ".gltf"):
            try:
                doc = read_document(data, suffix == ".glb")
                check_document(doc, MAX_BYTES)
            except GltfStructureError as e:
                raise ModelError(f"{p}: {e}") from None
            with np.errstate(all="ignore"):
                parts = gltf_parts(doc, data if suffix == ".glb" else None, _reader(p), notes, MAX_TRIANGLES)
        else:
            if data.isspace() or not data:               # (without copying a big file as strip would)
                raise ModelError(f"{p}: the file is empty")
            if b"\x00" in data:
                raise ModelError(f"{p}: not an OBJ file: it contains NUL bytes (not text)")
            with np.errstate(all="ignore"):
                parts = obj_parts(data, _reader(p), notes)
    except FormatError as e:
        raise ModelError(f"{p}: cannot load the model: {one_line(str(e))}") from None
    except MemoryError:
        raise ModelError(f"{p}: cannot load the model: out of memory") from None
    return _checked(p, parts, notes)


def _checked(p: Path, parts: list, notes: list[str]) -> Mesh:
    """The parts, within the limits, as one mesh."""
    total = 0
    for x in parts:
        verts, faces = x[0], x[2]
        total += len(faces)
        if total > MAX_TRIANGLES:
            raise ModelError(f"{p}: too many triangles ({total:,}+; the limit is {MAX_TRIANGLES:,})")
        if not np.all(np.isfinite(verts)):
            raise ModelError(f"{p}: the model has vertices that are not finite numbers")
        if len(verts) and np.abs(verts).max() > LARGEST:
            raise ModelError(f"{p}: the model has coordinates beyond {LARGEST:g} "
                             "(the GPU computes in float32)")
    parts = [x for x in parts if len(x[2])]
    if not parts:
        raise ModelError(f"{p}: the model has no triangles")
    mesh = _assemble(p, parts)
    mesh.notes = notes
    return mesh


def _reader(p: Path):
    """Files a model refers to (glTF buffers and images, OBJ materials and textures):
    inside its folder, regular files within the size limit only (never a pipe, a device
    or /dev/zero). Raises FormatError saying which."""
    folder = p.resolve().parent

    def read(name: str) -> bytes:
        name = name.strip()
        inside = []
        for candidate in (name, name.lstrip("/"), Path(name).name):
            if not candidate:
                continue
            path = (folder / candidate).resolve()
            if path == folder or folder not in path.parents:
                continue
            inside.append(path)
            if os.path.lexists(path):
                break
        if not inside:
            raise FormatError(f"it refers to {one_line(name)!r}, outside the model's folder")
        try:
            return read_limited(inside[-1], MAX_BYTES, "model's file")
        except TooLarge as e:
            raise FormatError(str(e)) from None
        except OSError as e:
            raise FormatError(f"{name}: {e.strerror or e}") from None

    return read


FAR = 1000.0        # a model further than this many times its size from the file's origin is re-centred


def local_origin(verts: np.ndarray) -> np.ndarray:
    """Where a model's float32 positions are relative to: its box's centre (float64) when
    the model lies further from the file's origin than FAR times its size (float32 would
    quantise its vertices there: 0.5 at 6.4e6, as Cesium's relative-to-centre rendering
    avoids), else the origin itself (the file's float32 values exactly)."""
    if not len(verts):
        return np.zeros(3)
    lo, hi = verts.min(axis=0), verts.max(axis=0)
    size = float(np.max(hi - lo))
    far = float(np.max(np.abs(np.concatenate([lo, hi]))))
    return 0.5 * (lo + hi) if far > FAR * max(size, 1e-30) else np.zeros(3)


def _assemble(p: Path, parts) -> Mesh:
    """Concatenate the meshes; colours per vertex, textures one after another (one atlas),
    single-sided faces first (``Mesh.single``), the surfaces' table (io/surface_table.py)."""
    parts = [x if len(x) > 4 else (*x, None) for x in parts]
    verts = np.concatenate([x[0] for x in parts])
    normals = np.concatenate([x[1] for x in parts])
    base, faces, two, layer = 0, [], [], []
    for k, (v, _, f, _, surf) in enumerate(parts):
        faces.append(f + base)
        two.append(np.full(len(f), surf is None or surf.double_sided))
        layer.append(np.full(len(f), k + 1 if surf is not None and surf.alpha_mode == "BLEND" else 0))
        base += len(v)
    faces = np.concatenate(faces)
    two = np.concatenate(two)
    layer = np.concatenate(layer)
    two &= ~twin_faces(verts, faces, two)       # a sheet modelled once per side: each side its own face
    # single-sided opaque faces first, then double-sided ones, then each blended mesh's
    order = np.lexsort((two, layer))
    faces, two, layer = faces[order], two[order], layer[order]
    opaque = layer == 0
    single = int((opaque & ~two).sum())
    blended = []
    for k in np.unique(layer[~opaque]):
        idx = np.flatnonzero(layer == k)
        tri = faces[idx]
        blended.append((int(idx[0]), len(idx), int((~two[idx]).sum()), verts[tri.reshape(-1)].mean(axis=0)))
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    ok = np.isfinite(length) & (length > 0)
    normals = np.where(ok, normals / np.where(ok, length, 1.0), [0.0, 1.0, 0.0])
    origin = local_origin(verts)
    out = Mesh((verts - origin).astype(np.float32), normals.astype(np.float32), faces.reshape(-1).astype(np.uint32),
               origin=origin)
    out.single, out.opaque, out.blended = single, int(opaque.sum()), blended
    if all(x[3][0] is None and x[3][3] is None and (x[4] is None or x[4].colors is None) for x in parts):
        return out
    n = len(verts)
    colors = np.ones((n, 3), np.float32)
    uvs = np.zeros((n, 2), np.float32)
    tex = np.zeros((n, 4), np.int32)
    atlas = Atlas(MAX_TEXELS, lambda: ModelError(f"{p}: the model's textures are too large "
                                                 f"(more than {MAX_TEXELS:,} texels together)"))
    bounds: dict[int, tuple] = {}
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    tint_lo, tint_hi = np.full(3, np.inf), np.full(3, -np.inf)
    fallback = False
    start = 0
    spec = np.full((n, 4), -1.0, np.float32)
    ks_hi, ks_fallback = np.full(3, -np.inf), False
    for v, _, _, (factor, image, uv, own_spec), surf in parts:
        sl = slice(start, start + len(v))
        start += len(v)
        vc = None if surf is None else surf.colors
        c_lo, c_hi = (np.ones(3), np.ones(3)) if vc is None else (vc.min(axis=0), vc.max(axis=0))
        ks, shininess = own_spec if own_spec is not None else (None, None)
        if ks is not None:
            spec[sl, :3] = ks
            ks_hi = np.maximum(ks_hi, ks)
        else:
            ks_fallback = True
        if shininess is not None:
            spec[sl, 3] = shininess
        if factor is None:
            fallback = True
            if vc is not None:                   # COLOR_0 without a material: it tints the preset's diffuse
                colors[sl] = vc
                tex[sl, 3] = 2
                tint_lo, tint_hi = np.minimum(tint_lo, c_lo), np.maximum(tint_hi, c_hi)
            continue
        per_texel = surf is not None and surf.metal_rough is not None
        f = np.asarray(surf.base if per_texel else factor, dtype=np.float64)
        colors[sl] = f if vc is None else f * vc
        tex[sl, 3] = 1 | ((0 if surf is None else surf.base_sampler) << 2)
        k_lo, k_hi = f * c_lo, f * c_hi
        if image is not None:
            first = atlas.add(image)
            if first not in bounds:
                dec = srgb_decode(image[..., :3].reshape(-1, 3) / 255.0)
                bounds[first] = (dec.min(axis=0), dec.max(axis=0))
            t_lo, t_hi = bounds[first]
            tex[sl, 0], tex[sl, 1], tex[sl, 2] = first, image.shape[1], image.shape[0]
            uvs[sl] = uv
            k_lo, k_hi = k_lo * t_lo, k_hi * t_hi
        if per_texel:                            # kd = base (1 - metallic), ks = mix(0.04, base, metallic)
            ks_hi = np.maximum(ks_hi, np.maximum(0.04, k_hi))
            k_lo = k_lo * (1.0 - surf.metallic)
        lo, hi = np.minimum(lo, k_lo), np.maximum(hi, k_hi)
    out.colors, out.uvs, out.tex, out.spec = colors, uvs, tex, spec
    out.surface = pack_surfaces([x[4] for x in parts], [len(x[0]) for x in parts], atlas)
    out.texels = atlas.texels()
    if np.isfinite(lo).all():
        out.kd_lo, out.kd_hi = lo, hi
    if np.isfinite(tint_lo).all():
        out.tint = (tint_lo, tint_hi)
    out.fallback = fallback
    out.ks_hi = ks_hi if np.isfinite(ks_hi).all() else None
    out.ks_fallback = ks_fallback
    return out
