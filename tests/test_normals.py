"""Models are drawn with the normals their files hold (issue 16). The files are read here
independently of lighteditor.io (pygltflib and numpy for glTF, a few lines for OBJ), and:

- the loader's normals, corner by corner, equal the ones this independent reading finds:
  authored normals through the inverse transpose of the node's world matrix, flat normals
  where a glTF primitive or an OBJ face has none, smoothing groups averaged;
- the GPU's image equals the float64 reference ray-casting the triangles of the
  independent reading (not the loader's), every reliable pixel within 1 step.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from sheet_files import Glb

from lighteditor import reference as ref
from lighteditor.io.models import load_mesh
from lighteditor.scene.presets import loads

DATA = Path(__file__).resolve().parent / "data"
SIZE = (128, 96)


# ---- writing test files ----------------------------------------------------------------
def write_glb(path: Path, prims: list[dict], nodes: list[dict], roots: list[int]) -> Path:
    """A GLB of meshes (one primitive each: positions, optional normals and indices) and
    nodes, written with struct (no lighteditor code)."""
    glb, meshes = Glb(), []
    for p in prims:
        attrs = {"POSITION": glb.add(np.asarray(p["positions"], "<f4"), 5126, "VEC3", 34962)}
        if p.get("normals") is not None:
            attrs["NORMAL"] = glb.add(np.asarray(p["normals"], "<f4"), 5126, "VEC3", 34962)
        prim = {"attributes": attrs}
        if p.get("indices") is not None:
            prim["indices"] = glb.add(np.asarray(p["indices"], "<u4").reshape(-1), 5125, "SCALAR", 34963)
        meshes.append({"primitives": [prim]})
    return glb.write(path, {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": roots}], "nodes": nodes,
                            "meshes": meshes})


CUBE_V = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
CUBE_QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]  # outward, CCW
CUBE_N = [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1)]


def cube_authored() -> dict:
    """24 vertices, a normal per face (hard edges)."""
    pos, nrm, idx = [], [], []
    for q, n in zip(CUBE_QUADS, CUBE_N):
        base = len(pos)
        pos += [CUBE_V[i] for i in q]
        nrm += [n] * 4
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return {"positions": pos, "normals": nrm, "indices": idx}


def cube_bare() -> dict:
    """8 shared vertices, no normals."""
    return {"positions": CUBE_V, "indices": [i for a, b, c, d in CUBE_QUADS for i in (a, b, c, a, c, d)]}


def uv_sphere(n_lat=10, n_lon=16) -> dict:
    """A sphere with its exact normals authored (unit positions)."""
    pos, idx = [], []
    for i in range(n_lat + 1):
        th = math.pi * i / n_lat
        for j in range(n_lon + 1):
            ph = 2 * math.pi * j / n_lon
            pos.append((math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)))
    for i in range(n_lat):
        for j in range(n_lon):
            a, b = i * (n_lon + 1) + j, (i + 1) * (n_lon + 1) + j
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return {"positions": pos, "normals": pos, "indices": idx}


def quat(axis, deg) -> list[float]:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    s = math.sin(math.radians(deg) / 2)
    return [*(a * s).tolist(), math.cos(math.radians(deg) / 2)]


def hex_prism_obj() -> str:
    """Six sides in smoothing group 1, the two caps in group 2, no vn."""
    lines = ["# hexagonal prism, two smoothing groups"]
    for y in (0.0, 1.0):
        for k in range(6):
            a = 2 * math.pi * k / 6
            lines.append(f"v {math.cos(a):.9f} {y} {math.sin(a):.9f}")
    lines.append("s 1")
    for k in range(6):
        a, b = k + 1, (k + 1) % 6 + 1
        lines.append(f"f {a} {a + 6} {b + 6} {b}")
    lines.append("s 2")
    lines.append("f " + " ".join(str(k + 7) for k in reversed(range(6))))        # top, facing +y
    lines.append("f " + " ".join(str(k + 1) for k in range(6)))                  # bottom, facing -y
    return "\n".join(lines) + "\n"


def cube_obj(with_vn: bool) -> str:
    lines = [f"v {x} {y} {z}" for x, y, z in CUBE_V]
    if with_vn:
        lines += [f"vn {x} {y} {z}" for x, y, z in CUBE_N]
    for k, q in enumerate(CUBE_QUADS):
        lines.append("f " + " ".join(f"{i + 1}//{k + 1}" if with_vn else str(i + 1) for i in q))
    return "\n".join(lines) + "\n"


# ---- reading them independently ----------------------------------------------------------
def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _trs(node) -> np.ndarray:
    if node.matrix is not None:
        return np.array(node.matrix, float).reshape(4, 4).T
    x, y, z, w = node.rotation or (0, 0, 0, 1)
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = rot @ np.diag(node.scale or (1, 1, 1))
    m[:3, 3] = node.translation or (0, 0, 0)
    return m


def gltf_corners(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(positions, normals) of every triangle corner, (T, 3, 3) world space, by pygltflib."""
    import pygltflib

    g = pygltflib.GLTF2().load(str(path))
    blob = g.binary_blob()
    types = {5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "u1"}

    def acc(i):
        a = g.accessors[i]
        v = g.bufferViews[a.bufferView]
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a.type]
        dt = np.dtype(types[a.componentType])
        stride = v.byteStride or width * dt.itemsize
        start = (v.byteOffset or 0) + (a.byteOffset or 0)
        rows = [np.frombuffer(blob, dt, width, start + k * stride) for k in range(a.count)]
        return np.array(rows, dtype=np.float64)

    P, N = [], []

    def instances(node, world):
        """The node's world matrix, or with EXT_mesh_gpu_instancing one per instance."""
        ext = (node.extensions or {}).get("EXT_mesh_gpu_instancing")
        if not ext:
            return [world]
        a = ext["attributes"]
        t = acc(a["TRANSLATION"]) if "TRANSLATION" in a else None
        r = acc(a["ROTATION"]) if "ROTATION" in a else None
        sc = acc(a["SCALE"]) if "SCALE" in a else None
        n = len(next(x for x in (t, r, sc) if x is not None))
        return [world @ _trs(pygltflib.Node(translation=None if t is None else t[k].tolist(),
                                            rotation=None if r is None else r[k].tolist(),
                                            scale=None if sc is None else sc[k].tolist())) for k in range(n)]

    def walk(i, parent):
        node = g.nodes[i]
        world = parent @ _trs(node)
        for world in instances(node, world) if node.mesh is not None else []:
            for prim in g.meshes[node.mesh].primitives:
                pos = acc(prim.attributes.POSITION)
                idx = acc(prim.indices).astype(int).reshape(-1, 3) if prim.indices is not None \
                    else np.arange(len(pos)).reshape(-1, 3)
                if np.linalg.det(world[:3, :3]) < 0:
                    idx = idx[:, ::-1]                    # the spec: a mirroring node flips the winding
                wp = pos @ world[:3, :3].T + world[:3, 3]
                if prim.attributes.NORMAL is not None:
                    wn = _unit(acc(prim.attributes.NORMAL) @ np.linalg.inv(world[:3, :3]))   # (M^-T n)^T
                    N.append(wn[idx])
                else:
                    c = wp[idx]
                    fn = _unit(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]))
                    N.append(np.repeat(fn[:, None], 3, axis=1))
                P.append(wp[idx])
        for c in node.children or []:
            walk(c, parent @ _trs(node))

    for r in g.scenes[g.scene or 0].nodes:
        walk(r, np.eye(4))
    return np.concatenate(P), np.concatenate(N)


