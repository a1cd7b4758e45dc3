"""The USD Working Group's assets (tests/data/usd_wg, Apache-2.0: usd-wg/assets at 274fa45)
opened as ``import-usd LAYER --scene`` opens them (issue 44): every layer drawn or one line
naming the file, and the foundation tests' composition as their READMEs describe it (and
usdrecord's screenshots show it): which cubes are there, where, and of which colour
(active, purpose, classes, overs, references, payloads, sublayers, inherits and
specializes, upAxis), and the composition puzzles' spheres as big as their READMEs' answers
(variants against local opinions, payloads against references). The expected scenes are
written here from the layers' text, not read through usd-core."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pxr")

from lighteditor.io.models import load_mesh  # noqa: E402
from lighteditor.io.usd.scene import open_usd_scene  # noqa: E402
from lighteditor.io.usd.stage import UsdError  # noqa: E402

WG = Path(__file__).parent / "data" / "usd_wg"
LAYERS = sorted(p.relative_to(WG).as_posix() for p in WG.rglob("*.usda"))
# what is one line, and why: pxr refuses the layer itself, or it holds nothing to draw
LINES = {
    "test_assets/foundation/stage_configuration/framesPerSecond/framesPerSecond_-1.usda": "framesPerSecond",
    "test_assets/foundation/stage_configuration/framesPerSecond/framesPerSecond_0.usda": "framesPerSecond",
    "test_assets/schemaTests/usdGeom/meshes/empty_mesh/empty.usda": "no triangles",
    "docs/CompositionPuzzles/VariantSetAndLocal2/ball_variants.usda": "no triangles",   # (only variants' opinions)
}


def test_the_copy_is_whole():
    assert len(LAYERS) == 115, len(LAYERS)
    assert (WG / "LICENSE").read_text().startswith(" " * 33 + "Apache License")


@pytest.mark.parametrize("layer", LAYERS)
def test_every_layer_is_drawn_or_one_line(layer):
    path = WG / layer
    if layer in LINES:
        with pytest.raises(UsdError) as e:
            open_usd_scene(path)
        text = str(e.value)
        assert "\n" not in text and str(path) in text and LINES[layer] in text, text
        assert "pxrInternal" not in text, text          # pxr's C++ location is not the user's business
        return
    preset, notes = open_usd_scene(path)
    mesh = load_mesh(Path(preset.model))
    assert len(mesh.indices) >= 3 * 2, notes
    assert np.isfinite(mesh.positions).all()


def _cubes(layer):
    """(centre, colour) of each cube drawn (12 triangles, 24 corners each, in order)."""
    mesh = load_mesh(WG / layer)
    pos = mesh.positions.astype(np.float64) + mesh.origin
    assert len(pos) % 24 == 0 and len(mesh.indices) == len(pos) // 24 * 36, (len(pos), len(mesh.indices))
    cols = np.full_like(pos, np.nan)                     # (NaN: the preset's diffuse, no colour of its own)
    if mesh.colors is not None:
        own = (mesh.tex[:, 3] & 1).astype(bool)
        cols[own] = mesh.colors[own]
    return [(np.round(pos[k:k + 24].mean(0), 6), np.round(cols[k:k + 24].mean(0), 6)) for k in range(0, len(pos), 24)]


GREEN, RED, BLUE, YELLOW, NONE = (0.0, 0.8, 0.0), (0.8, 0.0, 0.0), (0.0, 0.0, 0.8), (0.8, 0.8, 0.0), (np.nan,) * 3
FOUNDATION = "test_assets/foundation/stage_composition/"
# (layer, [(centre, displayColor)]) as each layer's text composes it
SCENES = [
    ("active.usda", [((3, 0, 0), GREEN)]),                             # the inactive red cube absent
    ("purpose.usda", [((3, 0, 0), GREEN)]),                            # render only: not guide, proxy, "other"
    ("class_inherit.usda", [((0, 0, 0), GREEN), ((3, 0, 0), RED)]),    # the class's colour, and one overriding it
    ("over.usda", [((0, 0, 0), BLUE), ((3, 0, 0), NONE)]),            # an over on a sublayer's cube; an over
    ("references/reference_same_folder.usda", [((0, 0, 0), NONE)]),   # Cube that no def defines: absent
    ("references/reference_child_folder.usda", [((0, 0, 0), NONE)]),
    ("references/reference_parent_folder.usda", [((0, 0, 0), NONE)]),
    ("payload/payload_same_folder.usda", [((0, 0, 0), NONE)]),
    ("subLayer/sublayer_same_folder.usda", [((0, 0, 0), NONE)]),
    # a local opinion beats what is specialized and what is inherited; referenced with its source
    # overridden green, the inheriting cube turns green, the specializing one keeps its yellow
    ("inherit_and_specialize.usda", [((0, 0, 0), RED), ((3, 0, 0), YELLOW), ((6, 0, 0), YELLOW),
                                     ((0, 3, 0), GREEN), ((3, 3, 0), YELLOW), ((6, 3, 0), GREEN)]),
]


@pytest.mark.parametrize("layer,cubes", SCENES, ids=[s[0] for s in SCENES])
def test_the_foundation_composes_as_its_readme_says(layer, cubes):
    got = _cubes(FOUNDATION + layer)
    want = [(np.array(c, float), np.array(k, float)) for c, k in cubes]
    assert len(got) == len(want), got
    for (c, k), (wc, wk) in zip(sorted(got, key=lambda g: tuple(g[0])), sorted(want, key=lambda g: tuple(g[0]))):
        assert np.allclose(c, wc, atol=1e-6), (c, wc)
        assert np.allclose(k, wk, atol=1e-6, equal_nan=True), (c, k, wk)


@pytest.mark.parametrize("up,axis", [("Y", 1), ("Z", 2)])
def test_the_up_axis_is_up(up, axis):
    """_common/axis.usda's three bars (X red, Y green, Z blue, each 2.1 long from the origin),
    sublayered under each upAxis: the stage's up bar is ours (+y), as usdrecord shows it."""
    mesh = load_mesh(WG / f"test_assets/foundation/stage_configuration/upAxis/upAxis_{up}.usda")
    pos = mesh.positions.astype(np.float64) + mesh.origin
    cols = mesh.colors
    bar = np.all(np.isclose(cols, {1: (0, 1, 0), 2: (0, 0, 1)}[axis]), axis=1)
    assert bar.sum() == 24
    assert np.isclose(pos[bar][:, 1].max(), 2.1) and np.isclose(pos[bar][:, 1].min(), 0.1), (up, pos[bar].min(0))


