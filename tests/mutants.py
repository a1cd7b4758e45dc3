"""The mutation fuzzer's parts (tests/test_mutations.py runs them): small model files
written here without lighteditor code (a textured, normal-mapped glTF sheet with vertex
colours, a hierarchy and a floor as GLB and as .gltf with its .bin and .png beside it, a
GLB of EXT_mesh_gpu_instancing, an OBJ cube with its MTL and texture, and a USD stage as
.usda, .usdc and .usdz: tests/usd_mutants.py), seeded mutations of them, and the worker
that loads mutants in a process of bounded memory and time.

Mutations: of the glTF's structure (accessors' counts, offsets, component types and
types; views' offsets, lengths and strides; buffers' and images' URIs; primitives'
attributes, indices and modes; nodes' transforms, hierarchy (cycles, deep chains) and
meshes; instancing's accessors; textures, samplers and materials; any JSON leaf), of the
bytes (flips, cuts, insertions, deletions) of every file, of the images (garbage, cut,
400-megapixel headers, 16-bit, CMYK, GIF, empty), and of the OBJ's and MTL's lines.

A mutant is a folder: its model file (``model.glb``, ``model.gltf``, ``model.obj`` or
``model.usd[acz]``) and what that refers to. ``python tests/mutants.py DIR...`` loads each
model through io/models.py's ``load_mesh`` (what ``render`` and ``check`` call; a stage
then opened whole too, as ``import-usd --scene`` and the editor open it), a line of JSON each:
``drawn`` (a mesh, checked sound), ``refused`` (one line of ModelError naming the file),
or ``broken`` (anything else: another exception, a traceback, a mesh that is not sound,
over the time allowed)."""

from __future__ import annotations

import copy
import io
import json
import random
import struct
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sheet_files import solid, write_sheet
from usd_mutants import USD_MODELS, usd_mutate, usd_seeds

SECONDS = 20                     # one mutant's load, at most (they take milliseconds)
MEMORY = 3 << 30                 # the worker's address space (the loaders' own limits are far below)


# ---- seeds -------------------------------------------------------------------------------------
def _png(pixels: np.ndarray, mode: str | None = None, fmt: str = "PNG") -> bytes:
    from PIL import Image

    im = Image.fromarray(pixels) if mode is None else Image.fromarray(pixels).convert(mode)
    buf = io.BytesIO()
    im.save(buf, format=fmt)
    return buf.getvalue()


def _read_glb(data: bytes) -> tuple[dict, bytes]:
    n = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + n])
    m = struct.unpack_from("<I", data, 20 + n)[0]
    return doc, data[28 + n: 28 + n + m]


