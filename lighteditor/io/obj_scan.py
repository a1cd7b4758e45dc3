"""An OBJ file's records read at numpy speed: the whole file as bytes, its lines found and
classified at once, the numbers of every ``v``, ``vt`` and ``vn`` line parsed in one call,
and every ``f`` line's corners in one more (slashes read as spaces where the file writes one
corner format throughout); ``usemtl``, ``s`` and ``mtllib`` lines (few) one by one.

``scan`` returns None for what it does not take (a backslash continuing a line, bare CR line
ends, leading blanks, a line of another number of values, faces of mixed corner formats,
anything that is not a number): io/obj_mesh.py then reads the file line by line, with its
messages. Where both read a file, they give the same records (tests/test_obj_scan.py)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

__all__ = ["ObjRecords", "scan"]

_WS = np.zeros(256, bool)
_WS[[9, 10, 11, 12, 13, 32]] = True


@dataclass
class ObjRecords:
    """What obj_mesh.obj_parts builds its meshes from."""

    pos: np.ndarray                  # (V, 3) float64
    uvs: np.ndarray                  # (T, 2)
    nrm: np.ndarray                  # (N, 3)
    corners: np.ndarray              # (C, 3) int64: v, vt, vn per corner, 1-based, negatives resolved, 0: none
    sizes: np.ndarray                # (F,) corners per face
    face_mtl: np.ndarray             # (F,) usemtl index, -1: none
    face_group: np.ndarray           # (F,) smoothing group, 0: off
    face_line: np.ndarray            # (F,) line number (1-based)
    mtl_names: dict = field(default_factory=dict)   # usemtl name -> index
    libs: list = field(default_factory=list)        # mtllib file names


class _Lines:
    """The file's lines: where each starts and ends (CR LF's CR excluded) and the bytes."""

    def __init__(self, a: np.ndarray) -> None:
        self.a = a
        nl = np.flatnonzero(a == 10)
        self.starts = np.concatenate([[0], nl + 1])
        ends = np.concatenate([nl, [len(a)]])
        self.ends = np.where((ends > self.starts) & (a[np.maximum(ends - 1, 0)] == 13), ends - 1, ends)
        self.nexts = np.concatenate([nl + 1, [len(a)]])        # where the next line starts

    def block(self, data: bytes, pick: np.ndarray, heads: bytes) -> tuple[bytes, bytes, np.ndarray] | None:
        """The picked lines (bool per line) as one text after 8 blanks, and that text with
        its line heads (the letters ``heads``) and slashes as blanks; and where each line
        starts in them. None where the lines hold any other byte than digits, ``.``, ``-``,
        blanks and those (the line reader's to judge). Runs of consecutive lines are sliced
        whole (a file writes its kinds in runs); many runs are gathered by a mask."""
        idx = np.flatnonzero(pick)
        brk = np.flatnonzero(np.diff(idx) != 1) + 1
        first, last = idx[np.concatenate([[0], brk])], idx[np.concatenate([brk - 1, [len(idx) - 1]])]
        if len(first) <= 4096:
            runs = zip(self.starts[first].tolist(), self.nexts[last].tolist())
            text = b"".join([b" " * 8, *(data[s:e] for s, e in runs)])
        else:
            text = b" " * 8 + self.a[np.repeat(pick, self.nexts - self.starts)].tobytes()
        plain = text.translate(_table(heads))
        if b"\x00" in plain:
            return None
        size = (self.nexts - self.starts)[idx]
        return text, plain, 8 + np.concatenate([[0], np.cumsum(size)[:-1]])


def _table(blank: bytes) -> bytes:
    """A bytes.translate table: digits, '.', '-', space, tab, CR and LF kept, ``blank``
    made spaces, every other byte 0."""
    t = bytearray(256)
    for c in b"0123456789.- \t\r\n":
        t[c] = c
    for c in blank:
        t[c] = 32
    return bytes(t)


def _tokens(b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) of the blank-separated words of ``b`` (which starts with a blank)."""
    ws = b <= 32
    edge = np.flatnonzero(ws[1:] != ws[:-1]) + 1
    if len(edge) % 2:
        edge = np.concatenate([edge, [len(b)]])
    return edge[0::2], edge[1::2]


_P10 = 10.0 ** np.arange(23)
_U = np.uint64
# the bytes of a word that a right-aligned 8-byte window keeps, by the word's length
_KEEP = np.array([(~((1 << (8 * (8 - k))) - 1)) & (2**64 - 1) if k < 8 else 2**64 - 1 for k in range(9)],
                 dtype=np.uint64)


def _eight(b: np.ndarray, end: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The decimal digits that end at ``end`` (exclusive, at least 8) in ``b``, ``size``
    (0 to 8) of them, as uint64: the 8 bytes up to ``end`` read as one little-endian word,
    the bytes before the digits masked off, then summed pairwise by three multiplications
    (the SWAR conversion of simdjson and Lemire's fast_float)."""
    words = np.ndarray((len(b) - 7,), np.uint64, b, 0, (1,))[end - 8]
    v = words & _KEEP[size]
    v = ((v & _U(0x0F0F0F0F0F0F0F0F)) * _U(2561)) >> _U(8)
    v = ((v & _U(0x00FF00FF00FF00FF)) * _U(6553601)) >> _U(16)
    return ((v & _U(0x0000FFFF0000FFFF)) * _U(42949672960001)) >> _U(32)


def _decimals(plain: bytes, b: np.ndarray, st: np.ndarray, en: np.ndarray,
              integer: bool = False) -> np.ndarray | None:
    """The words (st, en) of ``b`` (``plain``'s bytes: digits, '.', '-' and blanks alone)
    as float64 (int64 where ``integer``) where every one is a plain decimal (``-12``,
    ``0.125``, ``-.5``, ``3.``) of at most 8 digits before its dot, 8 after and 15 in all,
    else None (numpy's parser's, then).

    Exact: a word's digits read as one integer below 10**15 (a uint64), over a power of
    ten up to 10**8: one correctly rounded division of two exact float64s, which is what
    strtod gives (Clinger's fast path)."""
    n = len(st)
    if n == 0:
        return np.zeros(0, np.int64 if integer else np.float64)
    signs = plain.count(b"-")
    neg = b[st] == 45 if signs else np.zeros(n, bool)
    s0 = st + neg if signs else st
    if signs != int(np.count_nonzero(neg)):
        return None                                  # a sign that does not start a word
    dots = np.flatnonzero(b == 46) if b"." in plain else np.zeros(0, np.int64)
    if integer and len(dots):
        return None
    whole_end, frac = en, np.zeros(n, np.int64)
    if len(dots):
        if len(dots) == n and ((dots >= s0) & (dots < en)).all():
            has, d = np.ones(n, bool), dots          # a dot in every word (the usual %f)
        else:
            d = dots[np.minimum(np.searchsorted(dots, s0), len(dots) - 1)]
            has = (d < en) & (d >= s0)
            if int(has.sum()) != len(dots):
                return None                          # two dots in one word
        whole_end = np.where(has, d, en)
        frac = np.where(has, en - d - 1, 0)
    whole = whole_end - s0
    if len(dots):
        digits = whole + frac
        if digits.min() < 1 or whole.max() > 8 or frac.max() > 8 or digits.max() > 15:
            return None                              # no digit, or more than the fast path takes
    elif whole.min() < 1 or whole.max() > 8:
        return None
    m = _eight(b, whole_end, whole)
    if len(dots):
        m = m * (10 ** np.arange(9)).astype(np.uint64)[frac] + _eight(b, en, frac)
    out = m.astype(np.int64 if integer else np.float64)
    if len(dots):
        out /= _P10[frac]
    if signs:
        np.negative(out, out=out, where=neg)
    return out


def _numbers(data: bytes, lines: _Lines, pick: np.ndarray, head: bytes, width: int) -> np.ndarray | None:
    """The first ``width`` numbers of each picked line after its head: (lines, width)
    float64, or None when a line holds fewer, or something that is not a number (the line
    reader, like this, ignores what follows: ``w``, vertex colours)."""
    n = int(pick.sum())
    if n == 0:
        return np.zeros((0, width))
    got = lines.block(data, pick, head)
    if got is None:
        return None
    _, plain, at = got
    b = np.frombuffer(plain, np.uint8)
    st, en = _tokens(b)
    count = np.diff(np.searchsorted(st, np.concatenate([at, [len(b)]])))
    if count.min() < width:
        return None
    vals = _decimals(plain, b, st, en)
    if vals is None:
        vals = _parse(plain, np.float64)             # longer numbers: numpy's own parser
        if vals is None or len(vals) != len(st):
            return None
    if (count == width).all():
        return vals.reshape(n, width)
    first = np.concatenate([[0], np.cumsum(count)[:-1]])
    return vals[first[:, None] + np.arange(width)]


def _parse(text: bytes, dtype) -> np.ndarray | None:
    """Blank-separated numbers of ``dtype``, or None if any is not one."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")            # numpy warns (and stops) at what is not a number
        try:
            return np.fromstring(text, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            return None


def scan(data: bytes) -> ObjRecords | None:
    """The file's records, or None (the line reader's, then)."""
    if b"\\" in data and (b"\\\n" in data or b"\\\r" in data):
        return None
    if b"\r" in data and data.count(b"\r") != data.count(b"\r\n"):
        return None
    a = np.frombuffer(data, np.uint8)
    if not len(a):
        return None
    lines = _Lines(a)
    starts, ends = lines.starts, lines.ends
    length = ends - starts
    c0 = np.where(length > 0, a[np.minimum(starts, len(a) - 1)], 0)
    c1 = np.where(length > 1, a[np.minimum(starts + 1, len(a) - 1)], 32)
    c2 = np.where(length > 2, a[np.minimum(starts + 2, len(a) - 1)], 32)
    if (_WS[c0] & (length > 0)).any():
        return None                              # leading blanks: the line reader strips them
    is_v = (c0 == 118) & _WS[c1]
    is_vt = (c0 == 118) & (c1 == 116) & _WS[c2]
    is_vn = (c0 == 118) & (c1 == 110) & _WS[c2]
    is_f = (c0 == 102) & _WS[c1]
    # the faces beside the numbers: numpy lets go of the GIL in its loops, so two threads
    # share a machine's cores (1.4x on this one's two)
    with ThreadPoolExecutor(2) as pool:
        faces = pool.submit(_faces, data, lines, is_f)
        pos, uvs, nrm = (_numbers(data, lines, pick, head, width)
                         for pick, head, width in ((is_v, b"v", 3), (is_vt, b"vt", 2), (is_vn, b"vn", 3)))
        faces = faces.result()
    if pos is None or uvs is None or nrm is None or faces is None:
        return None
    sizes, corners, f_lines = faces
    # negative indices count back from the records before the face's line
    before = [np.concatenate([[0], np.cumsum(k)])[f_lines] for k in (is_v, is_vt, is_vn)]
    for col in range(3):
        neg = corners[:, col] < 0
        if neg.any():
            corners[neg, col] += np.repeat(before[col], sizes)[neg] + 1
    rec = ObjRecords(pos, uvs, nrm, corners, sizes, np.full(len(sizes), -1, np.int64),
                     np.zeros(len(sizes), np.int64), f_lines + 1)
    _controls(data, starts, ends, c0, f_lines, rec)
    return rec


# a face's corner formats: (values per corner, the separators inside a corner as gaps
# between its values' words, each a run of slashes of that length)
_FORMATS = {"v": (1, ()), "v/vt": (2, (1,)), "v//vn": (2, (2,)), "v/vt/vn": (3, (1, 1))}


def _faces(data: bytes, lines: _Lines, is_f: np.ndarray):
    """(corners per face, corners (C, 3), the faces' line indices) of the f lines with 3 or
    more corners, or None where they are not of one corner format."""
    if not is_f.any():
        return np.zeros(0, np.int64), np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    got = lines.block(data, is_f, b"f/")
    if got is None:
        return None
    text, plain, at = got
    b = np.frombuffer(plain, np.uint8)
    st, en = _tokens(b)
    n, n_slash, n_double = len(st), text.count(b"/"), text.count(b"//")
    kind = ("v" if n_slash == 0 else "v//vn" if n_double * 2 == n and n_slash == n
            else "v/vt" if n_slash * 2 == n else "v/vt/vn" if n_slash * 3 == n * 2 else None)
    if kind is None:
        return None
    width, gaps = _FORMATS[kind]
    count = np.diff(np.searchsorted(st, np.concatenate([at, [len(b)]])))
    if (count % width).any():
        return None
    # each corner's words joined by exactly its slashes, and corners apart by blanks alone
    orig = np.frombuffer(text, np.uint8)
    for g, gap in enumerate(gaps):
        end = en[g::width]
        if ((st[g + 1::width] - end) != gap).any() or (orig[end] != 47).any() or (orig[end + gap - 1] != 47).any():
            return None
    if width > 1 and len(en) and (orig[en[width - 1::width][:-1]] == 47).any():
        return None
    vals = _decimals(plain, b, st, en, integer=True)
    if vals is None:
        vals = _parse(plain, np.int64)
    if vals is None or len(vals) != n:
        return None
    corners_per = count // width
    keep = corners_per >= 3                          # (the line reader skips shorter faces too)
    v = vals.reshape(-1, width)
    if not keep.all():
        v = v[np.repeat(keep, corners_per)]
    corners = np.zeros((len(v), 3), np.int64)
    cols = {"v": (0,), "v/vt": (0, 1), "v//vn": (0, 2), "v/vt/vn": (0, 1, 2)}[kind]
    for k, col in enumerate(cols):
        corners[:, col] = v[:, k]
    return corners_per[keep].astype(np.int64), corners, np.flatnonzero(is_f)[keep]


def _controls(data: bytes, starts, ends, c0, f_lines, rec: ObjRecords) -> None:
    """usemtl, s and mtllib lines, one by one (they are few): each face's material and
    smoothing group is the last one set before its line."""
    groups: dict[bytes, int] = {}
    mtl_at, mtl_val, grp_at, grp_val = [], [], [], []
    for i in np.flatnonzero((c0 == ord("u")) | (c0 == ord("s")) | (c0 == ord("m"))):
        line = data[starts[i]: ends[i]].strip()
        head = line.split(None, 1)[0] if line else b""
        if head == b"usemtl":
            mtl_at.append(i)
            mtl_val.append(rec.mtl_names.setdefault(line[6:].strip(), len(rec.mtl_names)))
        elif head == b"s":
            arg = line[1:].strip()
            grp_at.append(i)
            grp_val.append(0 if arg in (b"off", b"0", b"") else groups.setdefault(arg, len(groups) + 1))
        elif head == b"mtllib":
            rec.libs.append(line[6:].strip().decode("utf-8", "replace"))
    for at, val, out in ((mtl_at, mtl_val, rec.face_mtl), (grp_at, grp_val, rec.face_group)):
        if at:
            k = np.searchsorted(np.asarray(at), f_lines, side="right") - 1
            out[k >= 0] = np.asarray(val, dtype=np.int64)[k[k >= 0]]
