"""The IES LM-63 reader (issue 32, its first part): every header version, keywords, TILT,
numbers over lines with CRLF and commas, the symmetries, bilinear interpolation over
unevenly spaced angles checked against values worked out by hand, the flux, and one
line naming the file for each malformed case."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lighteditor.io.ies.lm63 import MAX_BYTES, IesError, parse_ies, read_ies


def ies(vertical, horizontal, candela, header="IESNA:LM-63-2002", tilt="TILT=NONE", multiplier=1.0,
        ptype=1, sep=" ", newline="\n", extra_keywords=()) -> str:
    nv, nh = len(vertical), len(horizontal)
    lines = ([header] if header else []) + ["[TEST] 123", "[MANUFAC] lighteditor tests", *extra_keywords, tilt]
    lines.append(sep.join(str(x) for x in (1, -1, multiplier, nv, nh, ptype, 1, 0.1, 0.1, 0.0)))
    lines.append(sep.join(str(x) for x in (1.0, 1.0, 20.0)))
    lines.append(sep.join(str(v) for v in vertical))
    lines.append(sep.join(str(h) for h in horizontal))
    values = [str(c) for c in np.asarray(candela, dtype=object).reshape(-1)]
    for k in range(0, len(values), 3):              # values over several lines, as writers wrap them
        lines.append(sep.join(values[k:k + 3]))
    return newline.join(lines) + newline


V = [0.0, 10.0, 30.0, 90.0]                       # unevenly spaced


@pytest.mark.parametrize("header,version", [
    ("", "LM-63-1986"), ("IESNA91", "LM-63-1991"), ("IESNA:LM-63-1995", "LM-63-1995"),
    ("IESNA:LM-63-2002", "LM-63-2002"), ("IES:LM-63-2019", "LM-63-2019")])
def test_every_header_version(header, version):
    p = parse_ies(ies(V, [0.0], [100, 80, 40, 0], header=header), "x.ies")
    assert p.version == version and p.keywords["MANUFAC"] == "lighteditor tests"
    assert p.symmetry == "round" and p.peak == 100.0


@pytest.mark.parametrize("sep,newline", [(" ", "\r\n"), (",", "\n"), (", ", "\r\n"), ("\t", "\n")])
def test_numbers_over_lines_with_crlf_and_commas(sep, newline):
    p = parse_ies(ies(V, [0.0, 90.0], [[100, 80, 40, 0], [50, 40, 20, 0]], sep=sep, newline=newline), "x.ies")
    assert p.candela.tolist() == [[100, 80, 40, 0], [50, 40, 20, 0]]


def test_bilinear_over_uneven_angles_by_hand():
    # quadrant symmetry: planes at 0 and 90
    p = parse_ies(ies(V, [0.0, 90.0], [[100, 80, 40, 0], [50, 40, 20, 0]], multiplier=2.0), "x.ies")
    assert p.symmetry == "quadrant" and p.peak == 200.0
    # theta 20 lies halfway from 10 to 30: plane 0: (80 + 40) / 2 = 60, plane 90: 30; phi 30 is a third
    # of the way to 90: 60 + (30 - 60) / 3 = 50 of a peak of 100 (before the multiplier)
    assert p.shape(20.0, 30.0) == pytest.approx(0.5)
    assert p.shape(5.0, 0.0) == pytest.approx(0.9)                 # halfway from 100 to 80
    # the quadrants mirror: 180 - 30, 180 + 30, 360 - 30 and -30 are all 30
    for phi in (150.0, 210.0, 330.0, -30.0, 390.0):
        assert p.shape(20.0, phi) == pytest.approx(0.5)
    assert p.shape(95.0, 0.0) == 0.0 and p.shape(-1.0, 0.0) == 0.0   # outside the vertical range


def test_the_symmetries():
    bi = parse_ies(ies([0.0, 90.0], [0.0, 90.0, 180.0], [[1, 1], [2, 2], [4, 4]]), "b.ies")
    assert bi.symmetry == "bilateral"
    assert bi.shape(45.0, 270.0) == pytest.approx(0.5) and bi.shape(45.0, 135.0) == pytest.approx(0.75)
    full = parse_ies(ies([0.0, 90.0], [0.0, 120.0, 240.0], [[1, 1], [2, 2], [4, 4]]), "f.ies")
    assert full.symmetry == "full"
    assert full.shape(45.0, 300.0) == pytest.approx((4 + (1 - 4) * 0.5) / 4)       # wraps 240 -> 360 = 0
    b90 = parse_ies(ies([0.0, 90.0], [90.0, 180.0, 270.0], [[1, 1], [2, 2], [4, 4]]), "c.ies")
    assert b90.symmetry == "bilateral-90"
    assert b90.shape(45.0, 0.0) == pytest.approx(0.5) and b90.shape(45.0, 45.0) == b90.shape(45.0, 135.0)


def test_an_isotropic_table_sends_four_pi_times_its_candela():
    p = parse_ies(ies([0.0, 45.0, 90.0, 135.0, 180.0], [0.0], [100] * 5), "iso.ies")
    assert p.lumens() == pytest.approx(4 * math.pi * 100, rel=1e-5)
    half = parse_ies(ies([0.0, 90.0], [0.0], [100, 100]), "half.ies")     # the lower half only
    assert half.lumens() == pytest.approx(2 * math.pi * 100, rel=1e-5)


def test_tilt_include_is_read_and_not_applied_and_a_tilt_file_is_refused():
    text = ies(V, [0.0], [100, 80, 40, 0], tilt="TILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.9 0.8")
    p = parse_ies(text, "t.ies")
    assert p.candela.tolist() == [[100, 80, 40, 0]] and "not applied" in p.notes[0]
    with pytest.raises(IesError, match=r"^t\.ies: TILT=lamp\.tlt: tilt tables in another file are not read"):
        parse_ies(ies(V, [0.0], [100, 80, 40, 0], tilt="TILT=lamp.tlt"), "t.ies")


@pytest.mark.parametrize("kwargs,message", [
    (dict(ptype=2), "photometric type B: only type C"),
    (dict(ptype=3), "photometric type A: only type C"),
    (dict(multiplier=0.0), "the candela multiplier must be a number > 0"),
])
def test_types_a_and_b_and_a_zero_multiplier(kwargs, message):
    with pytest.raises(IesError, match=f"^bad.ies: {message}"):
        parse_ies(ies(V, [0.0], [100, 80, 40, 0], **kwargs), "bad.ies")


@pytest.mark.parametrize("text,message", [
    ("just words\n", "no TILT= line"),
    (ies(V, [0.0], [100, 80, 40]), "need 9 numbers after the header, the file has 8"),
    (ies([0.0, 30.0, 10.0, 90.0], [0.0], [1, 1, 1, 1]), "vertical angles must increase: 30 then 10"),
    (ies(V, [0.0, 90.0, 45.0], [[1] * 4] * 3), "horizontal angles must increase: 90 then 45"),
    (ies([5.0, 10.0, 30.0, 90.0], [0.0], [1, 1, 1, 1]), "vertical angles run 0-90, 0-180 or 90-180"),
    (ies(V, [0.0], [100, -1, 40, 0]), "candela must be >= 0: -1 at vertical 10"),
    (ies(V, [0.0], [100, "nan", 40, 0]), "'nan': numbers must be finite"),
    (ies(V, [0.0], [100, "x1", 40, 0]), "'x1' is not a number"),
    (ies(V, [0.0], [0, 0, 0, 0]), "every candela value is 0"),
    ("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 4\n", "cut short: the 13 numbers after TILT="),
])
def test_every_malformed_file_is_one_line_naming_it(text, message):
    with pytest.raises(IesError) as e:
        parse_ies(text, "bad.ies")
    assert str(e.value).startswith("bad.ies: ") and message in str(e.value) and "\n" not in str(e.value)


def test_files_too_large_binary_or_missing(tmp_path):
    big = tmp_path / "big.ies"
    big.write_bytes(b"IESNA:LM-63-2002\n" + b" " * (MAX_BYTES + 1))
    with pytest.raises(IesError, match="big.ies: larger than 4 MiB"):
        read_ies(big)
    nul = tmp_path / "nul.ies"
    nul.write_bytes(b"\x00\x01")
    with pytest.raises(IesError, match="contains NUL bytes"):
        read_ies(nul)
    with pytest.raises(IesError, match="gone.ies: no such file"):
        read_ies(tmp_path / "gone.ies")
    ok = tmp_path / "ok.ies"
    ok.write_text(ies(V, [0.0], [100, 80, 40, 0]))
    assert read_ies(ok).peak == 100.0


SHIPPED = {"downlight.ies": "round", "narrow_spot.ies": "round", "wide_flood.ies": "round",
           "batwing.ies": "quadrant", "wall_washer.ies": "bilateral"}


def test_the_shipped_profiles_are_what_their_script_writes(tmp_path):
    """presets/ies/ comes from docs/ies/make_profiles.py byte for byte; each reads with the
    symmetry its kind has and declares its own table's flux."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    subprocess.run([sys.executable, str(root / "docs" / "ies" / "make_profiles.py"), str(tmp_path)], check=True,
                   capture_output=True, timeout=300)
    for name, symmetry in SHIPPED.items():
        shipped = root / "presets" / "ies" / name
        assert shipped.read_bytes() == (tmp_path / name).read_bytes(), name
        p = read_ies(shipped)
        assert p.symmetry == symmetry and p.version == "LM-63-2002"
        declared = float(shipped.read_text().splitlines()[6].split()[1])
        assert declared == pytest.approx(p.lumens(), abs=0.5)
    narrow = read_ies(root / "presets" / "ies" / "narrow_spot.ies")
    assert narrow.shape(12.0, 0.0) == pytest.approx(0.5, abs=0.01)          # its 24-degree beam