def glb_bytes(doc: dict, blob: bytes) -> bytes:
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def seeds(tmp: Path) -> dict[str, dict[str, bytes]]:
    """The seed mutants: name -> {file name: bytes}."""
    tmp.mkdir(parents=True, exist_ok=True)
    ramp = np.zeros((8, 8, 4), np.uint8)
    ramp[..., 0] = np.arange(8)[:, None] * 32
    ramp[..., 1] = np.arange(8)[None, :] * 32
    ramp[..., 2:] = 255
    flat = solid([128, 128, 255, 255], 4)
    nodes = [{"children": [1, 2], "translation": [0.5, 0, 0], "rotation": [0, 0.3826834, 0, 0.9238795]},
             {"mesh": 0, "scale": [1, 2, 1]},
             {"mesh": 1, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1]}]
    material = {"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "baseColorFactor": [1, 0.9, 0.8, 1]},
                "normalTexture": {"index": 1, "scale": 0.5}, "emissiveFactor": [0.1, 0, 0],
                "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": True}
    sheet = write_sheet(tmp / "sheet.glb", material, [ramp, flat], tangent=True,
                        color0=np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], float),
                        floor=-1.0, nodes=nodes, samplers=[{"wrapS": 33648, "magFilter": 9728}],
                        textures=[{"source": 0, "sampler": 0}, {"source": 1}])
    glb = sheet.read_bytes()
    # the same as .gltf: the binary chunk as model.bin, the images as files beside it
    doc, blob = _read_glb(glb)
    files: dict[str, bytes] = {}
    for k, im in enumerate(doc.get("images", [])):
        view = doc["bufferViews"][im.pop("bufferView")]
        files[f"image{k}.png"] = blob[view["byteOffset"]: view["byteOffset"] + view["byteLength"]]
        im.pop("mimeType", None)
        im["uri"] = f"image{k}.png"
    doc["buffers"] = [{"byteLength": len(blob), "uri": "model.bin"}]
    files["model.bin"] = blob
    files["model.gltf"] = json.dumps(doc, indent=1).encode()
    # EXT_mesh_gpu_instancing: the sheet three times
    idoc, iblob = _read_glb(write_sheet(tmp / "inst.glb").read_bytes())
    t = np.array([[0, 0, 0], [3, 0, 0], [0, 0, 3]], "<f4").tobytes()
    idoc["bufferViews"].append({"buffer": 0, "byteOffset": len(iblob), "byteLength": len(t)})
    idoc["accessors"].append({"bufferView": len(idoc["bufferViews"]) - 1, "componentType": 5126, "count": 3,
                              "type": "VEC3"})
    idoc["nodes"][0]["extensions"] = {"EXT_mesh_gpu_instancing": {
        "attributes": {"TRANSLATION": len(idoc["accessors"]) - 1}}}
    idoc["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    iblob += t
    # an OBJ cube: positions, coordinates, normals, quads, a material with a texture
    corners = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    normals = [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1)]
    lines = ["# a cube", "mtllib cube.mtl", "o cube"] + [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in corners]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"] + [f"vn {x} {y} {z}" for x, y, z in normals]
    lines += ["usemtl paint", "s 1"]
    for k, q in enumerate(quads):
        lines.append("f " + " ".join(f"{i + 1}/{j + 1}/{k + 1}" for j, i in enumerate(q)))
    mtl = "newmtl paint\nKd 0.8 0.6 0.4\nKs 0.2 0.2 0.2\nNs 40\nmap_Kd -s 1 1 1 tex.png\n"
    try:                                  # USD's seeds where usd-core is installed (tests/usd_mutants.py)
        stages = usd_seeds(tmp, _png(ramp))
    except ImportError:
        stages = {}
    return {
        **stages,
        "sheet_glb": {"model.glb": glb},
        "sheet_gltf": files,
        "instances_glb": {"model.glb": glb_bytes(idoc, iblob)},
        "cube_obj": {"model.obj": ("\n".join(lines) + "\n").encode(), "cube.mtl": mtl.encode(),
                     "tex.png": _png(ramp)},
    }


def model_name(files: dict[str, bytes]) -> str:
    return next(n for n in ("model.glb", "model.gltf", "model.obj") + USD_MODELS if n in files)


# ---- mutations ---------------------------------------------------------------------------------
_HUGE = [2**31, 2**32 + 4, 10**12, 10**400]
_ODD_NUMBERS = [0, -1, 1, 3, 7, 255, 256, 1e400, -1e400, 0.5, *_HUGE]
_VALUES = [None, True, "x", "", [], {}, [1, 2], {"a": 1}, *_ODD_NUMBERS]
_URIS = ["/dev/zero", "/dev/urandom", "/proc/self/mem", "..", "../outside.bin", ".", "missing.bin",
         "data:application/octet-stream;base64,!!!", "data:application/octet-stream;base64,AAEC",
         "data:image/png;base64,iVBORw0KGgo=", "file:///etc/passwd", "model.gltf", "%zz", "a" * 5000]


def _images(rng: random.Random) -> bytes:
    """A broken or hostile image file."""
    kind = rng.choice(["garbage", "cut", "bomb", "16bit", "cmyk", "gif", "empty", "grey", "huge_palette"])
    ramp = np.tile(np.arange(16, dtype=np.uint8)[None, :, None] * 16, (16, 1, 3))
    if kind == "garbage":
        return bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 300)))
    if kind == "cut":
        data = _png(ramp)
        return data[: rng.randint(8, len(data) - 1)]
    if kind == "bomb":            # a PNG header of 20,000 x 20,000 pixels, then next to no data
        import zlib

        def chunk(tag, body):
            return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))
        ihdr = struct.pack(">IIBBBBB", 20000, 20000, 8, 2, 0, 0, 0)
        return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 1000)) + \
            chunk(b"IEND", b"")
    if kind == "16bit":
        from PIL import Image

        buf = io.BytesIO()
        Image.fromarray(ramp[..., 0].astype(np.uint16) * 257).save(buf, format="PNG")
        return buf.getvalue()
    if kind == "cmyk":
        return _png(ramp, "CMYK", "JPEG")
    if kind == "gif":
        return _png(ramp, "P", "GIF")
    if kind == "grey":
        return _png(ramp[..., 0])
    if kind == "huge_palette":
        return _png(ramp, "P", "PNG")
    return b""


