"""An OBJ file's records read at numpy speed: the whole file as bytes, its lines found and
classified at once, the numbers of every ``v``, ``vt`` and ``vn`` line parsed in one call,
and every ``f`` line's corners in one more (slashes read as spaces where the file writes one
corner format throughout); ``usemtl``, ``s`` and ``mtllib`` lines (few) one by one.

``scan`` returns None for what it does not take (a backslash continuing a line, bare CR line
ends, leading blanks, a line of another number of values, faces of mixed corner formats,
anything that is not a number): io/obj_mesh.py then reads the file line by line, with its
messages. Where both read a file, they give the same records (tests/test_obj_scan.py)."""

from __future__ import annotations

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
        self._tokens = None

    def per_line(self, flags: np.ndarray) -> np.ndarray:
        """The number of ``flags`` (a bool per byte) on each line: where the flagged bytes
        fall among the lines' starts (one pass and a sorted search)."""
        at = np.flatnonzero(flags)
        return np.diff(np.searchsorted(at, np.concatenate([self.starts, [len(self.a)]])))

    def tokens(self) -> np.ndarray:
        """Blank-separated words on each line."""
        if self._tokens is None:
            ws = _WS[self.a]
            self._tokens = self.per_line(~ws & np.concatenate([[True], ws[:-1]]))
        return self._tokens

    def text(self, pick: np.ndarray, head: int, b: np.ndarray | None = None) -> bytes:
        """The bytes of the picked lines (bool per line) after their first ``head`` bytes,
        each line's end kept as a blank: the numbers they hold, blank-separated."""
        b = self.a.copy() if b is None else b
        first = self.starts[pick]
        for k in range(head):
            b[first + k] = 32
        keep = np.repeat(pick, self.nexts - self.starts)
        return b[keep].tobytes() + b" "


def _numbers(lines: _Lines, pick: np.ndarray, head: int, width: int) -> np.ndarray | None:
    """The numbers of the picked lines after their head: (lines, width) float64, or None
    when a line holds another number of values or something that is not a number."""
    n = int(pick.sum())
    if n == 0:
        return np.zeros((0, width))
    if np.any(lines.ends[pick] - lines.starts[pick] < head + 1) or np.any(lines.tokens()[pick] != width + 1):
        return None                               # too short, or another count of values
    vals = _parse(lines.text(pick, head), np.float64)
    if vals is None or len(vals) != n * width:
        return None
    return vals.reshape(n, width)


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
    if b"\\\n" in data or b"\\\r" in data or data.count(b"\r") != data.count(b"\r\n"):
        return None
    a = np.frombuffer(data, np.uint8)
    if not len(a):
        return None
    lines = _Lines(a)
    starts, ends = lines.starts, lines.ends
    length = ends - starts
    pad = np.concatenate([a, np.zeros(3, np.uint8)])
    c0 = np.where(length > 0, pad[starts], 0)
    c1 = np.where(length > 1, pad[starts + 1], 32)
    c2 = np.where(length > 2, pad[starts + 2], 32)
    if (_WS[c0] & (length > 0)).any():
        return None                              # leading blanks: the line reader strips them
    is_v = (c0 == 118) & _WS[c1]
    is_vt = (c0 == 118) & (c1 == 116) & _WS[c2]
    is_vn = (c0 == 118) & (c1 == 110) & _WS[c2]
    is_f = (c0 == 102) & _WS[c1]
    pos = _numbers(lines, is_v, 1, 3)
    uvs = _numbers(lines, is_vt, 2, 2)
    nrm = _numbers(lines, is_vn, 2, 3)
    if pos is None or uvs is None or nrm is None:
        return None
    faces = _faces(lines, is_f)
    if faces is None:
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


def _faces(lines: _Lines, is_f: np.ndarray):
    """(corners per face, corners (C, 3), the faces' line indices) of the f lines with 3 or
    more corners, or None where they are not of one corner format."""
    tokens = lines.tokens() - 1                    # (the 'f')
    keep = is_f & (tokens >= 3)                   # (the line reader skips shorter faces too)
    f_lines = np.flatnonzero(keep)
    if not len(f_lines):
        return np.zeros(0, np.int64), np.zeros((0, 3), np.int64), f_lines
    a = lines.a
    slash = a == 47
    slashes = lines.per_line(slash)[keep]
    doubles = lines.per_line(slash & np.concatenate([slash[1:], [False]]))[keep]
    tokens = tokens[keep]
    formats = {(0, 0): "v", (1, 0): "v/vt", (2, 1): "v//vn", (2, 0): "v/vt/vn"}
    kinds = [formats[k] for k in formats if ((slashes == k[0] * tokens) & (doubles == k[1] * tokens)).all()]
    if len(kinds) != 1:
        return None
    kind = kinds[0]
    b = a.copy()
    b[slash] = 32
    width = {"v": 1, "v/vt": 2, "v//vn": 2, "v/vt/vn": 3}[kind]
    vals = _parse(lines.text(keep, 1, b), np.int64)
    if vals is None or len(vals) != int(tokens.sum()) * width:
        return None
    v = vals.reshape(-1, width)
    corners = np.zeros((len(v), 3), np.int64)
    corners[:, 0] = v[:, 0]
    if kind == "v/vt":
        corners[:, 1] = v[:, 1]
    elif kind == "v//vn":
        corners[:, 2] = v[:, 1]
    elif kind == "v/vt/vn":
        corners[:, 1], corners[:, 2] = v[:, 1], v[:, 2]
    return tokens.astype(np.int64), corners, f_lines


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
