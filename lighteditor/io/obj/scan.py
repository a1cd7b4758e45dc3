"""An OBJ file's records read at numpy speed: the whole file as bytes, its lines found and
classified at once, then each kind's lines (``v``, ``vt``, ``vn``, ``f``) as runs of one
text, their numbers read by a vectorised decimal reader (numpy's parser where a number is
beyond it); ``usemtl``, ``s`` and ``mtllib`` lines (few) one by one. The faces are read in
two halves beside the numbers, in threads (numpy lets go of the GIL in its loops).

``scan`` returns None for what it does not take (a backslash continuing a line, bare CR line
ends, leading blanks, fewer values than a line needs, faces of mixed corner formats,
anything that is not a number): io/obj/mesh.py then reads the file line by line, with its
messages. Where both read a file, they give the same records (tests/test_obj_scan.py)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

__all__ = ["ObjRecords", "scan"]

_SPLIT = 100_000                                     # faces below which one thread reads them all
_RUNS = 64                                           # runs of a kind read in place; more are gathered
_WS = np.zeros(256, bool)
_WS[[9, 10, 11, 12, 13, 32]] = True
# the text the numbers are read from: digits, '.', '-', space, tab, CR, LF as they are,
# '/' a separator of its own (31), the letters of the heads (v, t, n, f) 2 (a separator
# too: that they stand at the lines' starts alone is counted), an exponent's 'e', 'E' and
# '+' as they are (numbers the decimal reader leaves to numpy's parser), every other byte 1
# (a line holding one is not taken)
_TABLE = bytearray([1] * 256)
for _c in b"0123456789.-eE+ \t\r\n":
    _TABLE[_c] = _c
_TABLE[47] = 31
for _c in b"vtnf":
    _TABLE[_c] = 2
_TABLE = bytes(_TABLE)


@dataclass
class ObjRecords:
    """What obj/mesh.obj_parts builds its meshes from."""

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


class _Text:
    """The file's lines (where each starts and ends, CR LF's CR excluded) and the text the
    numbers are read from: the file through ``_TABLE`` (read-only; no copy of it made)."""

    def __init__(self, data: bytes) -> None:
        a = np.frombuffer(data, np.uint8)
        nl = np.flatnonzero(a == 10)
        self.starts = np.concatenate([[0], nl + 1])
        ends = np.concatenate([nl, [len(a)]])
        self.ends = np.where((ends > self.starts) & (a[np.maximum(ends - 1, 0)] == 13), ends - 1, ends)
        self.nexts = np.concatenate([nl + 1, [len(a)]])        # where the next line starts
        self.a = a
        self.w = data.translate(_TABLE)
        self.b = np.frombuffer(self.w, np.uint8)

    def spans(self, pick: np.ndarray, head: int):
        """The picked lines (bool per line, not none) as (text, [(lo, hi), ...], line
        starts): runs of consecutive lines in place in the text, or, where there are many
        runs, the lines gathered into a text of their own (a file writes its kinds in runs).
        None where a line holds other bytes than digits, '.', '-', '/', blanks and its head
        (``head`` letters, which the text holds as 2: a separator)."""
        idx = np.flatnonzero(pick)
        brk = np.flatnonzero(np.diff(idx) != 1) + 1
        first, last = idx[np.concatenate([[0], brk])], idx[np.concatenate([brk - 1, [len(idx) - 1]])]
        if len(first) <= _RUNS:
            w, spans, at = self.w, list(zip(self.starts[first].tolist(), self.nexts[last].tolist())), self.starts[idx]
        else:
            size = (self.nexts - self.starts)[idx]
            w = self.b[np.repeat(pick, self.nexts - self.starts)].tobytes()
            spans, at = [(0, len(w))], np.concatenate([[0], np.cumsum(size)[:-1]])
        if any(w.find(b"\x01", lo, hi) >= 0 for lo, hi in spans) or _count(w, spans, b"\x02") != head * len(idx):
            return None
        if head > 1 and _count(w, spans, b"\x02" * head) != len(idx):
            return None                              # (the heads' letters together, at each line's start)
        return w, spans, at


def _words(w: bytes, spans) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bytes of ``w`` and (starts, ends) of the blank-separated words within ``spans``,
    as positions in ``w``."""
    b = np.frombuffer(w, np.uint8)
    st, en = [], []
    for lo, hi in spans:
        ws = b[lo:hi] <= 32
        edge = np.flatnonzero(ws[1:] != ws[:-1]) + (lo + 1)
        if len(ws) and not ws[0]:
            edge = np.concatenate([[lo], edge])
        if len(edge) % 2:
            edge = np.concatenate([edge, [hi]])
        st.append(edge[0::2])
        en.append(edge[1::2])
    return b, np.concatenate(st), np.concatenate(en)


