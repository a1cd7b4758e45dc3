"""Property-based fuzzing (hypothesis): whatever the input, the preset loader, the glTF
light importer and the model loader return a result or raise their own error type with a
one-line message, never another exception.

Runs are derandomized (the same examples every run, so CI is stable); set
``LIGHTEDITOR_FUZZ=N`` to multiply the examples and draw fresh ones. Failing examples
found so far are pinned with ``@example`` (regression tests).
"""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from lighteditor.io.gltf.lights import GltfError, export_lights, import_lights
from lighteditor.io.models import Mesh, ModelError, load_mesh
from lighteditor.io.preset_files import load
from lighteditor.scene.presets import PresetError, loads, preset_from_dict
from tests.conftest import EXAMPLE

SCALE = int(os.environ.get("LIGHTEDITOR_FUZZ", "0") or 0)
FUZZ = settings(deadline=None, derandomize=SCALE == 0, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                       HealthCheck.data_too_large])


def examples(n: int) -> settings:
    return settings(FUZZ, max_examples=n * max(1, SCALE))


def one_line(e: Exception) -> None:
    msg = str(e)
    assert msg and "\n" not in msg and len(msg) < 1000, msg


# ---- JSON values ------------------------------------------------------------------------------
numbers = st.one_of(st.integers(-10**20, 10**20), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, -0.0, 1, -1, 1e15, 1e16, 1e-300, 180, 1000, 40000, 0.5,
                                     10**400, -10**30]))      # JSON integers of any size (found: OverflowError)
scalars = st.one_of(st.none(), st.booleans(), numbers,
                    st.text(max_size=12), st.sampled_from(["point", "spot", "directional", "ambient",
                                                           "lighteditor-preset", "plane", "showcase",
                                                           "srgb", "linear", "model.obj"]))
json_values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=5),
    st.dictionaries(st.one_of(st.text(max_size=8), st.sampled_from(sorted(
        {"format", "version", "name", "scene", "camera", "material", "output", "background", "lights",
         "type", "color", "intensity", "position", "direction", "attenuation", "inner_cone_deg",
         "outer_cone_deg", "enabled", "temperature_k", "cast_shadows", "model", "recovery", "source"}))),
        inner, max_size=6)), max_leaves=30)


def _paths(doc, prefix=()):
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, prefix + (i,))


