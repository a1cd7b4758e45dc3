"""The OBJ reader's two scanners agree: where the numpy one (io/obj_scan.py) reads a file,
its records equal the line reader's (io/obj_mesh.py _scan_lines): numbers, corners with
negative indices resolved, faces' sizes, materials, smoothing groups and line numbers."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from lighteditor.io.obj_mesh import _scan_lines
from lighteditor.io.obj_scan import scan

from test_normals import cube_obj, hex_prism_obj


def _same(data: bytes) -> bool:
    """Whether the fast scan took the file; where it did, that it agrees."""
    fast = scan(data)
    if fast is None:
        return False
    slow = _scan_lines(data)
    if not len(slow.sizes):                      # no faces: nothing is drawn from either
        assert not len(fast.sizes)
        return True
    for name in ("pos", "uvs", "nrm", "corners", "sizes", "face_mtl", "face_group", "face_line"):
        a, b = np.asarray(getattr(fast, name)), np.asarray(getattr(slow, name))
        assert a.shape == b.shape and np.array_equal(a, b), name
    assert fast.mtl_names == slow.mtl_names and fast.libs == slow.libs
    return True


def test_the_test_models_are_read_alike():
    for text in (cube_obj(True), cube_obj(False), hex_prism_obj()):
        assert _same(text.encode())
    crlf = cube_obj(True).replace("\n", "\r\n")
    assert _same(("mtllib m.mtl\nusemtl a\ns 1\n" + crlf + "usemtl b\ns off\nf -1//1 -2//1 -3//1\n").encode())


_NUM = st.floats(-1e6, 1e6, allow_nan=False).map(lambda x: f"{x:.6g}")


@st.composite
def _obj(draw):
    fmt = draw(st.sampled_from(["{v}", "{v}/{t}", "{v}//{n}", "{v}/{t}/{n}"]))
    lines, nv, nt, nn = [], 0, 0, 0
    for _ in range(draw(st.integers(1, 25))):
        kind = draw(st.sampled_from(["v", "vt", "vn", "f", "f", "usemtl", "s", "#", "o", "", "mtllib"]))
        if kind == "v":
            lines.append("v " + " ".join(draw(_NUM) for _ in range(3)))
            nv += 1
        elif kind == "vt":
            lines.append("vt " + " ".join(draw(_NUM) for _ in range(2)))
            nt += 1
        elif kind == "vn":
            lines.append("vn " + " ".join(draw(_NUM) for _ in range(3)))
            nn += 1
        elif kind == "f":
            k = draw(st.integers(2, 6))

            def ref(n):
                if n == 0:
                    return "1"
                i = draw(st.integers(1, n))
                return str(i) if draw(st.booleans()) else str(i - n - 1)     # positive or counting back
            lines.append("f " + " ".join(fmt.format(v=ref(nv), t=ref(nt), n=ref(nn)) for _ in range(k)))
        elif kind == "usemtl":
            lines.append("usemtl " + draw(st.sampled_from(["a", "b", "c d"])))
        elif kind == "s":
            lines.append("s " + draw(st.sampled_from(["1", "2", "off", "0"])))
        elif kind == "mtllib":
            lines.append("mtllib x.mtl")
        elif kind == "#":
            lines.append("# a comment")
        elif kind == "o":
            lines.append("o thing")
        else:
            lines.append("")
    end = draw(st.sampled_from(["\n", "\r\n"]))
    return (end.join(lines) + draw(st.sampled_from(["", end]))).encode()


@settings(max_examples=200, deadline=None, derandomize=True, database=None)
@given(_obj())
def test_random_files_are_read_alike(data):
    _same(data)