def _count(w: bytes, spans, sub: bytes) -> int:
    return sum(w.count(sub, lo, hi) for lo, hi in spans)


_BLANKS = bytes(32 if c in (2, 31) else c for c in range(256))


def _plain(w: bytes, spans) -> bytes:
    """The spans' text with heads and slashes as blanks: numpy's parser's input."""
    return b"".join(w[lo:hi] for lo, hi in spans).translate(_BLANKS)


def _exponents(w: bytes, spans) -> bool:
    """Whether the spans hold an 'e', 'E' or '+' (``5.16e-05``: numpy's parser's numbers)."""
    return any(w.find(c, lo, hi) >= 0 for lo, hi in spans for c in (b"e", b"E", b"+"))


def _dots(b: np.ndarray, w: bytes, spans) -> np.ndarray:
    """Where the '.' within ``spans`` are."""
    return np.concatenate([np.flatnonzero(b[lo:hi] == 46) + lo if w.find(b".", lo, hi) >= 0
                           else np.zeros(0, np.int64) for lo, hi in spans])


_P10 = 10.0 ** np.arange(23)
_U = np.uint64
# the bytes of a word that a right-aligned 8-byte window keeps, by the word's length
_KEEP = np.array([(~((1 << (8 * (8 - k))) - 1)) & (2**64 - 1) if k < 8 else 2**64 - 1 for k in range(9)],
                 dtype=np.uint64)


