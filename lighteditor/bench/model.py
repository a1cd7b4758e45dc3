"""Benchmarks of opening a user's model (``lighteditor bench --model FILE``): reading the
file, building the shadow hierarchy, and the first frames without and with a shadow-
casting light, each timed on its own (a cold read: the loader's cache is emptied first).
``sphere_glb`` writes a test model of any size (a UV sphere with authored normals)."""

from __future__ import annotations

import json
import math
import struct
import time
from pathlib import Path

import numpy as np

from ..gpu import shadows as shadows_mod
from ..gpu.renderer import Renderer
from ..io import models
from ..scene.lights import AmbientLight, Camera, DirectionalLight, Preset

__all__ = ["model_bench", "sphere_glb"]


def _slab(half: float, y0: float, y1: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A box [-half, half] x [y0, y1] x [-half, half]: 24 vertices (flat normals), 12 triangles."""
    pos, nrm, idx = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = [k for k in range(3) if k != axis]
            base = len(pos)
            for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
                c = np.zeros(3)
                c[axis] = sign
                c[u], c[v] = 2 * a - 1, 2 * b - 1
                pos.append((c[0] * half, y0 if c[1] < 0 else y1, c[2] * half))
                nrm.append(n)
            quad = [base, base + 1, base + 2, base, base + 2, base + 3]
            # counter-clockwise seen from outside
            idx += quad if np.dot(np.cross(np.subtract(pos[base + 1], pos[base]),
                                           np.subtract(pos[base + 2], pos[base])), n) > 0 else quad[::-1]
    return np.array(pos, "<f4"), np.array(nrm, "<f4"), np.array(idx, "<u4")


def sphere_glb(path: str | Path, triangles: int, ground: bool = False, normal_map: bool = False) -> Path:
    """A GLB of a UV sphere of about ``triangles`` triangles (radius 1, exact normals
    authored, indexed), written with numpy and struct only; ``ground`` adds a slab under it
    (6 x 6, 0.2 thick, its top 0.25 below the sphere: 12 more triangles); ``normal_map``
    gives the sphere coordinates and a material with a 256 x 256 normal map of bumps (its
    tangents built by the reader), the slab none."""
    n_lon = max(4, int(round(math.sqrt(triangles))))
    n_lat = max(2, int(round(triangles / (2 * n_lon))))
    th = np.linspace(0.0, math.pi, n_lat + 1)
    ph = np.linspace(0.0, 2 * math.pi, n_lon + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    pos = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3).astype("<f4")
    i, j = np.meshgrid(np.arange(n_lat), np.arange(n_lon), indexing="ij")
    a = (i * (n_lon + 1) + j).reshape(-1)
    b = a + n_lon + 1
    idx = np.stack([a, a + 1, b, a + 1, b + 1, b], -1).reshape(-1).astype("<u4")
    nrm = pos
    if ground:
        g_pos, g_nrm, g_idx = _slab(3.0, -1.45, -1.25)
        idx = np.concatenate([idx, g_idx + len(pos)]).astype("<u4")
        pos, nrm = np.concatenate([pos, g_pos]), np.concatenate([nrm, g_nrm])
    blob = pos.tobytes() + nrm.tobytes() + idx.tobytes()
    n = len(pos)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
                          "min": pos.min(axis=0).tolist(), "max": pos.max(axis=0).tolist()},
                         {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
                         {"bufferView": 2, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12 * n},
                           {"buffer": 0, "byteOffset": 12 * n, "byteLength": 12 * n},
                           {"buffer": 0, "byteOffset": 24 * n, "byteLength": 4 * len(idx)}]}
    if normal_map:
        blob = _with_normal_map(doc, blob, np.stack([p / (2 * math.pi), t / math.pi], -1).reshape(-1, 2), n)
    doc["buffers"] = [{"byteLength": len(blob)}]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    out = Path(path)
    out.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return out


def _with_normal_map(doc: dict, blob: bytes, uv: np.ndarray, n: int) -> bytes:
    """``doc`` with TEXCOORD_0 (the sphere's ``uv``, zeros on the slab) and a material with a
    bumpy normal map; returns the grown binary chunk."""
    import io

    from PIL import Image

    coords = np.zeros((n, 2), "<f4")
    coords[: len(uv)] = uv
    y, x = np.mgrid[0:256, 0:256] / 256.0 * 2 * math.pi * 8
    dx, dy = 0.5 * np.cos(x) * np.sin(y), 0.5 * np.sin(x) * np.cos(y)
    nt = np.stack([-dx, -dy, np.ones_like(dx)], -1)
    nt /= np.linalg.norm(nt, axis=-1, keepdims=True)
    rgba = np.concatenate([np.round((nt + 1) / 2 * 255), np.full((256, 256, 1), 255)], -1).astype(np.uint8)
    buf = io.BytesIO()
    Image.fromarray(rgba).save(buf, format="PNG")
    views = doc["bufferViews"]
    start = len(blob)
    blob += coords.tobytes()
    views.append({"buffer": 0, "byteOffset": start, "byteLength": 8 * n})
    doc["accessors"].append({"bufferView": len(views) - 1, "componentType": 5126, "count": n, "type": "VEC2"})
    prim = doc["meshes"][0]["primitives"][0]
    prim["attributes"]["TEXCOORD_0"] = len(doc["accessors"]) - 1
    blob += b"\0" * (-len(blob) % 4)
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(buf.getvalue())})
    blob += buf.getvalue()
    doc["images"] = [{"bufferView": len(views) - 1, "mimeType": "image/png"}]
    doc["textures"] = [{"source": 0}]
    doc["materials"] = [{"normalTexture": {"index": 0},
                         "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0,
                                                  "roughnessFactor": 0.5}}]
    prim["material"] = 0
    return blob


def _preset(path: Path, mesh, shadows: bool) -> Preset:
    lo, hi = mesh.bounds
    c = 0.5 * (lo + hi)
    r = 0.5 * float(np.linalg.norm(hi - lo))
    eye = c + 2.5 * r * np.array([0.5, 0.45, 0.74])
    return Preset(scene="model", model=str(path.resolve()),
                  camera=Camera(position=tuple(eye), target=tuple(c), near=r / 100, far=r * 100),
                  lights=[AmbientLight(color=(0.05, 0.05, 0.05)),
                          DirectionalLight(color=(0.8, 0.8, 0.8), direction=(-0.3, -1.0, -0.5),
                                           cast_shadows=shadows)])


def model_bench(ctx, path: str | Path, size: tuple[int, int]) -> dict:
    """One JSON-ready row: ``load_ms`` (read and check the file), ``first_frame_ms`` (GPU
    geometry, draw, read back; no shadows), ``open_ms`` (the two), ``bvh_ms`` (the shadow
    hierarchy and its textures) and ``first_shadow_frame_ms`` (the first frame with a
    shadow-casting light, the hierarchy included), wall clock around ``ctx.finish()``."""
    p = Path(path)
    models._CACHE.clear()
    t0 = time.perf_counter()
    mesh = models.load_mesh(p)
    load = time.perf_counter() - t0
    r = Renderer(ctx)
    t0 = time.perf_counter()
    r.render_image(_preset(p, mesh, False), size)
    r.finish()
    first = time.perf_counter() - t0
    parts = r.scene_parts(_preset(p, mesh, False))
    t0 = time.perf_counter()
    shadows_mod.model_textures(ctx, parts)
    ctx.finish()
    bvh = time.perf_counter() - t0
    parts.shadow_tex = None                      # built again inside the timed shadow frame
    t0 = time.perf_counter()
    r.render_image(_preset(p, mesh, True), size)
    r.finish()
    shadow_frame = time.perf_counter() - t0
    return {"model": str(p), "triangles": len(mesh.indices) // 3, "vertices": len(mesh.positions),
            "load_ms": round(1000 * load, 1), "first_frame_ms": round(1000 * first, 1),
            "open_ms": round(1000 * (load + first), 1), "bvh_ms": round(1000 * bvh, 1),
            "first_shadow_frame_ms": round(1000 * shadow_frame, 1), "size": list(size),
            "renderer": ctx.info["GL_RENDERER"]}