def _bytes(rng: random.Random, data: bytes) -> bytes:
    d = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.choice(["flip", "flip", "cut", "insert", "delete", "repeat"])
        at = rng.randrange(len(d) + 1)
        if op == "flip" and d:
            at = min(at, len(d) - 1)
            d[at] ^= 1 << rng.randrange(8)
        elif op == "cut":
            del d[at:]
        elif op == "insert":
            d[at:at] = bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 8)))
        elif op == "delete":
            del d[at: at + rng.randint(1, 16)]
        elif op == "repeat":
            d[at:at] = d[at: at + rng.randint(1, 64)]
    return bytes(d)


def _leaves(doc, path=()):
    yield path
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _leaves(v, (*path, i))


def _set(doc, path, value):
    if not path:
        return value
    at = doc
    for k in path[:-1]:
        at = at[k]
    at[path[-1]] = value
    return doc


def _structure(rng: random.Random, doc: dict) -> dict:
    """One targeted edit of a glTF document (in place)."""
    pick = rng.choice
    edit = pick(["accessor", "accessor", "view", "view", "buffer", "primitive", "node", "node", "hierarchy",
                 "image", "texture", "material", "instancing", "leaf", "leaf"])
    acc, views = doc.get("accessors", []), doc.get("bufferViews", [])
    if edit == "accessor" and acc:
        a = pick(acc)
        key = pick(["count", "byteOffset", "componentType", "type", "normalized", "min", "max", "bufferView",
                    "sparse"])
        a[key] = pick({"count": [0, -1, 1, a.get("count", 1) + 1, 2**31, 10**9, 2.5],
                       "byteOffset": [1, 2, 3, -4, 4096, 2**40],
                       "componentType": [5120, 5121, 5122, 5123, 5125, 5126, 5124, 0, 9999],
                       "type": ["SCALAR", "VEC2", "VEC3", "VEC4", "MAT4", "MAT2", "VEC9", 3],
                       "normalized": [True, "yes"],
                       "min": [[], [1e400, 0, 0], "x"], "max": [[-1e400] * 3, [0], None],
                       "bufferView": [-1, len(views), 10**9, None, "0"],
                       "sparse": [{"count": 2, "indices": {"bufferView": 0, "componentType": 5125},
                                   "values": {"bufferView": 0}}, {"count": -1}, []]}[key])
    elif edit == "view" and views:
        v = pick(views)
        key = pick(["byteOffset", "byteLength", "byteStride", "buffer"])
        v[key] = pick({"byteOffset": [1, 2, -8, 2**31, v.get("byteLength", 0)],
                       "byteLength": [0, 1, -1, 2**31, v.get("byteLength", 4) * 4],
                       "byteStride": [0, 1, 3, 4, 255, 256, 252, 2**20],
                       "buffer": [1, -1, None, 2**40]}[key])
    elif edit == "buffer":
        b = pick(doc.get("buffers") or [{}])
        if rng.random() < 0.5:
            b["uri"] = pick(_URIS)
        else:
            b["byteLength"] = pick([0, 1, -1, 2**31, 10**15])
    elif edit == "primitive":
        prim = pick(pick(doc["meshes"])["primitives"])
        key = pick(["attributes", "indices", "mode", "material", "targets", "POSITION", "NORMAL", "TEXCOORD_0"])
        if key in ("POSITION", "NORMAL", "TEXCOORD_0"):
            prim["attributes"][key] = pick([-1, len(acc), 2**31, None, prim.get("indices", 0)])
        else:
            prim[key] = pick({"attributes": [{}, [], {"POSITION": "0"}, {"NORMAL": 0}],
                              "indices": [-1, len(acc), 0, None, 1],
                              "mode": [0, 1, 2, 3, 5, 6, 7, -1, 99],
                              "material": [-1, 7, None, 0.5],
                              "targets": [[{"POSITION": 0}], [{}], 3]}[key])
    elif edit == "node":
        n = pick(doc["nodes"])
        key = pick(["matrix", "translation", "rotation", "scale", "mesh", "children", "trs_and_matrix"])
        nan = 1e400 - 1e400            # json.dumps writes NaN (JSON readers differ: one more case)
        n[key] = pick({"matrix": [[1e400] * 16, [0] * 16, [nan] * 16, [1, 0, 0, 0] * 4, [1, 2], "x",
                                  [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1e308, 1e308, 1e308, 1]],
                       "translation": [[1e400, 0, 0], [nan, 0, 0], [1e7, 5e6, 6.4e6], [1, 2], []],
                       "rotation": [[0, 0, 0, 0], [1e400, 0, 0, 1], [0, 0, 0], [nan] * 4, [2, 0, 0, 0]],
                       "scale": [[0, 0, 0], [0, 1, 1], [1e-300] * 3, [1e300] * 3, [-1, 1, 1], [nan, 1, 1]],
                       "mesh": [-1, 99, None, 1.5],
                       "children": [[0], [99], [-1], "x", [1, 1]],
                       "trs_and_matrix": [[1] * 16]}[key])
        if key == "trs_and_matrix":
            n["matrix"] = n.pop(key)
            n["translation"] = [1, 0, 0]
    elif edit == "hierarchy":
        nodes = doc["nodes"]
        how = pick(["cycle", "self", "deep", "wide", "shared"])
        if how == "cycle":
            nodes[-1].setdefault("children", []).append(0)
        elif how == "self":
            nodes[0].setdefault("children", []).append(0)
        elif how == "deep":
            depth = pick([100, 3000, 20000])
            base = len(nodes)
            nodes += [{"children": [base + i + 1]} for i in range(depth - 1)] + [{"mesh": 0}]
            doc["scenes"][0]["nodes"] = [base]
        elif how == "wide":
            base = len(nodes)
            nodes += [{"mesh": 0, "translation": [i, 0, 0]} for i in range(pick([1000, 50000]))]
            doc["scenes"][0]["nodes"] = list(range(base, len(nodes)))
        else:
            nodes[0].setdefault("children", []).extend([1, 1, 2])
    elif edit == "image" and doc.get("images"):
        im = pick(doc["images"])
        key = pick(["uri", "bufferView", "mimeType"])
        im[key] = pick({"uri": _URIS, "bufferView": [-1, 99, 0, None], "mimeType": ["image/gif", "", 3]}[key])
    elif edit == "texture" and doc.get("textures"):
        t = pick(doc["textures"])
        key = pick(["source", "sampler", "extensions"])
        t[key] = pick({"source": [-1, 99, None], "sampler": [-1, 99, "x"],
                       "extensions": [{"KHR_texture_transform": 1}, {"EXT_texture_webp": {"source": 0}}]}[key])
        if doc.get("samplers") and rng.random() < 0.5:
            doc["samplers"][0][pick(["wrapS", "wrapT", "magFilter", "minFilter"])] = pick([0, -1, 99999, "x"])
    elif edit == "material" and doc.get("materials"):
        m = pick(doc["materials"])
        key = pick(["alphaMode", "alphaCutoff", "doubleSided", "emissiveFactor", "normalTexture",
                    "pbrMetallicRoughness", "extensions"])
        m[key] = pick({"alphaMode": ["BLEND", "OPAQUE", "x", 1], "alphaCutoff": [-1, 2, 1e400, "x"],
                       "doubleSided": ["yes", 0], "emissiveFactor": [[1e400] * 3, [-1, 0, 0], [1]],
                       "normalTexture": [{"index": 99}, {"index": 0, "texCoord": 5}, {"index": 0, "scale": 1e400}],
                       "pbrMetallicRoughness": [{"baseColorFactor": [1e400, 0, 0, 1]}, {"baseColorTexture": 3},
                                                {"metallicRoughnessTexture": {"index": 0}, "roughnessFactor": -1}],
                       "extensions": [{"KHR_materials_emissive_strength": {"emissiveStrength": 1e400}},
                                      {"KHR_texture_transform": {"scale": [0, 0]}}]}[key])
    elif edit == "instancing":
        n = pick(doc["nodes"])
        attrs = {pick(["TRANSLATION", "ROTATION", "SCALE"]): pick([0, 1, 2, -1, 99, len(acc) - 1])}
        n["extensions"] = pick([{"EXT_mesh_gpu_instancing": {"attributes": attrs}},
                                {"EXT_mesh_gpu_instancing": {"attributes": []}}, {"EXT_mesh_gpu_instancing": 1}])
        n.setdefault("mesh", 0)
    else:
        paths = list(_leaves(doc))
        doc = _set(doc, pick(paths[1:]), pick(_VALUES))
    return doc