def _eight(b: np.ndarray, end: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The decimal digits that end at ``end`` (exclusive) in ``b`` (8 bytes at least), ``size``
    (0 to 8) of them, as uint64: the 8 bytes up to ``end`` read as one little-endian word,
    the bytes before the digits masked off, then summed pairwise by three multiplications
    (the SWAR conversion of simdjson and Lemire's fast_float)."""
    view = np.ndarray((len(b) - 7,), np.uint64, b, 0, (1,))
    at = end - 8
    early = at < 0                                   # (the file's first bytes: the first 8 read, shifted)
    np.maximum(at, 0, out=at)
    v = view[at]
    if early.any():
        v[early] <<= _U(8) * (_U(8) - end[early].astype(np.uint64))
    v &= _KEEP[size]                                 # (in place: fresh pages cost here)
    hi = v >> _U(8)
    v &= _U(0x0F0F0F0F0F0F0F0F)
    hi &= _U(0x0F0F0F0F0F0F0F0F)
    v *= _U(10)
    v += hi                                          # pairs of digits in each 16 bits' low byte
    hi = v >> _U(16)
    v &= _U(0x00FF00FF00FF00FF)
    hi &= _U(0x00FF00FF00FF00FF)
    v *= _U(100)
    v += hi                                          # fours in each 32 bits' low 16
    hi = v >> _U(32)
    v &= _U(0x0000FFFF0000FFFF)
    hi &= _U(0x0000FFFF)
    v *= _U(10000)
    v += hi
    v &= _U(0xFFFFFFFF)
    return v


def _decimals(b: np.ndarray, st: np.ndarray, en: np.ndarray, signs: int, dots: np.ndarray,
              integer: bool = False) -> np.ndarray | None:
    """The words (st, en) of ``b`` (digits, '.', '-' and blanks alone) as float64 (int64
    where ``integer``) where every one is a plain decimal (``-12``, ``0.125``, ``-.5``,
    ``3.``) of at most 8 digits before its dot, 8 after and 15 in all, else None (numpy's
    parser's, then). ``signs``: how many '-' the words' text holds; ``dots``: where its
    '.' are (sorted).

    Exact: a word's digits read as one integer below 10**15 (a uint64), over a power of
    ten up to 10**8: one correctly rounded division of two exact float64s, which is what
    strtod gives (Clinger's fast path)."""
    n = len(st)
    if n == 0:
        return np.zeros(0, np.int64 if integer else np.float64)
    if len(b) < 8:
        return None
    neg = b[st] == 45 if signs else np.zeros(n, bool)
    s0 = st + neg if signs else st
    if signs != int(np.count_nonzero(neg)):
        return None                                  # a sign that does not start a word
    if integer and len(dots):
        return None
    whole_end, frac = en, None
    if len(dots):
        at = dots
        if len(at) == n and ((at >= s0) & (at < en)).all():
            has, d = np.ones(n, bool), at            # a dot in every word (the usual %f)
        else:
            d = at[np.minimum(np.searchsorted(at, s0), len(at) - 1)]
            has = (d < en) & (d >= s0)
            if int(has.sum()) != len(at):
                return None                          # two dots in one word, or one outside them
        whole_end = np.where(has, d, en)
        frac = np.where(has, en - d - 1, 0)
    whole = whole_end - s0
    if frac is not None:
        digits = whole + frac
        if digits.min() < 1 or whole.max() > 8 or frac.max() > 8 or digits.max() > 15:
            return None                              # no digit, or more than the fast path takes
    elif whole.min() < 1 or whole.max() > 8:
        return None
    m = _eight(b, whole_end, whole)
    if frac is not None:
        m = m * (10 ** np.arange(9)).astype(np.uint64)[frac] + _eight(b, en, frac)
    out = m.astype(np.int64 if integer else np.float64)
    if frac is not None:
        out /= _P10[frac]
    if signs:
        np.negative(out, out=out, where=neg)
    return out


def _numbers(text: _Text, pick: np.ndarray, head: int, width: int) -> np.ndarray | None:
    """The first ``width`` numbers of each picked line after its head: (lines, width)
    float64, or None when a line holds fewer, or something that is not a number (the line
    reader, like this, ignores what follows: ``w``, vertex colours)."""
    n = int(pick.sum())
    if n == 0:
        return np.zeros((0, width))
    got = text.spans(pick, head)
    if got is None:
        return None
    w, spans, at = got
    if _count(w, spans, b"\x1f"):
        return None                                  # a slash
    b, st, en = _words(w, spans)
    count = np.diff(np.searchsorted(st, np.concatenate([at, [spans[-1][1]]])))
    if count.min() < width:
        return None
    vals = None if _exponents(w, spans) else _decimals(b, st, en, _count(w, spans, b"-"), _dots(b, w, spans))
    if vals is None:                                 # longer numbers: numpy's own parser
        vals = _parse(_plain(w, spans), np.float64)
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
    if not data:
        return None
    text = _Text(data)
    a, starts, ends = text.a, text.starts, text.ends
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
    f_at = np.flatnonzero(is_f)
    halves = [is_f]
    if len(f_at) > 2 * _SPLIT:
        halves = [is_f.copy(), is_f.copy()]
        halves[0][f_at[len(f_at) // 2]:] = False
        halves[1][: f_at[len(f_at) // 2]] = False
    with ThreadPoolExecutor(2) as pool:
        jobs = [pool.submit(_faces, text, pick) for pick in halves]
        pos, uvs, nrm = (_numbers(text, pick, head, width)
                         for pick, head, width in ((is_v, 1, 3), (is_vt, 2, 2), (is_vn, 2, 3)))
        faces = [job.result() for job in jobs]
    if pos is None or uvs is None or nrm is None or any(f is None for f in faces):
        return None
    if len({f[3] for f in faces if len(f[0])}) > 1:
        return None                                  # two corner formats: the line reader's
    sizes, corners, f_lines = (np.concatenate([f[k] for f in faces]) for k in range(3))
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


def _faces(text: _Text, is_f: np.ndarray):
    """(corners per face, corners (C, 3), the faces' line indices, their corner format) of
    the f lines with 3 or more corners, or None where they are not of one corner format."""
    if not is_f.any():
        return np.zeros(0, np.int64), np.zeros((0, 3), np.int64), np.zeros(0, np.int64), None
    got = text.spans(is_f, 1)
    if got is None:
        return None
    w, spans, at = got
    b, st, en = _words(w, spans)
    n, n_slash = len(st), _count(w, spans, b"\x1f")
    kind = ("v" if n_slash == 0 else "v//vn" if n_slash == n else "v/vt" if n_slash * 2 == n
            else "v/vt/vn" if n_slash * 3 == n * 2 else None)
    if kind is None:
        return None
    width, gaps = _FORMATS[kind]
    count = np.diff(np.searchsorted(st, np.concatenate([at, [spans[-1][1]]])))
    if (count % width).any():
        return None
    # each corner's words joined by exactly its slashes (every slash there is: their count
    # is the corners' own), so the corners are apart by blanks alone
    for g, gap in enumerate(gaps):
        end = en[g::width]
        if ((st[g + 1::width] - end) != gap).any() or (b[end] != 31).any() or (b[end + gap - 1] != 31).any():
            return None
    vals = None if _exponents(w, spans) else _decimals(b, st, en, _count(w, spans, b"-"), _dots(b, w, spans),
                                                       integer=True)
    if vals is None:
        vals = _parse(_plain(w, spans), np.int64)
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
    return corners_per[keep].astype(np.int64), corners, np.flatnonzero(is_f)[keep], kind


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
