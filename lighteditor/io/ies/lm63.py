"""IES LM-63 photometric files (issue 32's reader): a luminaire's candela per direction.

Read: the LM-63-1986 (no header line), -1991 (``IESNA91``), -1995 (``IESNA:LM-63-1995``),
-2002 (``IESNA:LM-63-2002``) and -2019 (``IES:LM-63-2019``) layouts; keyword lines
(``[TEST]``, ``[MANUFAC]``, ...) skipped; ``TILT=NONE``; ``TILT=INCLUDE``: its lamp-tilt table is
read and not applied (the luminaire is drawn at its rated orientation, said in ``notes``); a
tilt file name (``TILT=lamp.tlt``) is refused; then numbers over any lines, separated by
blanks or commas, CRLF or LF. Type C photometry only (types A and B refused). Every
malformed file is one ``IesError`` line naming the file and what is wrong: counts that
disagree, angles not increasing or outside type C's ranges, negative or non-finite values.
Files over :data:`MAX_BYTES` are refused.

Type C: vertical angle 0 is the nadir (the light's direction), 180 the zenith; horizontal
angles counter-clockwise seen from above the luminaire pointing down. The horizontal
symmetry follows the angles written, as LM-63 says: one angle (round), 0-90 (four
quadrants, mirrored), 0-180 (two halves, mirrored about the 0-180 plane), 90-270 (mirrored
about the 90-270 plane), 0-360 (full; a last angle below 360 wraps to 0).
:meth:`IesProfile.shape` interpolates bilinearly in vertical and horizontal angle over the
table as written (unevenly spaced angles too) and is 0 outside the vertical range."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["MAX_BYTES", "IesError", "IesProfile", "parse_ies", "read_ies"]

MAX_BYTES = 4 * 2**20        # a few MiB: the largest real files are some hundred KiB
_HEADERS = {"IESNA91": "LM-63-1991", "IESNA:LM-63-1995": "LM-63-1995", "IESNA:LM-63-2002": "LM-63-2002",
            "IES:LM-63-2019": "LM-63-2019", "IESNA:LM-63-2019": "LM-63-2019"}


class IesError(ValueError):
    """An IES file that cannot be read; the message names the file and what is wrong."""


@dataclass
class IesProfile:
    """A type C photometric table: ``candela[h, v]`` (the multiplier applied) at horizontal
    angle ``horizontal[h]`` and vertical angle ``vertical[v]``, degrees."""

    vertical: np.ndarray
    horizontal: np.ndarray
    candela: np.ndarray
    version: str = "LM-63-1986"
    keywords: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    source: str = ""             # the file it was read from (absolute), "" for text parsed

    def __deepcopy__(self, memo) -> IesProfile:
        return self          # read once, never changed: a preset's copies share it

    @property
    def symmetry(self) -> str:
        """"round", "quadrant", "bilateral" (0-180), "bilateral-90" (90-270) or "full"."""
        h = self.horizontal
        if len(h) == 1:
            return "round"
        if h[0] == 90.0 and h[-1] == 270.0:
            return "bilateral-90"
        if h[-1] == 90.0:
            return "quadrant"
        if h[-1] == 180.0:
            return "bilateral"
        return "full"

    @property
    def peak(self) -> float:
        """The largest candela value."""
        return float(self.candela.max())

    def fold(self, phi) -> np.ndarray:
        """Horizontal angles (degrees, any) into the table's range by its symmetry."""
        p = np.mod(np.asarray(phi, dtype=np.float64), 360.0)
        s = self.symmetry
        if s == "round":
            return np.zeros_like(p)
        if s in ("quadrant", "bilateral"):
            p = np.where(p > 180.0, 360.0 - p, p)
            if s == "quadrant":
                p = np.where(p > 90.0, 180.0 - p, p)
            return p
        if s == "bilateral-90":
            p = np.where(p < 90.0, 180.0 - p, p)
            return np.where(p > 270.0, 540.0 - p, p)
        return p

    def shape(self, theta, phi) -> np.ndarray:
        """The profile at vertical angle ``theta`` and horizontal angle ``phi`` (degrees,
        broadcast), divided by its peak: in [0, 1], 0 outside the vertical range."""
        theta = np.asarray(theta, dtype=np.float64)
        phi = self.fold(phi)
        table = self.candela / max(self.peak, 1e-300)
        hs = self.horizontal
        if self.symmetry == "full" and hs[-1] < 360.0:        # wrap the last plane to the first
            hs = np.append(hs, hs[0] + 360.0)
            table = np.vstack([table, table[:1]])
        vs = self.vertical
        inside = (theta >= vs[0]) & (theta <= vs[-1])
        t = np.clip(theta, vs[0], vs[-1])
        i = np.clip(np.searchsorted(vs, t, side="right") - 1, 0, max(len(vs) - 2, 0))
        if len(vs) > 1:
            a = (t - vs[i]) / (vs[i + 1] - vs[i])
            i1 = i + 1
        else:
            a, i1 = np.zeros_like(t), i
        if len(hs) > 1:
            p = np.clip(phi, hs[0], hs[-1])
            j = np.clip(np.searchsorted(hs, p, side="right") - 1, 0, len(hs) - 2)
            b = (p - hs[j]) / (hs[j + 1] - hs[j])
            j1 = j + 1
        else:
            j = j1 = np.zeros_like(i)
            b = np.zeros_like(t)
        row0 = table[j, i] * (1 - a) + table[j, i1] * a
        row1 = table[j1, i] * (1 - a) + table[j1, i1] * a
        return np.where(inside, row0 * (1 - b) + row1 * b, 0.0)

    def lumens(self) -> float:
        """The luminous flux the table describes: its candela over the sphere (the symmetry
        unfolded, 0 outside its vertical range), integrated on a fine grid of the interpolated
        profile (1/8 degree)."""
        th = np.linspace(self.vertical[0], self.vertical[-1], 1 + 8 * max(int(self.vertical[-1] - self.vertical[0]), 1))
        ph = np.linspace(0.0, 360.0, 2881)
        T, P = np.meshgrid(th, ph, indexing="ij")
        f = self.shape(T, P) * self.peak * np.sin(np.radians(T))
        trapezoid = getattr(np, "trapezoid", None) or np.trapz     # (numpy 1.x: trapz)
        inner = trapezoid(f, np.radians(ph), axis=1)
        return float(trapezoid(inner, np.radians(th)))