def _obj_lines(rng: random.Random, text: bytes) -> bytes:
    lines = text.split(b"\n")
    for _ in range(rng.randint(1, 3)):
        k = rng.randrange(len(lines))
        op = rng.choice(["number", "index", "drop", "double", "face", "head", "mtl", "long"])
        words = lines[k].split(b" ")
        if op == "number" and len(words) > 1:
            words[rng.randrange(1, len(words))] = rng.choice([b"nan", b"inf", b"-inf", b"1e400", b"x", b"", b"1e38",
                                                              b"0x10", b"1,5", b"--1"])
        elif op == "index" and len(words) > 1:
            words[rng.randrange(1, len(words))] = rng.choice([b"0", b"-999", b"99999999999", b"1/99", b"1//-9",
                                                              b"/", b"1/2/3/4", b"-0"])
        elif op == "drop":
            words = []
        elif op == "double":
            lines.insert(k, lines[k])
        elif op == "face":
            words = rng.choice([[b"f", b"1", b"2"], [b"f"], [b"f", b"1", b"1", b"1"], [b"f"] + [b"1"] * 5000])
        elif op == "head":
            words[0] = rng.choice([b"vt", b"vn", b"v", b"f", b"vp", b"l", b"usemtl", b"s", b"\\"])
        elif op == "mtl":
            words = [b"mtllib", rng.choice([b"/dev/zero", b"missing.mtl", b"../x.mtl", b"model.obj", b"."])]
        elif op == "long":
            words = [b"v"] + [b"1"] * rng.choice([2, 4, 7, 100000])
        lines[k] = b" ".join(words)
    return b"\n".join(lines)


