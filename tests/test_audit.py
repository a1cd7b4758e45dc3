"""Which lights matter (issue 33): every light's visible footprint against the float64
reference (removing each light alone, counted in the reference's own images), a light that
changes nothing for each reason (out of view with a short reach, zero intensity, disabled,
aimed at the sky, an ambient light too faint, under the plane) at zero exactly where the
reference says zero, the bounds skipping lights without drawing them, the command line, the
Python API and the editor."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.footprints import audit
from lighteditor.gpu.culling import encode_output
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    PointLight,
    Preset,
    SpotLight,
)

SIZE = (96, 64)


def rig() -> Preset:
    return Preset(scene="plane", camera=Camera(position=(0.0, 7.0, 9.0), target=(0.0, 0.0, 0.0)),
                  background=(0.02, 0.02, 0.03), lights=[
        AmbientLight(name="fill", color=(0.03, 0.03, 0.03)),
        PointLight(name="key", position=(-1.0, 2.0, 0.5), attenuation=Attenuation.ogre(20)),
        SpotLight(name="spot", position=(2.0, 3.0, -1.0), direction=(0.0, -1.0, 0.2), inner_cone_deg=20,
                  outer_cone_deg=30, intensity=2.0),
        DirectionalLight(name="sun", color=(0.2, 0.2, 0.25), direction=(0.3, -1.0, -0.2)),
        PointLight(name="far", position=(40.0, 1.0, 0.0), attenuation=Attenuation.ogre(7)),   # out of view, short reach
        PointLight(name="zero", position=(0.0, 2.0, 0.0), intensity=0.0),
        PointLight(name="off", position=(1.0, 2.0, 1.0), enabled=False),
        SpotLight(name="sky", position=(0.0, 1.0, 0.0), direction=(0.1, 1.0, 0.0), inner_cone_deg=20,
                  outer_cone_deg=40),                                                          # aimed away
        AmbientLight(name="faint", color=(0.0004, 0.0004, 0.0004)),
        PointLight(name="under", position=(0.5, -1.0, 0.0)),                                   # below the plane
    ])


def reference_footprints(p: Preset) -> list[tuple[int, float]]:
    """(pixels, max steps) per light from the reference's own images: all lights, then each removed."""
    k = 2.0 ** p.exposure_ev
    full = encode_output(ref.render_scene(p, *SIZE).linear, p.encoding, k)
    out = []
    for i, x in enumerate(p.lights):
        if not x.enabled:
            out.append((0, 0.0))
            continue
        q = p.copy()
        del q.lights[i]
        change = ((full - encode_output(ref.render_scene(q, *SIZE).linear, p.encoding, k)) * 255.0).max(axis=-1)
        out.append((int((change >= 0.5).sum()), float(change.max())))
    return out


def test_footprints_agree_with_the_reference_and_say_why_a_light_changes_nothing(renderer):
    p = rig()
    a = audit(renderer, p, SIZE)
    want = reference_footprints(p)
    by = {x.name: x for x in a.lights}
    for fp, (pixels, steps) in zip(a.lights, want):
        if pixels == 0:
            assert fp.pixels == 0, (fp.name, fp.pixels)              # zero exactly where the reference says so
        else:
            assert abs(fp.pixels - pixels) <= max(3, 0.01 * pixels), (fp.name, fp.pixels, pixels)
            assert fp.max_steps == pytest.approx(steps, abs=0.6), fp.name
    assert all(by[n].visible for n in ("fill", "key", "spot", "sun"))
    reasons = {n: by[n].reason for n in ("far", "zero", "off", "sky", "faint", "under")}
    assert reasons["far"] == "out of view" and reasons["zero"].startswith("zero intensity")
    assert reasons["off"] == "disabled" and reasons["sky"].startswith("facing away")
    assert reasons["under"].startswith("facing away") and reasons["faint"] == "below half a step"
    # the bounds settled the far, sky and under lights without drawing them
    assert not by["far"].drawn and not by["sky"].drawn and not by["under"].drawn and by["key"].drawn
    assert a.visible_per_pixel.shape == (SIZE[1], SIZE[0]) and a.visible_per_pixel.max() >= 3


def test_exposure_and_linear_encoding_count_in_the_output_steps(renderer):
    p = rig()
    p.lights = p.lights[:3]
    p.exposure_ev, p.encoding = -2.0, "linear"
    a = audit(renderer, p, SIZE)
    for fp, (pixels, _) in zip(a.lights, reference_footprints(p)):
        assert abs(fp.pixels - pixels) <= max(3, 0.01 * pixels), fp.name


def test_the_command_line_and_the_api(tmp_path):
    import lighteditor as le

    p = rig()
    f = tmp_path / "rig.json"
    le.save(p, f)
    out = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(f), "--size", "96x64", "--json"],
                         capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    assert doc["size"] == [96, 64] and len(doc["lights"]) == len(p.lights)
    assert set(doc["lights"][0]) == {"index", "name", "type", "pixels", "max_steps", "enabled", "reason"}
    assert doc["lights"][6]["enabled"] is False and doc["lights"][6]["pixels"] == 0
    table = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(f), "--size", "96x64"],
                           capture_output=True, text=True, check=True).stdout
    assert "no visible effect: out of view" in table and "6 with no visible effect" in table
    got = le.audit(p, (96, 64))
    assert [x.pixels for x in got.lights] == [x["pixels"] for x in doc["lights"]]
    bad = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(tmp_path / "none.json")],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "none.json" in bad.stderr
