"""A USD stage's meshes as the model's parts (io/models.py assembles them as it does glTF's):
what USD itself composes (references, payloads, variants, sublayers, instancing: the
stage is traversed with instance proxies), every ``UsdGeom.Mesh`` and implicit surface
(Cube, Sphere, Cylinder, Cone, Capsule, Plane: io/usd/gprims.py) that is active, not
invisible and whose purpose is default or render (as a final render draws it: not
proxy or guide, nor a token that is no purpose), and a ``PointInstancer``'s prototypes at
its instances (io/usd/instancer.py):

- ``points``, ``faceVertexCounts`` and ``faceVertexIndices``, each polygon a fan of
  triangles (faces of fewer than 3 vertices dropped); ``orientation = "leftHanded"``
  reverses the winding; the world transform from ``UsdGeom.XformCache`` (a mirroring one
  reverses it too), then the stage's axes turned to Y up (io/usd/stage.py);
- normals from ``primvars:normals`` or else ``normals``, with their interpolation (vertex,
  varying, faceVarying, uniform, constant) and indices; without normals, flat faces where
  ``subdivisionScheme`` is "none", else smooth vertex normals (the control mesh: said);
- ``doubleSided`` (USD's default: one-sided);
- the bound ``UsdPreviewSurface``, mapped as glTF's metallic-roughness is
  (io/gltf/mesh.phong_from_pbr): ``diffuseColor`` (a value, or a ``UsdUVTexture`` read
  through the ``UsdPrimvarReader_float2`` of its ``st``), ``metallic``, ``roughness``,
  ``emissiveColor`` (a value), ``normal`` (a texture: a normal map, tangents from the
  coordinates); without a material ``primvars:displayColor`` is the mesh's colour.

What is not drawn is said once per kind (other gprims such as Points, BasisCurves or
NurbsPatch, other shaders)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from ..gltf.instances import place
from ..gltf.mesh import phong_from_pbr
from ..mesh_common import FormatError, split_bad_normals
from ..surface import Slot, Surface, tangents_from_uv
from .gprims import GPRIM_TYPES, gprim_triangles
from .instancer import instances
from .stage import UsdError, composition_notes, matrix, open_stage, pxr, pxr_message, stage_axes
from .worker import isolated

__all__ = ["read_parts", "usd_parts"]

TEXTURE_BYTES = 64 * 2**20       # a texture file read at most


def read_parts(path: str, max_triangles: int | None = None) -> tuple[list[tuple], list[str]]:
    """(usd_parts, notes) of the stage, read in a worker process (io/usd/worker.py)."""
    return isolated("lighteditor.io.usd.mesh:_parts_here", path, path, max_triangles)


def _parts_here(path: str, max_triangles: int | None):
    notes: list[str] = []
    return usd_parts(Path(path), notes, max_triangles), notes


def usd_parts(path: Path, notes: list[str], max_triangles: int | None = None) -> list[tuple]:
    """Every mesh drawn, as (positions, normals, triangles, (factor, image, uv, spec), Surface)
    in our world space (Y up); ``notes`` gets what was not drawn and the stage's axes."""
    Usd, UsdGeom, *_ = pxr()
    stage = open_stage(path)
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    skipped: Counter = Counter()
    parts, total = [], 0
    images: dict[str, np.ndarray | None] = {}
    try:
        turn, said = stage_axes(stage)
        notes.append(said)
        notes += composition_notes(stage)
        it = iter(Usd.PrimRange.Stage(stage, Usd.TraverseInstanceProxies(Usd.PrimDefaultPredicate)))
        for prim in it:
            found = _drawn(prim, it, turn, cache, images, notes, skipped)
            parts += found
            total += sum(len(part[2]) for part in found)
            if max_triangles is not None and total > max_triangles:
                raise FormatError(f"too many triangles ({total:,}+; the limit is {max_triangles:,})")
    except (FormatError, UsdError):
        raise
    except Exception as e:  # noqa: BLE001 - the stage's walk itself failed (pxr's errors, a corrupt file)
        raise UsdError(f"{path}: cannot be read: {pxr_message(e)}") from None
    for kind, n in sorted(skipped.items()):
        notes.append(f"not drawn: {n} {kind} prim{'s' if n > 1 else ''}")
    return parts