def obj_corners(text: str) -> tuple[np.ndarray, np.ndarray]:
    """(positions, normals) per triangle corner: vn as written, else flat, else the area-
    weighted mean of the group's faces at that position (this file is single-sided)."""
    v, vn, faces = [], [], []
    group = 0
    for line in text.splitlines():
        t = line.split()
        if not t:
            continue
        if t[0] == "v":
            v.append([float(x) for x in t[1:4]])
        elif t[0] == "vn":
            vn.append([float(x) for x in t[1:4]])
        elif t[0] == "s":
            group = 0 if t[1] in ("off", "0") else int(t[1])
        elif t[0] == "f":
            corners = [(int(c.split("/")[0]) - 1, int(c.split("/")[2]) - 1 if c.count("/") == 2 else -1)
                       for c in t[1:]]
            for k in range(1, len(corners) - 1):
                faces.append(([corners[0], corners[k], corners[k + 1]], group))
    v, vn = np.array(v), np.array(vn) if vn else np.zeros((0, 3))
    area_n = {}
    for tri, g in faces:
        a, b, c = (v[i] for i, _ in tri)
        n = np.cross(b - a, c - a)
        for i, _ in tri:
            area_n[(g, i)] = area_n.get((g, i), 0) + n
    P, N = [], []
    for tri, g in faces:
        a, b, c = (v[i] for i, _ in tri)
        flat = _unit(np.cross(b - a, c - a))
        P.append([v[i] for i, _ in tri])
        N.append([vn[j] / np.linalg.norm(vn[j]) if j >= 0 else (_unit(area_n[(g, i)]) if g else flat)
                  for i, j in tri])
    return np.array(P), np.array(N)


