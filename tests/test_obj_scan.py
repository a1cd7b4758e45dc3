"""The OBJ reader's two scanners agree: where the numpy one (io/obj/scan.py) reads a file,
its records equal the line reader's (io/obj/mesh.py _scan_lines): numbers, corners with
negative indices resolved, faces' sizes, materials, smoothing groups and line numbers."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from test_normals import cube_obj, hex_prism_obj

from lighteditor.io.obj.mesh import _scan_lines
from lighteditor.io.obj.scan import scan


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


def _words(text: str):
    """The decimal reader's arguments for ``text`` as io/obj/scan.py gives them."""
    from lighteditor.io.obj.scan import _count, _dots
    from lighteditor.io.obj.scan import _words as words

    w = bytearray(b" " * 8 + text.encode())
    spans = [(8, len(w))]
    b, st, en = words(w, spans)
    return b, st, en, _count(w, spans, b"-"), _dots(b, w, spans)


@settings(max_examples=100, deadline=None, derandomize=True, database=None)
@given(st.lists(st.floats(-1e7, 1e7, allow_nan=False), min_size=1, max_size=40),
       st.sampled_from(["%.6f", "%.3f", "%.8f", "%.0f", "%.1f", "%g", "%d"]))
def test_the_decimal_parser_gives_numpys_numbers_bit_for_bit(xs, fmt):
    """The SWAR reader of io/obj/scan.py and numpy's strtod agree on every word they both
    take (signs and negative zeros included); words beyond its fast path it declines."""
    from lighteditor.io.obj.scan import _decimals

    text = " ".join(fmt % x for x in xs)
    got = _decimals(*_words(text))
    want = np.fromstring(text, dtype=np.float64, sep=" ")
    if got is not None:
        assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), text
    if fmt in ("%.6f", "%.3f", "%.1f") and max(abs(x) for x in xs) < 1e7:
        assert got is not None                       # what writers write is taken


def test_the_decimal_parser_declines_what_is_not_a_plain_decimal():
    from lighteditor.io.obj.scan import _decimals

    for text in ["1.2.3", "-", ".", "5-", "--5", "-.", "123456789", "0.123456789", "1234567890123456"]:
        assert _decimals(*_words(text)) is None, text
    assert _decimals(*_words("1.5"), integer=True) is None
    got = _decimals(*_words("-0.0 .5 5. -.25 12345678.1234567 0"))
    assert got.tolist() == [-0.0, 0.5, 5.0, -0.25, 12345678.1234567, 0.0] and np.signbit(got[0])
    assert _decimals(*_words("1 -22 333 12345678"), integer=True).tolist() == [1, -22, 333, 12345678]


def test_fixed_decimals_vertex_colours_and_long_numbers_are_read_alike():
    """The forms of the big files (%f numbers, ``v x y z r g b`` as photogrammetry writes,
    17-digit numbers and exponents that need numpy's parser) are taken by the fast scan, alike."""
    rng = np.random.default_rng(7)
    p = rng.normal(size=(30, 3))
    for vline in ("v %.6f %.6f %.6f", "v %.6f %.6f %.6f 0.5 0.25 1.0", "v %.17g %.17g %.17g",
                  "v %g %.5e %.3E"):                         # exponents (chair_model.obj in ../shared/models)
        lines = [vline % tuple(x) for x in p] + ["vn 0 1 0", "vt .5 .5"]
        lines += [f"f {i}/1/1 {i + 1}/1/1 {i + 2}/1/1" for i in range(1, 28)] + ["f -1/-1/-1 -2/1/1 -3/1/-1"]
        assert _same(("\n".join(lines) + "\n").encode()), vline


def test_what_the_fast_scan_leaves_to_the_line_reader():
    """Comments after numbers, mixed corner formats, a corner's slashes out of place: the
    line reader's (its messages and its rules), never a wrong reading."""
    head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n"
    for faces in ("f 1 2 3 # a face", "f 1//1 2//1 3//1\nf 1/1 2/1 3/1", "f 1/1/1 2/1 3/1/1/",
                  "f 1//1 2/1 3//1//", "f 1/1 2/1 3 1"):
        assert scan((head + faces + "\n").encode()) is None, faces


@settings(max_examples=100, deadline=None, derandomize=True, database=None)
@given(_obj())
def test_random_files_are_read_alike_in_halves_and_gathered(data):
    """The same with the faces read in two halves (as files of over 200,000 faces are)
    and every kind's lines gathered out of their runs (as files of many objects are)."""
    from unittest import mock

    from lighteditor.io.obj import scan as obj_scan

    with mock.patch.object(obj_scan, "_SPLIT", 1), mock.patch.object(obj_scan, "_RUNS", 0):
        _same(data)


def test_a_file_meshlab_wrote_is_read_fast_and_as_plain_python_reads_it():
    """fuze.obj (tests/data, from trimesh's models, written by MeshLab): the fast scan takes
    it, and its numbers and corners are what a few lines of plain Python read from the text."""
    from pathlib import Path

    data = (Path(__file__).parent / "data" / "fuze.obj").read_bytes()
    rec = scan(data)
    assert rec is not None
    lines = data.decode("ascii").splitlines()

    def rows(head):
        return np.array([[float(x) for x in ln.split()[1:]] for ln in lines if ln.split()[:1] == [head]])
    assert np.array_equal(rec.pos, rows("v")) and np.array_equal(rec.uvs, rows("vt"))
    assert np.array_equal(rec.nrm, rows("vn"))
    faces = [[[int(i) for i in c.split("/")] for c in ln.split()[1:]] for ln in lines if ln.startswith("f ")]
    assert len(faces) == 1000 and np.array_equal(rec.sizes, [len(f) for f in faces])
    assert np.array_equal(rec.corners, np.array([c for f in faces for c in f]))
    assert rec.libs == ["./fuze.obj.mtl"]
