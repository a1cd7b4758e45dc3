"""The triangles of a Wavefront OBJ file as its file describes them:

- ``v``, ``vt``, ``vn`` and ``f`` (``v``, ``v/vt``, ``v//vn``, ``v/vt/vn``, negative
  indices counting back, a backslash continuing a line), polygons split into fans;
- a corner with ``vn`` takes that normal as written: a position used with two normals
  becomes two GPU vertices; vertices are never merged;
- a corner without ``vn`` is flat (its face's normal), except in a smoothing group
  (``s N``, N not ``off`` or 0): there it takes the average of the normals of the faces of
  that group that use the same position (``v`` index), each weighted by its face's area
  (and turned to the corner's own side: a double-sided sheet does not cancel out);
- zero-length or non-finite ``vn`` fall back to the face's normal, counted in a note;
- ``usemtl`` materials from the ``mtllib`` files: ``Kd`` and ``map_Kd`` (kd), ``Ks`` and
  ``Ns`` (ks and the exponent, ``Ns`` within [1, 10000]), each the preset's where absent;
  ``Ke`` and ``map_Ke`` (emission), ``norm`` or ``map_Bump``/``bump`` (a tangent-space normal
  map, ``-bm`` its scale: io/surface.py); faces are drawn from both sides.

The records come from io/obj/scan.py (the whole file at numpy speed) where it takes the
file, else from ``_scan_lines`` here, line by line, whose messages name the line."""

from __future__ import annotations

import io
import math

import numpy as np

from ..mesh_common import FormatError, bad_normals_note, face_normals, split_bad_normals, unique_rows
from ..surface import Slot, Surface, tangents_from_uv
from .scan import ObjRecords, scan

__all__ = ["obj_parts"]

# map_Kd options and how many values follow each (the file name is what remains)
# the maps read, by MTL keyword: the base colour, emission, and a tangent-space normal map
# (``norm``, or ``map_Bump``/``bump`` as Blender's exporter writes one, with ``-bm`` its strength)
_MAPS = {b"map_Kd": "map_Kd", b"map_Ke": "map_Ke", b"norm": "norm", b"map_Bump": "norm", b"map_bump": "norm",
         b"bump": "norm"}
_MAP_OPTIONS = {b"-blendu": 1, b"-blendv": 1, b"-bm": 1, b"-boost": 1, b"-cc": 1, b"-clamp": 1,
                b"-imfchan": 1, b"-mm": 2, b"-o": 3, b"-s": 3, b"-t": 3, b"-texres": 1}