def _drawn(prim, it, turn, cache, images: dict, notes: list[str], skipped: Counter) -> list[tuple]:
    """The parts of one prim of the walk (a point instancer's: its prototypes' at its instances);
    what USD cannot give for it (a corrupt .usdc value, bytes that are not UTF-8) is a note
    naming the prim, and the walk goes on."""
    try:
        return _parts_of(prim, it, turn, cache, images, notes, skipped)
    except (FormatError, UsdError):
        raise
    except Exception as e:  # noqa: BLE001 - pxr raises Tf errors of its own
        where = _path_of(prim)
        notes.append(f"{where}: cannot be read ({pxr_message(e)}): not drawn")
        return []


def _path_of(prim) -> str:
    try:
        return str(prim.GetPath())
    except Exception:  # noqa: BLE001 - (the path is the prim's, it should never fail)
        return "a prim"


def _parts_of(prim, it, turn, cache, images: dict, notes: list[str], skipped: Counter) -> list[tuple]:
    _, UsdGeom, *_ = pxr()
    if not prim.IsA(UsdGeom.Imageable):
        return []
    img = UsdGeom.Imageable(prim)
    purpose = str(img.GetPurposeAttr().Get())
    if img.GetVisibilityAttr().Get() == UsdGeom.Tokens.invisible or purpose not in ("default", "render"):
        it.PruneChildren()                   # (both inherit down the hierarchy)
        if purpose not in ("default", "render", "proxy", "guide"):
            notes.append(f"{prim.GetPath()}: purpose {purpose!r} is not one of USD's: not drawn")
        return []
    world = turn @ matrix(cache.GetLocalToWorldTransform(prim))
    if prim.IsA(UsdGeom.PointInstancer):
        it.PruneChildren()                   # (its prototypes are drawn at its instances only)
        found = [_part(p, world @ m, images, notes, skipped)
                 for p, m in instances(UsdGeom.PointInstancer(prim), cache, notes, skipped)]
    else:
        found = [_part(prim, world[None], images, notes, skipped)]
    return [part for part in found if part is not None]


def _part(prim, worlds: np.ndarray, images: dict, notes: list[str], skipped: Counter):
    """A Mesh's or implicit gprim's part at each of ``worlds`` (K, 4, 4), or None."""
    _, UsdGeom, *_ = pxr()
    kind = str(prim.GetTypeName())
    if prim.IsA(UsdGeom.Mesh):
        return _mesh(UsdGeom.Mesh(prim), worlds, images, notes)
    if kind in GPRIM_TYPES:
        return _gprim(UsdGeom.Gprim(prim), worlds, images, notes)
    if prim.IsA(UsdGeom.Gprim):
        skipped[kind] += 1
    return None


def _gprim(g, worlds: np.ndarray, images: dict, notes: list[str]):
    """An implicit surface (io/usd/gprims.py): its displayColor one colour (its first value)."""
    _, UsdGeom, *_ = pxr()
    where = str(g.GetPath())
    pos, nrm, *tri = gprim_triangles(g.GetPrim())
    if pos is None:
        notes.append(f"{where}: a {g.GetPrim().GetTypeName()} {nrm}: not drawn")
        return None
    colour = _primvar(UsdGeom.PrimvarsAPI(g), "displayColor", 3)
    vc = None
    if colour is not None:
        vc = np.repeat(colour[0][:1], len(pos), axis=0)
        if len(colour[0]) > 1:
            notes.append(f"{where}: displayColor has {len(colour[0])} values ({colour[1]}) on an implicit "
                         "surface: its first drawn over all of it")
    return _surface(g, pos, nrm, tri[0], vc, None, _preview_surface(g), worlds, images, notes, where)


