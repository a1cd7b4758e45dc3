"""Production files (issue 28): transforms a file cannot mean end in one line naming the
node; instances at scale; models far from the origin. Files are written here
(tests/sheet_files.py)."""

from __future__ import annotations

import pytest

from lighteditor.io.models import load_mesh

from sheet_files import write_sheet
from test_surfaces import _preset


@pytest.mark.parametrize("nodes", [[{"mesh": 0, "matrix": [float("nan")] * 16}],
                                   [{"mesh": 0, "rotation": [0, float("inf"), 0, 1]}],
                                   [{"scale": [1e300] * 3, "children": [1]}, {"mesh": 0, "scale": [1e300] * 3}]],
                         ids=["NaN matrix", "infinite rotation", "overflowing product"])
def test_a_non_finite_transform_is_one_line_naming_the_node(tmp_path, nodes):
    import subprocess
    import sys

    from lighteditor.scene.presets import dumps

    f = write_sheet(tmp_path / "bad.glb", None, nodes=nodes)
    preset = tmp_path / "p.json"
    preset.write_text(dumps(_preset(f)))
    for args in (["check", str(preset)], ["render", str(preset), "-o", str(tmp_path / "x.png"), "--size", "16x12"],
                 ["import-gltf", str(f), "-o", str(tmp_path / "y.json"), "--scene"]):
        r = subprocess.run([sys.executable, "-c", "import sys; from lighteditor.cli import main; "
                            "sys.argv = ['lighteditor'] + sys.argv[1:]; sys.exit(main())", *args],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 1 and "Traceback" not in r.stderr, (args, r.stderr[-500:])
        assert "bad.glb" in r.stderr and "nodes[" in r.stderr and "not finite" in r.stderr, (args, r.stderr)


def test_a_node_scaled_to_nothing_is_skipped_with_a_note(tmp_path):
    f = write_sheet(tmp_path / "zero.glb", None, node={"scale": [0.0, 1.0, 1.0]}, floor=-0.6)
    mesh = load_mesh(f)
    assert len(mesh.indices) // 3 == 2                  # the floor alone
    assert "1 node with a singular transform (a scale of 0) is not drawn" in mesh.notes


# ---- instances ------------------------------------------------------------------------------
def _instanced_glb(path, n_nodes: int = 60, n_gpu: int = 40):
    """A cube (hard edges) drawn by ``n_nodes`` nodes (some under a turned parent, some
    mirrored) and by one node with EXT_mesh_gpu_instancing of ``n_gpu`` instances."""
    import math

    import numpy as np

    from sheet_files import Glb
    from test_normals import cube_authored

    rng = np.random.default_rng(3)
    c = cube_authored()
    g = Glb()
    attrs = {"POSITION": g.add(np.asarray(c["positions"], "<f4"), 5126, "VEC3"),
             "NORMAL": g.add(np.asarray(c["normals"], "<f4"), 5126, "VEC3")}
    prim = {"attributes": attrs, "indices": g.add(np.asarray(c["indices"], "<u4"), 5125, "SCALAR")}
    nodes = [{"children": list(range(1, n_nodes // 2 + 1)), "rotation": [0, math.sin(0.2), 0, math.cos(0.2)],
              "translation": [0.5, 0.0, -1.0]}]
    for k in range(n_nodes):
        a = rng.uniform(0, math.pi)
        nodes.append({"mesh": 0, "translation": rng.uniform(-6, 6, 3).round(3).tolist(),
                      "rotation": [0, math.sin(a), 0, math.cos(a)],
                      "scale": [-1.4 if k % 7 == 0 else 1.4, 1.0, 1.2]})
    t = g.add(rng.uniform(-6, 6, (n_gpu, 3)).astype("<f4"), 5126, "VEC3")
    q = rng.normal(size=(n_gpu, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    r = g.add(q.astype("<f4"), 5126, "VEC4")
    s = g.add(np.tile([0.8, 0.6, 1.0], (n_gpu, 1)).astype("<f4"), 5126, "VEC3")
    nodes.append({"mesh": 0, "translation": [0, 2, 0],
                  "extensions": {"EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": t, "ROTATION": r,
                                                                            "SCALE": s}}}})
    roots = [0] + list(range(n_nodes // 2 + 1, n_nodes + 2))
    return g.write(path, {"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_mesh_gpu_instancing"],
                          "scene": 0, "scenes": [{"nodes": roots}], "nodes": nodes, "meshes": [{"primitives": [prim]}]})


def _sorted_corners(P, N):
    import numpy as np

    key = np.lexsort(np.round(P.reshape(len(P), -1), 5).T[::-1])
    return P[key], N[key]


def test_instances_are_placed_as_the_file_says(renderer, tmp_path):
    import numpy as np

    from lighteditor import reference as ref
    from test_normals import gltf_corners, loader_corners

    f = _instanced_glb(tmp_path / "inst.glb")
    P, N = gltf_corners(f)                               # pygltflib and numpy, node by node, instance by instance
    assert len(P) == (60 + 40) * 12
    Q, M = loader_corners(f)
    P, N = _sorted_corners(P, N)
    Q, M = _sorted_corners(Q, M)
    assert np.abs(P - Q).max() < 1e-5 and np.abs(N - M).max() < 1e-5
    assert load_mesh(f).notes == []                      # EXT_mesh_gpu_instancing is read: nothing to say
    preset = _preset(f)
    preset.camera.position, preset.camera.target, preset.camera.far = (9.0, 11.0, 14.0), (0.0, 0.0, 0.0), 60.0
    geom = ref.Geometry.of_triangles(P.reshape(-1, 3), N.reshape(-1, 3), np.arange(P.shape[0] * 3), single=len(P))
    expected = ref.render_scene(preset, 256, 192, samples=1, shadows=False, geometry=geom)
    img = renderer.render_image(preset, (256, 192))
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    mask = expected.reliable & expected.covered
    assert mask.sum() > 500 and diff[mask].max() <= 1


def test_instances_count_and_mismatches_are_one_line(tmp_path):
    import json
    import struct

    from lighteditor.io.models import ModelError

    f = _instanced_glb(tmp_path / "inst.glb", 4, 5)
    raw = f.read_bytes()
    n = struct.unpack_from("<I", raw, 12)[0]
    doc = json.loads(raw[20:20 + n])
    doc["accessors"][doc["nodes"][-1]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["SCALE"]]["count"] = 3
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + raw[20 + n:]
    bad = tmp_path / "bad.glb"
    bad.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    with pytest.raises(ModelError, match=r"bad\.glb: .*EXT_mesh_gpu_instancing\.attributes: their counts differ"):
        load_mesh(bad)


# ---- far from the origin --------------------------------------------------------------------
def _stage(fraction: float = 0.0):
    """A floor and two boxes as triangles: integer corners (exact in float32 at 10^7, its
    centre half-way between two float32 numbers there) plus ``fraction`` (which float32 at
    10^7 cannot hold)."""
    import numpy as np

    quads = []
    floor = [(-8, 0, -8), (-8, 0, 9), (9, 0, 9), (9, 0, -8)]
    quads.append(floor)
    for lo, hi in (((-5, 0, -3), (-1, 5, 1)), ((1, 0, -1), (4, 2, 3))):
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        quads += [[(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],      # top (+y)
                  [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],      # +z
                  [(x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)],      # -z
                  [(x1, y0, z1), (x1, y0, z0), (x1, y1, z0), (x1, y1, z1)],      # +x
                  [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)]]      # -x
    P = np.array([[q[0], q[1], q[2], q[0], q[2], q[3]] for q in quads], float).reshape(-1, 3) + fraction
    tri = P.reshape(-1, 3, 3)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return P, np.repeat(n, 3, axis=0)


def _far_preset(model, offset):
    import json

    import numpy as np

    from lighteditor.scene.presets import loads

    o = np.asarray(offset, float)
    doc = {"format": "lighteditor-preset", "version": 3, "name": "far", "scene": {"model": str(model)},
           "camera": {"position": (o + [9.0, 11.0, 15.0]).tolist(), "target": (o + [0.0, 1.0, 0.0]).tolist(),
                      "near": 0.1, "far": 100.0},
           "material": {"diffuse": [0.7, 0.7, 0.7], "specular": [0.5, 0.5, 0.5], "shininess": 40},
           "lights": [{"type": "ambient", "color": [0.05, 0.05, 0.05]},
                      {"type": "point", "color": [0.9, 0.8, 0.7], "position": (o + [2.0, 6.0, 4.0]).tolist(),
                       "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}, "cast_shadows": True},
                      {"type": "spot", "color": [0.4, 0.5, 0.9], "position": (o + [-6.0, 8.0, 6.0]).tolist(),
                       "direction": [0.5, -1.0, -0.4], "inner_cone_deg": 20, "outer_cone_deg": 40,
                       "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}}]}
    return loads(json.dumps(doc))


@pytest.mark.parametrize("fmt", ["obj", "glb"])
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_exact_ten_million_away(renderer, tmp_path, fmt, axis):
    """The stage's vertices written at 10^7 along an axis (not a node's translation), its
    camera and lights moved with it: within 1 step of the float64 reference of the same
    numbers, and of the stage at the origin."""
    import numpy as np

    from lighteditor import reference as ref
    from sheet_files import Glb

    P, N = _stage(0.37 if fmt == "obj" else 0.0)
    offset = np.zeros(3)
    offset[axis] = 1e7
    W = P + offset
    if fmt == "obj":
        f = tmp_path / "far.obj"
        lines = [f"v {x:.2f} {y:.2f} {z:.2f}" for x, y, z in W] + [f"vn {x} {y} {z}" for x, y, z in N]
        lines += [f"f {3 * k + 1}//{3 * k + 1} {3 * k + 2}//{3 * k + 2} {3 * k + 3}//{3 * k + 3}" for k in range(len(W) // 3)]
        f.write_text("\n".join(lines) + "\n")
    else:
        g = Glb()
        attrs = {"POSITION": g.add(W.astype("<f4"), 5126, "VEC3"), "NORMAL": g.add(N.astype("<f4"), 5126, "VEC3")}
        assert np.array_equal(W.astype("<f4").astype(float), W)       # the file holds these numbers exactly
        f = g.write(tmp_path / "far.glb", {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
                                           "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": attrs}]}]})
    preset = _far_preset(f, offset)
    size = (160, 120)
    img = renderer.render_image(preset, size)
    single = len(W) // 3 if fmt == "glb" else 0        # (glTF without a material: single-sided)
    geom = ref.Geometry.of_triangles(W, N, np.arange(len(W)).reshape(-1, 3), single=single)
    expected = ref.render_scene(preset, *size, samples=1, shadows=True, geometry=geom)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    mask = expected.reliable & expected.covered
    assert mask.sum() > 3000
    assert diff[mask].max() <= 1, f"{int(diff[mask].max())} steps off"
    assert load_mesh(f).origin[axis] > 9e6                 # drawn relative to its own centre


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_ground_under_a_far_model_is_exact_too(renderer, tmp_path, axis):
    import numpy as np

    from lighteditor import reference as ref

    P, N = _stage(0.37)
    offset = np.zeros(3)
    offset[axis] = 1e7
    W, N = P[6:] + offset, N[6:]                           # the boxes without their floor: the ground under them
    f = tmp_path / "boxes.obj"
    lines = [f"v {x:.2f} {y:.2f} {z:.2f}" for x, y, z in W] + [f"vn {x} {y} {z}" for x, y, z in N]
    lines += [f"f {3 * k + 1}//{3 * k + 1} {3 * k + 2}//{3 * k + 2} {3 * k + 3}//{3 * k + 3}" for k in range(len(W) // 3)]
    f.write_text("\n".join(lines) + "\n")
    preset = _far_preset(f, offset)
    preset.ground = True
    img = renderer.render_image(preset, (160, 120))
    geom = ref.Geometry.of_triangles(W, N, np.arange(len(W)).reshape(-1, 3), ground=True)
    expected = ref.render_scene(preset, 160, 120, samples=1, shadows=True, geometry=geom)
    mask = expected.reliable & expected.covered
    assert mask.sum() > 3000
    assert np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)[mask].max() <= 1


def test_too_many_triangles_at_their_instances_are_refused_before_they_are_built(tmp_path, monkeypatch):
    """The limit counts a mesh's triangles times its instances before any is placed (a
    million instances of a box, 12M triangles, are refused in a second, not after 2 GB)."""
    import lighteditor.io.gltf.mesh as gm
    from lighteditor.io import models
    from lighteditor.io.models import ModelError

    f = _instanced_glb(tmp_path / "inst.glb", 4, 5)         # 4 nodes and 5 instances of a 12-triangle cube
    assert len(load_mesh(f).indices) // 3 == 9 * 12
    placed, real = [], gm.place
    monkeypatch.setattr(gm, "place", lambda *a: (placed.append(len(a[-1])), real(*a))[1])
    monkeypatch.setattr(models, "MAX_TRIANGLES", 100)
    again = tmp_path / "again.glb"
    again.write_bytes(f.read_bytes())
    with pytest.raises(ModelError, match=r"again\.glb: .*too many triangles \(108\+ at their instances; "
                                         r"the limit is 100\)"):
        load_mesh(again)
    assert placed == []                                     # refused before any instance was built


def test_a_mesh_that_is_not_there_names_its_node(tmp_path):
    from lighteditor.io.models import ModelError

    f = write_sheet(tmp_path / "nomesh.glb", None, nodes=[{"children": [1]}, {"mesh": 7}])
    with pytest.raises(ModelError, match=r"nomesh\.glb: cannot load the model: nodes\[1\]\.mesh: no meshes\[7\]"):
        load_mesh(f)