def loader_corners(path: Path) -> tuple[np.ndarray, np.ndarray]:
    m = load_mesh(path)
    tri = m.indices.reshape(-1, 3)
    return m.positions[tri].astype(np.float64), m.normals[tri].astype(np.float64)


# ---- the cases ---------------------------------------------------------------------------
def _cases(folder: Path) -> dict[str, tuple[Path, tuple]]:
    """name -> (file, (P, N) by the independent reading)."""
    out = {}
    f = write_glb(folder / "cube_normals.glb", [cube_authored()], [{"mesh": 0}], [0])
    out["glTF cube, authored face normals"] = f
    f = write_glb(folder / "cube_bare.glb", [cube_bare()], [{"mesh": 0}], [0])
    out["glTF cube, no normals"] = f
    nodes = [{"rotation": quat((1, 1, 0), 35), "scale": [1.6, 0.5, 1.1], "translation": [0.2, 0.1, -0.1],
              "children": [1]},
             {"translation": [0.3, 0.2, 0.0], "rotation": quat((0, 0, 1), 20), "mesh": 0}]
    out["glTF sphere under a rotated, non-uniformly scaled parent"] = write_glb(
        folder / "parent.glb", [uv_sphere()], nodes, [0])
    mirrored = [{"scale": [-1.0, 1.0, 1.0], "rotation": quat((0, 1, 0), 30), "children": [1]}, {"mesh": 0}]
    out["glTF cube without normals under a mirroring node"] = write_glb(
        folder / "mirror.glb", [cube_bare()], mirrored, [0])
    soup = cube_authored()
    idx = np.asarray(soup.pop("indices"))
    soup = {"positions": np.asarray(soup["positions"])[idx], "normals": np.asarray(soup["normals"])[idx]}
    out["glTF cube, not indexed"] = write_glb(folder / "soup.glb", [soup], [{"mesh": 0}], [0])
    for name, text in (("OBJ cube, vn per face", cube_obj(True)), ("OBJ cube, no vn", cube_obj(False)),
                       ("OBJ prism, two smoothing groups", hex_prism_obj())):
        f = folder / (name.split(",")[0].replace(" ", "_") + f"_{len(out)}.obj")
        f.write_text(text)
        out[name] = f
    if (DATA / "BoxInterleaved.glb").exists():
        shutil.copy(DATA / "BoxInterleaved.glb", folder / "BoxInterleaved.glb")
        out["Khronos BoxInterleaved.glb (interleaved buffer views)"] = folder / "BoxInterleaved.glb"
    return out


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    return _cases(tmp_path_factory.mktemp("normals"))


NAMES = ["glTF cube, authored face normals", "glTF cube, no normals",
         "glTF sphere under a rotated, non-uniformly scaled parent",
         "glTF cube without normals under a mirroring node", "glTF cube, not indexed",
         "OBJ cube, vn per face", "OBJ cube, no vn", "OBJ prism, two smoothing groups",
         "Khronos BoxInterleaved.glb (interleaved buffer views)"]


def independent(path: Path):
    return obj_corners(path.read_text()) if path.suffix == ".obj" else gltf_corners(path)


@pytest.mark.parametrize("name", NAMES)
def test_the_loaders_normals_are_the_files(cases, name):
    path = cases[name]
    P, N = independent(path)
    lp, ln = loader_corners(path)
    assert lp.shape == P.shape
    assert np.abs(lp - P).max() < 1e-5
    assert np.abs(ln - N).max() < 1e-5, f"{name}: normals differ by {np.abs(ln - N).max():.3g}"


