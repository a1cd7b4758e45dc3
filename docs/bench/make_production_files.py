"""The files of docs/bench/production_files.sh, into /tmp/inst: 100,000 nodes sharing one
12-triangle box (inst_100000.glb) and the same triangles as one mesh (one_100000.glb), a
million EXT_mesh_gpu_instancing instances of the box and of a two-triangle quad, a
1,310,720-triangle UV sphere as OBJ and GLB, and a preset for each. numpy and struct only."""

import json
import math
import struct
from pathlib import Path

import numpy as np

from lighteditor.bench.model import sphere_glb
from lighteditor.scene.lights import AmbientLight, Camera, DirectionalLight, Preset
from lighteditor.scene.presets import dumps

OUT = Path("/tmp/inst")
OUT.mkdir(exist_ok=True)


def glb(path, attrs, index, nodes):
    blob, views, accs = b"", [], []
    for arr, kind, ctype in [*attrs, (index, "SCALAR", 5125)]:
        data = np.ascontiguousarray(arr).tobytes()
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob += data + b"\0" * (-len(data) % 4)
        acc = {"bufferView": len(views) - 1, "componentType": ctype, "count": len(arr), "type": kind}
        if kind == "VEC3":
            acc["min"], acc["max"] = arr.min(0).tolist(), arr.max(0).tolist()
        accs.append(acc)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes,
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
           "accessors": accs, "bufferViews": views, "buffers": [{"byteLength": len(blob)}]}
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    Path(path).write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def gpu_instances(path, P, N, I, n):
    """One node of EXT_mesh_gpu_instancing: ``n`` instances of (P, N, I) on a square grid."""
    side = int(math.ceil(math.sqrt(n)))
    k = np.arange(n)
    t = (np.stack([(k % side) * 1.0, np.zeros(n), (k // side) * 1.0], 1) - [side / 2, 0, side / 2]).astype("<f4")
    glb(path, [(P, "VEC3", 5126), (N, "VEC3", 5126)], I, [{"mesh": 0, "extensions": {"EXT_mesh_gpu_instancing": {
        "attributes": {"TRANSLATION": 3}}}}])
    doc_blob = Path(path).read_bytes()          # append the translations as accessor 3
    jlen = struct.unpack_from("<I", doc_blob, 12)[0]
    doc = json.loads(doc_blob[20:20 + jlen])
    blen = struct.unpack_from("<I", doc_blob, 20 + jlen)[0]
    blob = doc_blob[28 + jlen: 28 + jlen + blen] + t.tobytes()
    doc["bufferViews"].append({"buffer": 0, "byteOffset": blen, "byteLength": t.nbytes})
    doc["accessors"].append({"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": n,
                             "type": "VEC3"})
    doc["buffers"][0]["byteLength"] = len(blob)
    doc["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    Path(path).write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def preset(name, model, eye, far):
    p = Preset(name=name, scene="model", model=str(model), camera=Camera(position=eye, target=(0.0, 0.0, 0.0),
                                                                        near=far / 1000, far=far),
               lights=[AmbientLight(color=(0.1, 0.1, 0.1)), DirectionalLight(direction=(-0.3, -1.0, -0.2))])
    (OUT / f"{name}.json").write_text(dumps(p))


# a box of 24 vertices (a normal per face), 12 triangles
quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
normals = [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1)]
corner = np.array([[x, y, z] for x in (-0.4, 0.4) for y in (-0.4, 0.4) for z in (-0.4, 0.4)])
P = np.concatenate([corner[list(q)] for q in quads]).astype("<f4")
N = np.repeat(np.array(normals, "<f4"), 4, axis=0)
I = np.concatenate([[4 * k, 4 * k + 1, 4 * k + 2, 4 * k, 4 * k + 2, 4 * k + 3] for k in range(6)]).astype("<u4")
n = 100_000
side = int(math.ceil(math.sqrt(n)))
k = np.arange(n)
T = np.stack([(k % side) * 1.0, np.zeros(n), (k // side) * 1.0], 1) - [side / 2, 0, side / 2]
a = 0.15 * k
nodes = [{"mesh": 0, "translation": t.tolist(), "rotation": [0, math.sin(x), 0, math.cos(x)]} for t, x in zip(T, a)]
glb(OUT / "inst_100000.glb", [(P, "VEC3", 5126), (N, "VEC3", 5126)], I, nodes)
c, s = np.cos(2 * a), np.sin(2 * a)
R = np.zeros((n, 3, 3))
R[:, 0, 0], R[:, 0, 2], R[:, 1, 1], R[:, 2, 0], R[:, 2, 2] = c, s, 1, -s, c
allP = (np.einsum("kij,vj->kvi", R, P) + T[:, None]).reshape(-1, 3).astype("<f4")
allN = np.einsum("kij,vj->kvi", R, N).reshape(-1, 3).astype("<f4")
allI = (I[None] + 24 * np.arange(n, dtype=np.uint32)[:, None]).reshape(-1).astype("<u4")
glb(OUT / "one_100000.glb", [(allP, "VEC3", 5126), (allN, "VEC3", 5126)], allI, [{"mesh": 0}])
for name in ("inst_100000", "one_100000"):
    preset(name, OUT / f"{name}.glb", (0.0, 200.0, 250.0), 1000.0)
# a million instances (EXT_mesh_gpu_instancing, one node): of the box (12M triangles, over
# the 10M-triangle limit) and of a quad of two triangles (2M)
gpu_instances(OUT / "box_1000000.glb", P, N, I, 1_000_000)
Q = np.array([[-0.4, 0, -0.4], [-0.4, 0, 0.4], [0.4, 0, 0.4], [0.4, 0, -0.4]], "<f4")
gpu_instances(OUT / "quad_1000000.glb", Q, np.tile(np.array([0, 1, 0], "<f4"), (4, 1)),
              np.array([0, 1, 2, 0, 2, 3], "<u4"), 1_000_000)
for name in ("box_1000000", "quad_1000000"):
    preset(name, OUT / f"{name}.glb", (0.0, 600.0, 800.0), 3000.0)
# the sphere
n_lon, n_lat = 1024, 640
th, ph = np.linspace(0, math.pi, n_lat + 1), np.linspace(0, 2 * math.pi, n_lon + 1)
t, p = np.meshgrid(th, ph, indexing="ij")
pos = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
i, j = np.meshgrid(np.arange(n_lat), np.arange(n_lon), indexing="ij")
a0 = (i * (n_lon + 1) + j).reshape(-1)
b0 = a0 + n_lon + 1
idx = np.stack([a0, a0 + 1, b0, a0 + 1, b0 + 1, b0], -1).reshape(-1, 3) + 1
with open(OUT / "sphere.obj", "w") as f:
    f.write("".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pos))
    f.write("".join(f"vn {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pos))
    f.write("".join(f"f {u}//{u} {v}//{v} {w}//{w}\n" for u, v, w in idx))
sphere_glb(OUT / "sphere.glb", len(idx))
try:                                    # the same sphere as a USD stage (issue 31), where usd-core is
    from pxr import Usd, UsdGeom, Vt

    stage = Usd.Stage.CreateNew(str(OUT / "sphere.usdc"))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    m = UsdGeom.Mesh.Define(stage, "/sphere")
    m.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(pos.astype("<f4")))
    m.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(pos.astype("<f4")))
    m.SetNormalsInterpolation("vertex")
    m.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(idx), 3, np.int32)))
    m.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy((idx - 1).reshape(-1).astype(np.int32)))
    m.CreateSubdivisionSchemeAttr("none")
    stage.GetRootLayer().Save()
    names = ("sphere.obj", "sphere.glb", "sphere.usdc")
except ImportError:
    names = ("sphere.obj", "sphere.glb")
for name in names:
    preset(name, OUT / name, (0.0, 1.5, 3.0), 100.0)