def mutate(rng: random.Random, files: dict[str, bytes]) -> dict[str, bytes]:
    """One mutant of a seed: a structural, byte, image or line edit of one of its files."""
    out = dict(files)
    name = model_name(files)
    if name in USD_MODELS:
        return usd_mutate(rng, files, name, _bytes)
    kind = rng.choice(["structure", "structure", "structure", "bytes", "image", "lines"])
    if kind == "image" and any(n.endswith(".png") for n in files):
        out[rng.choice([n for n in files if n.endswith(".png")])] = _images(rng)
    elif kind == "image" and name == "model.glb" and "images" in _read_glb(files[name])[0]:
        doc, blob = _read_glb(files[name])
        im = _images(rng)
        doc["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(im)})
        doc["images"][0] = {"bufferView": len(doc["bufferViews"]) - 1, "mimeType": "image/png"}
        blob += im
        doc["buffers"][0]["byteLength"] = len(blob)
        out[name] = glb_bytes(doc, blob)
    elif kind in ("structure", "lines") and name != "model.obj":
        if name == "model.glb":
            doc, blob = _read_glb(files[name])
            out[name] = glb_bytes(_structure(rng, copy.deepcopy(doc)), blob)
        else:
            out[name] = json.dumps(_structure(rng, json.loads(files[name]))).encode()
    elif kind in ("structure", "lines"):
        target = rng.choice([name, name, "cube.mtl"])
        out[target] = _obj_lines(rng, files[target])
    else:
        target = rng.choice(sorted(files))
        out[target] = _bytes(rng, files[target])
    return out


def write(folder: Path, files: dict[str, bytes]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for n, data in files.items():
        (folder / n).write_bytes(data)
    return folder


# ---- the worker --------------------------------------------------------------------------------
def _sound(mesh) -> str | None:
    """What is wrong with a loaded mesh, or None."""
    p, n, i = mesh.positions, mesh.normals, mesh.indices
    if len(i) == 0 or len(i) % 3:
        return f"{len(i)} indices"
    if int(i.max()) >= len(p):
        return "an index past the vertices"
    if not (np.isfinite(p).all() and np.isfinite(n).all() and np.isfinite(mesh.origin).all()):
        return "non-finite vertices"
    return None


def load_one(folder: Path) -> dict:
    import signal
    import traceback

    from lighteditor.io.models import ModelError, load_mesh
    from lighteditor.io.usd.stage import UsdError

    model = folder / model_name({p.name: b"" for p in folder.iterdir()})

    def late(*_):
        raise TimeoutError(f"over {SECONDS} s")

    signal.signal(signal.SIGALRM, late)
    signal.alarm(SECONDS)
    try:
        mesh = load_mesh(model)
        wrong = _sound(mesh)
        if not wrong and model.name in USD_MODELS:        # and the stage whole: camera, lights
            from lighteditor.io.usd.scene import open_usd_scene

            open_usd_scene(model)
        return {"outcome": "broken", "why": wrong} if wrong else {"outcome": "drawn"}
    except (ModelError, UsdError) as e:
        msg = str(e)
        if "\n" in msg or str(model) not in msg or len(msg) > 1000:
            return {"outcome": "broken", "why": f"a message that is not one line naming the file: {msg!r}"}
        return {"outcome": "refused", "why": msg}
    except BaseException:                             # noqa: BLE001 - whatever it is, it is the finding
        return {"outcome": "broken", "why": traceback.format_exc(limit=6)}
    finally:
        signal.alarm(0)


def main(folders: list[str]) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    for f in folders:
        print(json.dumps({"folder": f, **load_one(Path(f))}), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