def _numbers(lines: list[bytes], width: int, what: str, first_line: list[int]) -> np.ndarray:
    """(len(lines), width) float64 of ``what`` lines (``v 1 2 3``): the first ``width``
    numbers of each; extra numbers (``w``, vertex colours) are ignored."""
    if not lines:
        return np.zeros((0, width))
    rows = [ln.split()[1:width + 1] for ln in lines]
    try:
        if any(len(r) != width for r in rows):
            raise ValueError("too few numbers")
        return np.array(rows, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        for n, r in enumerate(rows):
            try:
                if len(r) != width:
                    raise ValueError
                [float(x) for x in r]
            except ValueError:
                raise FormatError(f"line {first_line[n]}: a {what} line needs {width} numbers, got "
                                  f"{lines[n].decode('utf-8', 'replace')[:60]!r}") from None
        raise


def _mtl(data: bytes, read_file, notes: list[str]) -> dict[bytes, dict]:
    """newmtl name -> {"Kd": (r, g, b)?, "map_Kd": file name?}."""
    mats: dict[bytes, dict] = {}
    cur = None
    for raw in data.splitlines():
        t = raw.strip().split()
        if not t or t[0].startswith(b"#"):
            continue
        key = t[0]
        if key == b"newmtl":
            cur = mats.setdefault(b" ".join(t[1:]), {})
        elif cur is None:
            continue
        elif key in (b"Kd", b"Ks") and len(t) >= 4:
            try:
                cur[key.decode()] = tuple(float(x) for x in t[1:4])
            except ValueError:
                pass
        elif key == b"Ns" and len(t) >= 2:
            try:
                cur["Ns"] = float(t[1])
            except ValueError:
                pass
        elif key in (b"Ke",) and len(t) >= 4:
            try:
                cur["Ke"] = tuple(float(x) for x in t[1:4])
            except ValueError:
                pass
        elif key in _MAPS and len(t) >= 2:
            rest, i, bm = t[1:], 0, None
            while i < len(rest) and rest[i] in _MAP_OPTIONS:
                if rest[i] == b"-bm" and i + 1 < len(rest):
                    try:
                        bm = float(rest[i + 1])
                    except ValueError:
                        pass
                i += 1 + _MAP_OPTIONS[rest[i]]
            name = raw.strip()[len(key):].strip()
            if i:                                   # options first: the name is what follows them
                name = b" ".join(rest[i:])
            cur[_MAPS[key]] = name.decode("utf-8", "replace")
            if bm is not None and _MAPS[key] == "norm" and math.isfinite(bm):
                cur["bm"] = bm
    return mats


def _texture(name: str, read_file, notes: list[str]):
    from PIL import Image

    try:
        raw = read_file(name)
        with Image.open(io.BytesIO(raw)) as im:
            arr = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    except FormatError:
        raise
    except Exception as e:  # noqa: BLE001 - an unreadable texture: the factor alone, said
        notes.append(f"texture {name!r} not read ({type(e).__name__}): the colour factor alone is used")
        return None
    return arr if arr.ndim == 3 and arr.shape[0] and arr.shape[1] else None


MAX_SHININESS = 10_000.0


def _specular(mat: dict):
    """(ks or None, shininess or None) of a material: ``Ks`` as written (clamped to [0, 1]),
    ``Ns`` as written within [1, MAX_SHININESS]; None where the file has none (the preset's)."""
    ks = mat.get("Ks")
    if ks is not None and all(math.isfinite(v) for v in ks):
        ks = tuple(min(max(v, 0.0), 1.0) for v in ks)
    else:
        ks = None
    ns = mat.get("Ns")
    ns = min(max(ns, 1.0), MAX_SHININESS) if ns is not None and math.isfinite(ns) else None
    return None if ks is None and ns is None else (ks, ns)


def _material(mat: dict | None, read_file, notes, cache: dict):
    """(factor, image, specular, surface) of a material; (None, None, None, None): none (the
    preset's). The surface (io/surface.py) holds ``Ke`` x ``map_Ke`` and the normal map,
    their coordinates set by the caller; OBJ has no flag for sides: both are drawn."""
    if mat is None:
        return None, None, None, None
    kd = mat.get("Kd")
    factor = None
    if kd is not None and all(math.isfinite(v) for v in kd):
        factor = tuple(min(max(v, 0.0), 1.0) for v in kd)

    def image_of(key):
        name = mat.get(key)
        if not name:
            return None
        if name not in cache:
            cache[name] = _texture(name, read_file, notes)
        return cache[name]

    image = image_of("map_Kd")
    spec = _specular(mat)
    if factor is None and image is not None:
        factor = (1.0, 1.0, 1.0)                     # a texture alone: factor 1
    surf = Surface(double_sided=True)
    ke = mat.get("Ke")
    if ke is not None and all(math.isfinite(v) for v in ke):
        surf.emissive = tuple(max(v, 0.0) for v in ke)
    empty = np.zeros((0, 2))
    emissive = image_of("map_Ke")
    if emissive is not None:
        if not any(c > 0.0 for c in surf.emissive):
            surf.emissive = (1.0, 1.0, 1.0)          # a map alone: factor 1
        surf.emissive_tex = Slot(emissive, empty)
    normal = image_of("norm")
    if normal is not None:
        surf.normal = Slot(normal, empty)
        surf.normal_scale = mat.get("bm", 1.0)
    if factor is None and surf.drawn:
        factor = (1.0, 1.0, 1.0)
    return factor, image, spec, surf


def _scan_lines(data: bytes) -> ObjRecords:
    """The file's records, line by line (any OBJ: continuations, odd line ends, mixed
    corner formats), with a message naming the line of what is not a number."""
    v_lines, vt_lines, vn_lines = [], [], []
    v_at, vt_at, vn_at = [], [], []
    corners: list[int] = []          # (v, vt, vn) per corner, flattened, 1-based, 0: none
    sizes, face_mtl, face_group, face_line = [], [], [], []
    mtl_names: dict[bytes, int] = {}
    groups: dict[bytes, int] = {}
    libs: list[str] = []
    mtl, group = -1, 0
    pending = b""
    for no, raw in enumerate(data.splitlines(), 1):
        line = raw.strip()
        if pending:                                  # the line before ended in a backslash
            line, pending = pending + b" " + line, b""
        if line.endswith(b"\\"):
            pending = line[:-1]
            continue
        if not line or line[:1] == b"#":
            continue
        head = line.split(None, 1)[0]
        if head == b"v":
            v_lines.append(line)
            v_at.append(no)
        elif head == b"vn":
            vn_lines.append(line)
            vn_at.append(no)
        elif head == b"vt":
            vt_lines.append(line)
            vt_at.append(no)
        elif head == b"f":
            toks = line.split()[1:]
            if len(toks) < 3:
                continue
            nv, nt, nn = len(v_lines), len(vt_lines), len(vn_lines)
            try:
                for tok in toks:
                    p = tok.split(b"/")
                    a = int(p[0])
                    b = int(p[1]) if len(p) > 1 and p[1] else 0
                    c = int(p[2]) if len(p) > 2 and p[2] else 0
                    corners += (a + nv + 1 if a < 0 else a, b + nt + 1 if b < 0 else b, c + nn + 1 if c < 0 else c)
            except ValueError:
                raise FormatError(f"line {no}: a face corner that is not a number: "
                                  f"{line.decode('utf-8', 'replace')[:60]!r}") from None
            sizes.append(len(toks))
            face_mtl.append(mtl)
            face_group.append(group)
            face_line.append(no)
        elif head == b"usemtl":
            mtl = mtl_names.setdefault(line[6:].strip(), len(mtl_names))
        elif head == b"s":
            arg = line[1:].strip()
            group = 0 if arg in (b"off", b"0", b"") else groups.setdefault(arg, len(groups) + 1)
        elif head == b"mtllib":
            libs.append(line[6:].strip().decode("utf-8", "replace"))
    pos = _numbers(v_lines, 3, "vertex", v_at) if sizes else np.zeros((0, 3))
    uvs = _numbers(vt_lines, 2, "texture coordinate", vt_at) if vt_lines and sizes else np.zeros((0, 2))
    nrm_in = _numbers(vn_lines, 3, "normal", vn_at) if vn_lines and sizes else np.zeros((0, 3))
    return ObjRecords(pos, uvs, nrm_in, np.array(corners, dtype=np.int64).reshape(-1, 3),
                      np.array(sizes, dtype=np.int64), np.array(face_mtl, dtype=np.int64),
                      np.array(face_group, dtype=np.int64), np.array(face_line, dtype=np.int64), mtl_names, libs)


def obj_parts(data: bytes, read_file, notes: list[str]) -> list[tuple]:
    """One part per material used, as (positions, normals, triangles, (factor, image, uv), surface)."""
    rec = scan(data) or _scan_lines(data)            # numpy over the whole file, else line by line
    if not len(rec.sizes):
        return []
    pos, uvs, nrm_in, c, sizes_a = rec.pos, rec.uvs, rec.nrm, rec.corners, rec.sizes
    face_mtl, face_group, face_line, mtl_names, libs = rec.face_mtl, rec.face_group, rec.face_line, rec.mtl_names, rec.libs
    for col, n, what in ((0, len(pos), "vertex"), (1, len(uvs), "texture coordinate"), (2, len(nrm_in), "normal")):
        lo = 1 if col == 0 else 0
        bad = (c[:, col] < lo) | (c[:, col] > n)
        if bad.any():
            face = int(np.searchsorted(np.cumsum(sizes_a), np.flatnonzero(bad)[0], side="right"))
            raise FormatError(f"line {face_line[face]}: a face refers to {what} {int(c[bad, col][0])}, "
                              f"which does not exist (the file has {n} before it)")
    # fans: polygon with k corners from offset o -> (o, o+i, o+i+1), i = 1..k-2
    if (sizes_a == 3).all():                          # triangles alone: the corners as they are
        face_of = np.arange(len(sizes_a))
        cv, ct, cn = (np.ascontiguousarray(c[:, k]) for k in range(3))
    else:
        start = np.concatenate([[0], np.cumsum(sizes_a)[:-1]])
        ntri = sizes_a - 2
        face_of = np.repeat(np.arange(len(sizes_a)), ntri)
        i = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1
        o = start[face_of]
        tri_corner = np.stack([o, o + i, o + i + 1], axis=1)             # into c
        cv, ct, cn = (c[tri_corner, k].reshape(-1) for k in range(3))
    # per corner: (v, vt, vn, smoothing group or 0, own triangle or -1)
    tri_v = cv.reshape(-1, 3) - 1
    flat_tri = np.repeat(np.arange(len(tri_v)), 3)
    if cn.min() > 0:                                  # every corner has its normal: nothing to smooth
        smooth = flat = np.zeros(len(cn), bool)
        key_group = key_tri = None
    else:
        g = np.repeat(np.asarray(face_group, dtype=np.int64)[face_of], 3)
        smooth = (cn == 0) & (g > 0)
        flat = (cn == 0) & (g == 0)
        key_group = np.where(smooth, g, 0)
        key_tri = np.where(flat, flat_tri, -1)
    # smoothed normals: area-weighted sums per (group, position), each face's normal first
    # turned to the side of the first face there (a double-sided sheet, every face twice
    # with both windings, keeps one normal per side instead of cancelling to noise)
    sm_normal = None
    if smooth.any():
        sel = np.flatnonzero(smooth)
        fn_raw = np.cross(pos[tri_v[:, 1]] - pos[tri_v[:, 0]], pos[tri_v[:, 2]] - pos[tri_v[:, 0]])
        n_gv, first, inv = unique_rows([key_group[sel], cv[sel]])
        fn_c = fn_raw[sel // 3]
        side = np.where(np.einsum("ij,ij->i", fn_c, fn_c[first][inv]) < 0, -1.0, 1.0)
        acc = np.zeros((n_gv, 3))
        np.add.at(acc, inv, fn_c * side[:, None])
        sm_normal = np.zeros((len(cv), 3))
        sm_normal[sel] = acc[inv] * side[:, None]
        key_group[sel] = 2 * key_group[sel] + (side < 0)
    mats = {}
    for lib in libs:
        try:
            mats.update(_mtl(read_file(lib), read_file, notes))
        except FormatError as e:
            notes.append(f"material file {lib!r} not read ({e}): the preset's diffuse is used")
    names = {i: n for n, i in mtl_names.items()}
    tri_mtl = np.array(face_mtl, dtype=np.int64)[face_of]
    parts, bad_total, cache = [], 0, {}
    for m in np.unique(tri_mtl):
        if tri_mtl[0] == tri_mtl[-1] and (tri_mtl == m).all():
            cs = np.arange(len(cv))                   # one material: every corner
            keys = [cv, ct, cn] + ([] if key_tri is None else [key_group, key_tri])
        else:
            tris = np.flatnonzero(tri_mtl == m)
            cs = (tris[:, None] * 3 + np.arange(3)).reshape(-1)
            keys = [cv[cs], ct[cs], cn[cs]] + ([] if key_tri is None else [key_group[cs], key_tri[cs]])
        n_uniq, first, inv = unique_rows(keys)
        first = cs[first]
        vpos = pos[cv[first] - 1]
        vnrm = np.zeros((n_uniq, 3))
        has_vn = cn[first] > 0
        vnrm[has_vn] = nrm_in[cn[first][has_vn] - 1]
        if sm_normal is not None:
            is_sm = smooth[first]
            vnrm[is_sm] = sm_normal[first[is_sm]]
        is_flat = flat[first]
        if is_flat.any():
            vnrm[is_flat] = face_normals(pos, tri_v)[flat_tri[first[is_flat]]]
        tri = inv.reshape(-1, 3)
        factor, image, spec, surf = (_material(mats.get(names.get(int(m))), read_file, notes, cache) if m >= 0
                                     else (None, None, None, None))
        extra = []
        coords = (ct[first] > 0).all()
        if coords:
            extra = [uvs[ct[first] - 1]]
        if not coords:                                # textures without coordinates: the factors alone
            image = None
            if surf is not None:
                surf.normal = surf.emissive_tex = None
        vpos, vnrm, tri, extra, bad = split_bad_normals(vpos, vnrm, tri, extra, authored=has_vn)
        bad_total += bad
        uv = extra[0] if extra else None
        if surf is not None:
            for slot in (surf.normal, surf.emissive_tex):
                if slot is not None:
                    slot.uv = uv
            if surf.normal is not None:
                surf.tangents = tangents_from_uv(vpos, vnrm, tri, uv)
        parts.append((vpos, vnrm, tri, (factor, image if coords else None, uv, spec), surf))
    if bad_total:
        notes.append(bad_normals_note(bad_total))
    return parts