@st.composite
def mutated(draw, base: dict, value_strategy=json_values, rounds: int = 4):
    """``base`` with a few subtrees replaced, deleted or duplicated."""
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, rounds))):
        paths = [p for p in _paths(doc) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        action = draw(st.sampled_from(["replace", "replace", "delete", "duplicate"]))
        if action == "replace":
            parent[path[-1]] = draw(value_strategy)
        elif action == "delete":
            del parent[path[-1]]
        elif isinstance(parent, list):
            parent.append(copy.deepcopy(parent[path[-1]]))
        else:
            parent[path[-1]] = [copy.deepcopy(parent[path[-1]])]
    return doc


def _preset_outcome(call) -> None:
    try:
        call()
    except PresetError as e:
        one_line(e)


# ---- presets ----------------------------------------------------------------------------------
@examples(300)
@given(json_values)
@example({"format": "lighteditor-preset", "version": 1, "lights": [{"type": "spot", "inner_cone_deg": 1e16}]})
@example({"format": [[[[[[[[[[]]]]]]]]]]})
def test_preset_from_random_json_trees(tree):
    _preset_outcome(lambda: loads(json.dumps(tree), "fuzz.json"))
    _preset_outcome(lambda: preset_from_dict(tree))


@examples(400)
@given(mutated(EXAMPLE))
@example({**EXAMPLE, "version": 1.0})
@example({**EXAMPLE, "lights": [{**EXAMPLE["lights"][3], "direction": [0, 0, 1e-300]}]})
@example({**EXAMPLE, "camera": {**EXAMPLE["camera"], "up": [0, 1e-300, 0]}})
def test_preset_mutations(doc):
    _preset_outcome(lambda: loads(json.dumps(doc), "fuzz.json"))


@examples(200)
@given(st.binary(max_size=300) | st.builds(lambda d, cut: json.dumps(d).encode()[:cut], mutated(EXAMPLE),
                                            st.integers(0, 2000)))
@example(b"\xef\xbb\xbf")          # a UTF-8 byte-order mark and nothing else
@example(b'{"format": "lighteditor-preset"} \x00')
def test_preset_from_random_bytes(tmp_path_factory, data):
    f = tmp_path_factory.mktemp("fuzz") / "p.json"
    f.write_bytes(data)
    _preset_outcome(lambda: load(f))


# ---- glTF lights ------------------------------------------------------------------------------
def _valid_gltf() -> dict:
    from lighteditor.io.gltf.lights import to_gltf
    from lighteditor.scene.presets import preset_from_dict as parse

    g = to_gltf(parse(EXAMPLE).lights)
    doc = json.loads(g.gltf_to_json())
    # a hierarchy with transforms, and a light without our extras (the path other tools take)
    doc["nodes"].append({"name": "rig", "children": [0, 1], "translation": [1, 2, 3],
                         "rotation": [0, 0.7071, 0, 0.7071], "scale": [2, 2, 2]})
    doc["scenes"][0]["nodes"] = [len(doc["nodes"]) - 1] + doc["scenes"][0]["nodes"][2:]
    for d in doc["extensions"]["KHR_lights_punctual"]["lights"]:
        d.pop("extras", None)
    return doc


GLTF = _valid_gltf()
gltf_values = st.one_of(json_values, st.integers(-3, 8), st.lists(numbers, min_size=3, max_size=4),
                        st.lists(st.integers(-2, 6), max_size=4))


def _gltf_outcome(path: Path) -> None:
    try:
        lights, messages = import_lights(path)
    except GltfError as e:
        one_line(e)
        assert not any(x in str(e) for x in PYTHON_INTERNALS), e       # says which field, not Python's words
        return
    assert isinstance(lights, list) and all(isinstance(m, str) for m in messages)


PYTHON_INTERNALS = ("object has no attribute", "not iterable", "argument must be", "not subscriptable",
                    "unhashable", "NoneType")


def test_the_fuzzed_gltf_is_valid(tmp_path):
    f = tmp_path / "base.gltf"
    f.write_text(json.dumps(GLTF))
    lights, _ = import_lights(f)
    assert len(lights) == 4                     # the ambient one travels in extras


@examples(300)
@given(mutated(GLTF, gltf_values, rounds=5))
@example({**GLTF, "scene": 3})
@example({**GLTF, "nodes": [{"extensions": {"KHR_lights_punctual": []}}]})
@example({**GLTF, "nodes": [{"extensions": []}]})
@example({**GLTF, "nodes": [{"matrix": [1, 2]}]})
@example({**GLTF, "nodes": [{"rotation": [0, 0, 0]}]})
@example({**GLTF, "extras": []})
@example({**GLTF, "extras": {"lighteditor": []}})
@example({**GLTF, "extras": {"lighteditor": {"ambient": {}}}})
@example({**GLTF, "scenes": [{"nodes": None}]})
@example({**GLTF, "extensions": 0})                                     # found by the fuzzer: pygltflib
@example({**GLTF, "asset": [GLTF["asset"]]})                            # raised AttributeError /
@example({**GLTF, "extras": [GLTF["extras"]]})                          # "'list' object has no
@example({**GLTF, "extras": {"lighteditor": [1, 2]}})                   # attribute 'keys'"
@example({**GLTF, "nodes": [{**GLTF["nodes"][0], "translation": [[0, 3, 6], 1, 2]}]})   # float() of a list
@example({**GLTF, "extensionsUsed": 0})
def test_gltf_json_mutations(tmp_path_factory, doc):
    f = tmp_path_factory.mktemp("fuzz") / "m.gltf"
    f.write_text(json.dumps(doc))
    _gltf_outcome(f)


@pytest.fixture(scope="module")
def glb_bytes(tmp_path_factory) -> bytes:
    from lighteditor.scene.presets import preset_from_dict as parse

    f = tmp_path_factory.mktemp("glb") / "l.glb"
    export_lights(parse(EXAMPLE).lights, f)
    return f.read_bytes()


@examples(200)
@given(st.lists(st.tuples(st.sampled_from(["set", "cut", "insert", "delete"]), st.integers(0, 5000),
                          st.integers(0, 255)), min_size=1, max_size=6))
def test_glb_byte_mutations(tmp_path_factory, glb_bytes, edits):
    data = bytearray(glb_bytes)
    for op, at, byte in edits:
        at = at % (len(data) + 1)
        if op == "set" and at < len(data):
            data[at] = byte
        elif op == "cut":
            del data[at:]
        elif op == "insert":
            data[at:at] = bytes([byte])
        elif op == "delete":
            del data[at: at + 1 + byte % 8]
    f = tmp_path_factory.mktemp("fuzz") / "m.glb"
    f.write_bytes(bytes(data))
    _gltf_outcome(f)


# ---- OBJ models -------------------------------------------------------------------------------
obj_numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=32).map(repr),
                        st.integers(-20, 20).map(str), st.sampled_from(["nan", "inf", "-inf", "1e400", "", "x"]))
