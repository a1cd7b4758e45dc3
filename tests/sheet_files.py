"""Small glTF files for the surface tests, written here with json, struct, numpy and Pillow
(no lighteditor code): a 2 x 2 sheet in the xz plane at y = 0, facing +y (counter-clockwise
seen from above), with whatever material, textures, attributes and node the test asks for.

glTF's texture coordinates: u = (x + 1) / 2, v = (z + 1) / 2 (v runs down the image, so the
image's top lies at z = -1), or turned a quarter: u = (z + 1) / 2, v = (1 - x) / 2."""

from __future__ import annotations

import io
import json
import struct
from pathlib import Path

import numpy as np

SHEET_P = np.array([[-1.0, 0.0, -1.0], [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 0.0, -1.0]])
SHEET_I = np.array([0, 1, 2, 0, 2, 3])


def sheet_uv(turn: bool = False) -> np.ndarray:
    x, z = SHEET_P[:, 0], SHEET_P[:, 2]
    return np.stack([(z + 1) / 2, (1 - x) / 2], 1) if turn else np.stack([(x + 1) / 2, (z + 1) / 2], 1)


def sheet_tangent(turn: bool = False) -> np.ndarray:
    """dP/du with handedness +1: the bitangent cross(N, T) points up the image (-dP/dv)."""
    t = [0.0, 0.0, 1.0] if turn else [1.0, 0.0, 0.0]
    return np.tile([*t, 1.0], (4, 1))


def png(pixels: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.asarray(pixels, np.uint8)).save(buf, format="PNG")
    return buf.getvalue()


def solid(rgba, size: int = 4) -> np.ndarray:
    return np.tile(np.asarray(rgba, np.uint8), (size, size, 1))


class Glb:
    """A GLB's binary chunk and its views and accessors, grown one array at a time."""

    def __init__(self) -> None:
        self.blob, self.views, self.accessors = b"", [], []

    def view(self, data: bytes, target: int | None = None) -> int:
        self.views.append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        if target is not None:
            self.views[-1]["target"] = target
        self.blob += data + b"\0" * (-len(data) % 4)
        return len(self.views) - 1

    def add(self, arr, ctype: int, kind: str, target: int | None = None, normalized: bool = False) -> int:
        acc = {"bufferView": self.view(np.ascontiguousarray(arr).tobytes(), target), "componentType": ctype,
               "count": len(arr), "type": kind}
        if normalized:
            acc["normalized"] = True
        if kind == "VEC3":
            acc["min"], acc["max"] = np.min(arr, 0).tolist(), np.max(arr, 0).tolist()
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def write(self, path: Path, doc: dict) -> Path:
        """``doc`` with the accessors, views and buffer, as a GLB at ``path``."""
        doc.update({"accessors": self.accessors, "bufferViews": self.views, "buffers": [{"byteLength": len(self.blob)}]})
        text = json.dumps(doc).encode()
        text += b" " * (-len(text) % 4)
        body = (struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(self.blob), 0x004E4942)
                + self.blob)
        path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
        return path


def write_sheet(path: Path, material: dict | None = None, images: list | None = None, *, turn: bool = False,
                tangent: bool = False, color0=None, uv1=None, node: dict | None = None,
                samplers: list | None = None, textures: list | None = None, used: list | None = None,
                required: list | None = None, uv0=None, flip: bool = False, floor: float | None = None,
                nodes: list | None = None) -> Path:
    """A GLB of the sheet. ``images``: RGBA arrays, texture i samples image i (unless
    ``textures`` is given); ``color0``: (4, 3|4) COLOR_0; ``uv1``: TEXCOORD_1; ``uv0``
    replaces TEXCOORD_0; ``flip``: the sheet wound the other way with normals -y; ``floor``:
    a second mesh, a 6 x 6 sheet without a material at that height (its faces after the
    sheet's); ``nodes``: the scene's nodes instead of one holding the sheet (node 0 the root)."""
    glb = Glb()
    add = glb.add
    normal = [0.0, -1.0, 0.0] if flip else [0.0, 1.0, 0.0]
    idx = SHEET_I.reshape(-1, 3)[:, ::-1].reshape(-1) if flip else SHEET_I
    attrs = {"POSITION": add(SHEET_P.astype("<f4"), 5126, "VEC3"),
             "NORMAL": add(np.tile(normal, (4, 1)).astype("<f4"), 5126, "VEC3"),
             "TEXCOORD_0": add(np.asarray(sheet_uv(turn) if uv0 is None else uv0, "<f4"), 5126, "VEC2")}
    if tangent:
        attrs["TANGENT"] = add(sheet_tangent(turn).astype("<f4"), 5126, "VEC4")
    if uv1 is not None:
        attrs["TEXCOORD_1"] = add(np.asarray(uv1, "<f4"), 5126, "VEC2")
    if color0 is not None:
        kind = "VEC3" if np.shape(color0)[1] == 3 else "VEC4"
        if np.asarray(color0).dtype == np.uint8:               # normalised unsigned bytes (4-byte aligned rows)
            attrs["COLOR_0"] = add(np.asarray(color0, np.uint8), 5121, kind, normalized=True)
        else:
            attrs["COLOR_0"] = add(np.asarray(color0, "<f4"), 5126, kind)
    prim = {"attributes": attrs, "indices": add(idx.astype("<u4"), 5125, "SCALAR")}
    if material is not None:
        prim["material"] = 0
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": nodes or [{"mesh": 0, **(node or {})}], "meshes": [{"primitives": [prim]}]}
    if floor is not None:
        fp = (SHEET_P * [3.0, 1.0, 3.0] + [0.0, floor, 0.0]).astype("<f4")
        doc["meshes"].append({"primitives": [{"attributes": {
            "POSITION": add(fp, 5126, "VEC3"), "NORMAL": add(np.tile([0.0, 1.0, 0.0], (4, 1)).astype("<f4"), 5126, "VEC3")},
            "indices": add(SHEET_I.astype("<u4"), 5125, "SCALAR")}]})
        doc["nodes"].append({"mesh": 1})
        doc["scenes"][0]["nodes"].append(1)
    img_entries = []
    for im in images or []:
        img_entries.append({"bufferView": glb.view(png(im)), "mimeType": "image/png"})
    if img_entries:
        doc["images"] = img_entries
        doc["textures"] = textures if textures is not None else [{"source": i} for i in range(len(img_entries))]
    if samplers:
        doc["samplers"] = samplers
    if material is not None:
        doc["materials"] = [material]
    if used:
        doc["extensionsUsed"] = used
    if required:
        doc["extensionsRequired"] = required
    return glb.write(path, doc)