def _array(attr, dtype, width: int | None = None, notes: list[str] | None = None, where: str = ""):
    """An attribute's value as an array (n, ``width``), or None where unset. A ``width``'s
    value must be an array of that many floats each (Vec3f, Vec3d, Vec3h arrays, whatever role
    its type names), as Hydra reads it: anything else (a single vector, an int or double array
    of the right size) is a note and None."""
    v = attr.Get() if attr else None
    if v is None:
        return None
    if width:
        a = np.asarray(v)
        if a.ndim != 2 or a.shape[1] != width or a.dtype.kind != "f":
            if notes is not None:
                notes.append(f"{where}: {attr.GetName()} is {type(v).__name__}, not an array of "
                             f"{width}-vectors: not read")
            return None
        return a.astype(dtype)
    return np.asarray(v, dtype=dtype).reshape(-1)


def _primvar(api, name: str, width: int):
    """(values (n, width) float64, interpolation) of a primvar, indices applied; None if unset."""
    pv = api.GetPrimvar(name)
    if not pv or not pv.HasValue():
        return None
    v = pv.ComputeFlattened()
    if v is None:
        return None
    a = np.asarray(v, dtype=np.float64)
    if a.size == 0 or a.size % width:
        return None
    return a.reshape(-1, width), str(pv.GetInterpolation())