obj_index = st.one_of(st.integers(-12, 12).map(str),
                      st.tuples(st.integers(-6, 8), st.integers(-3, 4)).map(lambda t: f"{t[0]}/{t[1]}"),
                      st.tuples(st.integers(-6, 8), st.integers(-3, 4)).map(lambda t: f"{t[0]}//{t[1]}"),
                      st.sampled_from(["", "/", "a", "0"]))
obj_lines = st.one_of(
    st.lists(obj_numbers, min_size=0, max_size=5).map(lambda xs: "v " + " ".join(xs)),
    st.lists(obj_numbers, min_size=0, max_size=4).map(lambda xs: "vn " + " ".join(xs)),
    st.lists(obj_numbers, min_size=0, max_size=3).map(lambda xs: "vt " + " ".join(xs)),
    st.lists(obj_index, min_size=0, max_size=6).map(lambda xs: "f " + " ".join(xs)),
    st.sampled_from(["o thing", "g group", "s 1", "s off", "usemtl red", "mtllib missing.mtl", "# comment",
                     "mtllib /dev/zero", "l 1 2", "p 1", "", "\t", "v", "f", "vp 0 0"]),
    st.text(max_size=20),
)
obj_text = st.lists(obj_lines, max_size=25).map("\n".join)
TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


@examples(150)
@given(obj_text | obj_text.map(lambda t: TRIANGLE + t) | st.binary(max_size=200).map(lambda b: b.decode("latin-1")))
@example("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n")
@example("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\n")
@example("v 0 0 0 0 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
@example("v 1e38 0 0\nv -1e38 0 0\nv 0 1e38 0\nf 1 2 3\n")
def test_obj_from_random_text(tmp_path_factory, text):
    f = tmp_path_factory.mktemp("fuzz") / "m.obj"
    f.write_text(text, encoding="utf-8", errors="surrogateescape")
    try:
        mesh = load_mesh(f)
    except ModelError as e:
        one_line(e)
        return
    assert isinstance(mesh, Mesh) and len(mesh.indices) % 3 == 0 and len(mesh.indices) > 0
    assert mesh.indices.max() < len(mesh.positions)
    import numpy as np

    assert np.all(np.isfinite(mesh.positions)) and np.all(np.isfinite(mesh.normals))


_JSON_STRINGS = st.text(alphabet='[]{}"\\ab,:', max_size=8)
_JSON_TREES = st.recursive(st.none() | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
                           | _JSON_STRINGS,
                           lambda kids: st.lists(kids, max_size=3) | st.dictionaries(_JSON_STRINGS, kids, max_size=3),
                           max_leaves=25)


@examples(300)
@given(_JSON_TREES)
def test_json_depth_from_the_text_is_the_trees(tree):
    """The glTF reader's nesting check reads the depth from the bytes (brackets outside
    strings, escaped quotes skipped): it must agree with the parsed tree's."""
    from lighteditor.scene.presets import json_text_depth

    def depth(v):
        if not isinstance(v, (list, dict)):
            return 0
        kids = list(v.values()) if isinstance(v, dict) else v
        return 1 + max([depth(k) for k in kids], default=0)

    assert json_text_depth(json.dumps(tree).encode()) == depth(tree)
    assert json_text_depth(json.dumps(tree, ensure_ascii=False, indent=1).encode()) == depth(tree)