def test_hard_edges_stay_hard_and_flat_faces_point_outward(cases):
    for name in ("glTF cube, authored face normals", "glTF cube, no normals", "OBJ cube, vn per face",
                 "OBJ cube, no vn", "glTF cube without normals under a mirroring node"):
        P, N = loader_corners(cases[name])
        assert np.abs(N - N[:, :1]).max() < 1e-6, f"{name}: normals vary across a face"
        centre = P.reshape(-1, 3).mean(axis=0)
        outward = np.einsum("tj,tj->t", N[:, 0], P.mean(axis=1) - centre)
        assert (outward > 0).all(), f"{name}: a face normal points inward"
        assert len({tuple(np.round(n, 6)) for n in N[:, 0]}) == 6, name
    _, N = loader_corners(cases["OBJ prism, two smoothing groups"])
    side = np.abs(N[..., 1]) < 1e-9
    assert side.sum() == 36 and np.allclose(np.linalg.norm(N[side][:, [0, 2]], axis=-1), 1)
    caps = ~side
    assert np.allclose(np.abs(N[caps][:, 1]), 1.0)     # the caps: their own group, flat


def _preset(path: Path, shadows: bool) -> object:
    P, _ = independent(path)
    lo, hi = P.reshape(-1, 3).min(0), P.reshape(-1, 3).max(0)
    c, r = 0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo))
    eye = c + 2.6 * r * np.array([0.55, 0.5, 0.67])
    doc = {"format": "lighteditor-preset", "version": 2, "name": path.stem, "scene": {"model": str(path)},
           "camera": {"position": eye.tolist(), "target": c.tolist(), "near": r / 50, "far": r * 50},
           "material": {"diffuse": [0.8, 0.8, 0.8], "specular": [0.4, 0.4, 0.4], "shininess": 24},
           "background": [0.02, 0.02, 0.03],
           "lights": [{"type": "ambient", "color": [0.05, 0.05, 0.05]},
                      {"type": "directional", "color": [0.7, 0.65, 0.6], "direction": [-0.3, -1.0, -0.45],
                       "cast_shadows": shadows},
                      {"type": "point", "color": [0.4, 0.5, 0.9], "position": (c + r * np.array([-1.8, 1.2, 1.4])).tolist(),
                       "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}, "cast_shadows": shadows},
                      {"type": "spot", "color": [0.9, 0.4, 0.3], "position": (c + r * np.array([1.5, 2.5, 0.5])).tolist(),
                       "direction": (-np.array([1.5, 2.5, 0.5])).tolist(), "inner_cone_deg": 30, "outer_cone_deg": 70,
                       "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}}]}
    return loads(json.dumps(doc))


@pytest.mark.parametrize("name", NAMES)
def test_render_matches_the_reference_of_the_independent_reading(renderer, cases, name):
    path = cases[name]
    shadows = "parent" in name or "prism" in name
    preset = _preset(path, shadows)
    P, N = independent(path)
    geom = ref.Geometry.of_triangles(P.reshape(-1, 3), N.reshape(-1, 3), np.arange(P.shape[0] * 3))
    expected = ref.render_scene(preset, *SIZE, samples=1, shadows=shadows, geometry=geom)
    img = renderer.render_image(preset, SIZE, samples=1)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    compared = expected.reliable & expected.covered
    assert compared.sum() >= 0.3 * expected.covered.sum() and compared.sum() > 500
    worst = int(diff[compared].max())
    assert worst <= 1, f"{name}: {worst} steps off at {np.argwhere((diff * compared) == worst)[0]}"


def test_zero_and_nan_normals_fall_back_to_the_face_and_say_so(tmp_path):
    c = cube_authored()
    c["normals"] = np.asarray(c["normals"], float)
    c["normals"][0] = 0.0
    c["normals"][5] = np.nan
    f = write_glb(tmp_path / "bad.glb", [c], [{"mesh": 0}], [0])
    m = load_mesh(f)
    assert m.notes == ["2 normals were zero or not finite: their faces' normals are used there"]
    P, N = loader_corners(f)
    assert np.all(np.isfinite(N)) and np.allclose(np.linalg.norm(N, axis=-1), 1.0)
    assert np.abs(N - N[:, :1]).max() < 1e-6            # here every face normal is its face's