def _fans(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each face's triangle fan over its corners: (corner triangles (T, 3), face of each)."""
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    ntri = np.maximum(counts - 2, 0)
    face = np.repeat(np.arange(len(counts)), ntri)
    first = np.concatenate([[0], np.cumsum(ntri)[:-1]])
    k = np.arange(len(face)) - np.repeat(first, ntri) + 1
    s = starts[face]
    return np.stack([s, s + k, s + k + 1], axis=1), face


def _per_corner(values, interp: str, idx: np.ndarray, corner_face: np.ndarray, n_points: int):
    """A primitive variable's value at every corner, or None if its count does not fit."""
    a, n = values, len(values)
    if interp in ("vertex", "varying") and n == n_points:
        return a[idx]
    if interp == "faceVarying" and n == len(idx):
        return a
    if interp == "uniform" and n == int(corner_face.max(initial=-1)) + 1:
        return a[corner_face]
    if interp == "constant" and n >= 1:
        return np.repeat(a[:1], len(idx), axis=0)
    return None


def _mesh(mesh, worlds: np.ndarray, images: dict, notes: list[str]):
    _, UsdGeom, *_ = pxr()
    where = str(mesh.GetPath())
    pts = _array(mesh.GetPointsAttr(), np.float64, 3, notes, where)
    counts = _array(mesh.GetFaceVertexCountsAttr(), np.int64)
    idx = _array(mesh.GetFaceVertexIndicesAttr(), np.int64)
    if pts is None or counts is None or idx is None or not len(counts):
        return None
    if int(counts.sum()) != len(idx) or (counts < 0).any():
        notes.append(f"{where}: faceVertexCounts add up to {int(counts.sum())}, not the {len(idx)} "
                     "faceVertexIndices: not drawn")
        return None
    if len(idx) and (idx.min() < 0 or idx.max() >= len(pts)):
        notes.append(f"{where}: faceVertexIndices out of range (of {len(pts)} points): not drawn")
        return None
    tri_c, _ = _fans(counts)
    if not len(tri_c):
        return None
    if str(mesh.GetOrientationAttr().Get()) == "leftHanded":
        tri_c = tri_c[:, [0, 2, 1]]
    corner_face = np.repeat(np.arange(len(counts)), counts)
    api = UsdGeom.PrimvarsAPI(mesh)
    normals = _primvar(api, "normals", 3)
    if normals is None:
        raw = _array(mesh.GetNormalsAttr(), np.float64, 3, notes, where)
        if raw is not None and len(raw):
            normals = raw, str(mesh.GetNormalsInterpolation())
    colour = _primvar(api, "displayColor", 3)
    shader = _preview_surface(mesh)
    st_name = _st_name(shader) if shader is not None else None
    uv_pv = _primvar(api, st_name, 2) if st_name else None
    # per point where every variable is, else per corner (faceVarying, uniform)
    varying = [v for v in (normals, colour, uv_pv) if v is not None]
    by_point = all(interp in ("vertex", "varying", "constant") and (interp == "constant" or len(a) == len(pts))
                   for a, interp in varying)
    if by_point:
        pos, tri = pts, idx[tri_c]

        def at(v):
            a, interp = v
            return np.repeat(a[:1], len(pts), axis=0) if interp == "constant" else a
    else:
        pos, tri = pts[idx], tri_c

        def at(v):
            return _per_corner(v[0], v[1], idx, corner_face, len(pts))
    nrm = None if normals is None else at(normals)
    if normals is not None and nrm is None:
        notes.append(f"{where}: normals do not match the mesh ({normals[1]}, {len(normals[0])}): flat faces")
    if nrm is None and str(mesh.GetSubdivisionSchemeAttr().Get()) != "none":
        nrm = _smooth(pos, tri)
        notes.append(f"{where}: a subdivision surface ({mesh.GetSubdivisionSchemeAttr().Get()}) without normals: "
                     "drawn as its control mesh with smooth normals")
    uv = None if uv_pv is None else at(uv_pv)
    vc = None if colour is None else at(colour)
    return _surface(mesh, pos, nrm, tri, vc, uv, shader, worlds, images, notes, where)


def _surface(gprim, pos, nrm, tri, vc, uv, shader, worlds, images: dict, notes: list[str], where: str):
    """A gprim's triangles with its material (or displayColor per vertex ``vc``), placed at
    each of ``worlds``: (positions, normals, triangles, (factor, image, uv, spec), Surface)."""
    surf = Surface(double_sided=bool(gprim.GetDoubleSidedAttr().Get()))
    factor, image, spec, normal_img = None, None, None, None
    if shader is not None:
        factor, image, spec, normal_img = _material(shader, surf, images, notes, where)
    elif vc is not None:
        factor = (1.0, 1.0, 1.0)                  # displayColor: the mesh's own colour
    if vc is not None:
        surf.colors = np.clip(vc, 0.0, 1.0)
    extra = [a for a in (uv, surf.colors) if a is not None]
    pos, nrm, tri, extra, _ = split_bad_normals(pos, nrm, tri, extra)
    if uv is not None:
        uv = extra.pop(0)
    if surf.colors is not None:
        surf.colors = extra.pop(0)
    if uv is None:
        if image is not None or normal_img is not None:
            notes.append(f"{where}: a texture but no texture coordinates: its factor alone")
        image = normal_img = None
    if normal_img is not None:
        surf.normal = Slot(normal_img, uv)
        surf.tangents = tangents_from_uv(pos, nrm, tri, uv)
    pos, nrm, tri, tangents, keep = place(pos, nrm, tri, surf.tangents, worlds)
    if not keep.any():
        if len(worlds) == 1:                 # (an instancer's hidden instances are scaled to 0 on purpose)
            notes.append(f"{where}: its transform is singular (a scale of 0, or flat): not drawn")
        return None
    surf.tangents = tangents
    return pos, nrm, tri, (factor, image, uv, spec), surf


def _smooth(pos: np.ndarray, tri: np.ndarray) -> np.ndarray:
    n = np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]])   # area-weighted
    out = np.zeros_like(pos)
    for k in range(3):
        np.add.at(out, tri[:, k], n)
    return out