def read_ies(path: str | Path) -> IesProfile:
    """The file's profile; IesError naming the file where it cannot be read."""
    p = Path(path)
    try:
        if not p.is_file():
            raise IesError(f"{p}: no such file" if not p.exists() else f"{p}: not a file")
        if p.stat().st_size > MAX_BYTES:
            raise IesError(f"{p}: larger than {MAX_BYTES // 2**20} MiB: not an IES file")
        data = p.read_bytes()
    except OSError as e:
        raise IesError(f"{p}: {e.strerror or e}") from None
    profile = parse_ies(data, str(p))
    profile.source = str(p.resolve())
    return profile


def parse_ies(data: bytes | str, name: str = "<ies>") -> IesProfile:
    """Parse LM-63 text (see the module); IesError names ``name``."""
    if isinstance(data, bytes):
        if len(data) > MAX_BYTES:
            raise IesError(f"{name}: larger than {MAX_BYTES // 2**20} MiB: not an IES file")
        if b"\x00" in data:
            raise IesError(f"{name}: not an IES file (it contains NUL bytes)")
        text = data.decode("latin-1")
    else:
        text = data
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    k = 0
    version = "LM-63-1986"
    if lines and lines[0].strip().upper() in _HEADERS:
        version = _HEADERS[lines[0].strip().upper()]
        k = 1
    keywords: dict[str, str] = {}
    notes: list[str] = []
    while k < len(lines) and not lines[k].strip().upper().startswith("TILT"):
        m = re.match(r"\s*\[([^\]]+)\]\s*(.*)", lines[k])
        if m:
            keywords[m.group(1).strip().upper()] = m.group(2).strip()
        k += 1
    if k == len(lines):
        raise IesError(f"{name}: no TILT= line: not an IES LM-63 file")
    tilt = lines[k].split("=", 1)[1].strip() if "=" in lines[k] else ""
    numbers = _numbers(" ".join(lines[k + 1:]), name)
    pos = 0
    if tilt.upper() == "INCLUDE":
        if len(numbers) < 2:
            raise IesError(f"{name}: TILT=INCLUDE: the tilt table is cut short")
        pairs = _count(numbers[1], name, "TILT=INCLUDE: the number of tilt angles")
        pos = 2 + 2 * pairs
        notes.append("TILT=INCLUDE: the lamp-tilt table is read and not applied "
                     "(the luminaire is drawn at its rated orientation)")
    elif tilt.upper() != "NONE":
        raise IesError(f"{name}: TILT={tilt}: tilt tables in another file are not read "
                       "(only TILT=NONE or TILT=INCLUDE)")
    head = numbers[pos:pos + 13]
    if len(head) < 13:
        raise IesError(f"{name}: cut short: the 13 numbers after TILT= are not all there")
    # lamps, lumens per lamp, multiplier, counts, type, units, width, length, height, ballast, -, watts
    multiplier, nv, nh, ptype = head[2:6]
    nv = _count(nv, name, "the number of vertical angles")
    nh = _count(nh, name, "the number of horizontal angles")
    if ptype != 1:
        kind = {2: "B", 3: "A"}.get(int(ptype) if float(ptype).is_integer() else -1)
        raise IesError(f"{name}: photometric type {kind or _g(ptype)}: only type C (1) is read"
                       + (" (types A and B are for floodlights and vehicle lamps)" if kind else ""))
    if not (math.isfinite(multiplier) and multiplier > 0):
        raise IesError(f"{name}: the candela multiplier must be a number > 0, not {_g(multiplier)}")
    rest = numbers[pos + 13:]
    want = nv + nh + nv * nh
    if len(rest) < want:
        raise IesError(f"{name}: {nv} vertical and {nh} horizontal angles need {want} numbers after "
                       f"the header, the file has {len(rest)}")
    if len(rest) > want:
        notes.append(f"{len(rest) - want} numbers after the candela table ignored")
    vertical = np.asarray(rest[:nv], dtype=np.float64)
    horizontal = np.asarray(rest[nv:nv + nh], dtype=np.float64)
    candela = np.asarray(rest[nv + nh:want], dtype=np.float64).reshape(nh, nv)
    for label, a in (("vertical", vertical), ("horizontal", horizontal)):
        if len(a) > 1 and not np.all(np.diff(a) > 0):
            bad = int(np.flatnonzero(np.diff(a) <= 0)[0])
            raise IesError(f"{name}: {label} angles must increase: {_g(a[bad])} then {_g(a[bad + 1])}")
    if not ((vertical[0] == 0 and vertical[-1] in (90, 180)) or (vertical[0] == 90 and vertical[-1] == 180)
            or (nv == 1 and vertical[0] in (0, 90, 180))):
        raise IesError(f"{name}: type C vertical angles run 0-90, 0-180 or 90-180, not "
                       f"{_g(vertical[0])}-{_g(vertical[-1])}")
    if nh > 1 and not ((horizontal[0] == 0 and horizontal[-1] in (90, 180) or horizontal[0] == 0
                        and 180 < horizontal[-1] <= 360) or (horizontal[0] == 90 and horizontal[-1] == 270)):
        raise IesError(f"{name}: type C horizontal angles run 0-90, 0-180, 0-360 or 90-270, not "
                       f"{_g(horizontal[0])}-{_g(horizontal[-1])}")
    if nh == 1 and horizontal[0] not in (0, 90, 180, 270, 360):
        notes.append(f"one horizontal angle ({_g(horizontal[0])}): taken as round")
    if (candela < 0).any():
        h, v = (int(x) for x in np.argwhere(candela < 0)[0])
        raise IesError(f"{name}: candela must be >= 0: {_g(candela[h, v])} at vertical {_g(vertical[v])}, "
                       f"horizontal {_g(horizontal[h])}")
    candela = candela * multiplier
    if not candela.max() > 0:
        raise IesError(f"{name}: every candela value is 0: the luminaire sends no light")
    return IesProfile(vertical, horizontal, candela, version, keywords, notes)


def _numbers(text: str, name: str) -> list[float]:
    out = []
    for tok in re.split(r"[\s,]+", text.strip()):
        if not tok:
            continue
        try:
            v = float(tok)
        except ValueError:
            raise IesError(f"{name}: {tok[:20]!r} is not a number") from None
        if not math.isfinite(v):
            raise IesError(f"{name}: {tok[:20]!r}: numbers must be finite")
        out.append(v)
    return out


def _count(v: float, name: str, what: str) -> int:
    if not (float(v).is_integer() and 1 <= v <= 100_000):
        raise IesError(f"{name}: {what} must be a whole number from 1, not {_g(v)}")
    return int(v)


def _g(v) -> str:
    return f"{float(v):g}"