@pytest.mark.parametrize("up", ["X", "invalid"])
def test_an_up_axis_that_is_not_y_or_z_is_read_as_y_and_said(up):
    layer = WG / f"test_assets/foundation/stage_configuration/upAxis/upAxis_{up}.usda"
    preset, notes = open_usd_scene(layer)
    assert any(f"upAxis '{up}' is not Y or Z: read as Y up" in n for n in notes), notes
    mesh = load_mesh(Path(preset.model))
    green = np.all(np.isclose(mesh.colors, (0, 1, 0)), axis=1)
    assert np.isclose((mesh.positions[green] + mesh.origin)[:, 1].max(), 2.1)


@pytest.mark.parametrize("layer", ["references/reference_invalid.usda", "payload/payload_invalid.usda",
                                   "subLayer/sublayer_invalid.usda"])
def test_an_arc_to_a_missing_file_is_a_note_and_the_rest_is_drawn(layer):
    preset, notes = open_usd_scene(WG / FOUNDATION / layer)
    said = [n for n in notes if n.startswith("not composed: ")]
    assert len(said) == 1 and "file_does_not_exist.usda" in said[0], notes
    assert len(_cubes(FOUNDATION + layer)) == 1


PUZZLES = "docs/CompositionPuzzles/"


@pytest.mark.parametrize("layer,radius", [
    ("VariantSetAndLocal1/puzzle_1.usda", 1.0),        # a local opinion beats the variant's (LIVRPS)
    ("VariantSetAndLocal2/puzzle_2.usda", 1.0),        # ... even from a weaker sublayer of the stack
    ("VariantSetAndLocal3/puzzle_3.usda", 2.0),        # the default by reference: the variant wins
    ("PayloadAndReference/problem/shot.usda", 11.0),   # the model's reference beats the cache's payload
    ("PayloadAndReference/solution/shot.usda", 14.0),  # ... until the layers are ordered: the cache's
])
def test_the_composition_puzzles_come_out_as_their_readmes_say(layer, radius):
    mesh = load_mesh(WG / PUZZLES / layer)
    p = mesh.positions.astype(np.float64) + mesh.origin
    assert np.allclose(p.max(0) - p.min(0), 2 * radius, rtol=1e-6), (layer, p.max(0) - p.min(0))