def _preview_surface(mesh):
    """The UsdPreviewSurface shader of the mesh's bound material, or None."""
    _, _, _, UsdShade, *_ = pxr()
    mat = UsdShade.MaterialBindingAPI(mesh.GetPrim()).ComputeBoundMaterial()[0]
    if not mat:
        return None
    src = mat.ComputeSurfaceSource()
    shader = src[0] if src else None
    if not shader or shader.GetIdAttr().Get() != "UsdPreviewSurface":
        return None
    return shader


def _source(shader, name: str):
    """The shader connected to input ``name`` (and its id), or (None, None)."""
    inp = shader.GetInput(name)
    if not inp or not inp.HasConnectedSource():
        return None, None
    src = inp.GetConnectedSource()
    s = src[0] if src else None
    if not s:
        return None, None
    from pxr import UsdShade

    s = UsdShade.Shader(s.GetPrim())
    return s, s.GetIdAttr().Get()


def _st_name(shader) -> str | None:
    """The primvar the diffuse or normal texture's ``st`` reads (UsdPrimvarReader_float2)."""
    for name in ("diffuseColor", "normal"):
        tex, kind = _source(shader, name)
        if kind != "UsdUVTexture":
            continue
        reader, rkind = _source(tex, "st")
        if rkind == "UsdPrimvarReader_float2":
            v = reader.GetInput("varname")
            value = v.Get() if v else None
            if value:
                return str(value)
    return None


def _value(shader, name: str, default):
    inp = shader.GetInput(name)
    v = inp.Get() if inp and not inp.HasConnectedSource() else None
    return default if v is None else v


def _texture(shader, name: str, images: dict, notes: list[str], where: str):
    tex, kind = _source(shader, name)
    if kind != "UsdUVTexture":
        return None
    f = tex.GetInput("file")
    asset = f.Get() if f else None
    path = getattr(asset, "resolvedPath", "") or ""
    if not path:
        notes.append(f"{where}: the {name} texture {getattr(asset, 'path', '')!r} is not found: its factor alone")
        return None
    if path not in images:
        images[path] = _decode(path)
        if images[path] is None:
            notes.append(f"{where}: the {name} texture {path} cannot be read: its factor alone")
    return images[path]


def _decode(path: str):
    """A texture's RGBA pixels through USD's asset resolver (a file, or inside a .usdz)."""
    import io

    from PIL import Image
    from pxr import Ar

    try:
        asset = Ar.GetResolver().OpenAsset(Ar.ResolvedPath(path))
        if asset is None or asset.GetSize() > TEXTURE_BYTES:
            return None
        with Image.open(io.BytesIO(bytes(asset.GetBuffer()))) as im:
            arr = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    except Exception:  # noqa: BLE001 - an image Pillow cannot read: the factor alone
        return None
    return arr if arr.ndim == 3 and arr.shape[0] and arr.shape[1] else None


def _material(shader, surf: Surface, images: dict, notes: list[str], where: str):
    """(kd factor, base colour image, (ks, shininess), normal map image) of a UsdPreviewSurface."""
    base = tuple(min(max(float(c), 0.0), 1.0) for c in _value(shader, "diffuseColor", (0.18, 0.18, 0.18)))
    metallic = min(max(float(_value(shader, "metallic", 0.0)), 0.0), 1.0)
    roughness = min(max(float(_value(shader, "roughness", 0.5)), 0.0), 1.0)
    image = _texture(shader, "diffuseColor", images, notes, where)
    if image is not None:
        base = (1.0, 1.0, 1.0)                     # the texture is the colour (its scale: 1)
    factor, ks, shininess = phong_from_pbr(base, metallic, roughness)
    surf.base, surf.metallic, surf.roughness = base, metallic, roughness
    surf.emissive = tuple(max(float(c), 0.0) for c in _value(shader, "emissiveColor", (0.0, 0.0, 0.0)))
    normal = _texture(shader, "normal", images, notes, where)
    return factor, image, (ks, shininess), normal
