"""View transforms through OpenColorIO (issue 42): every view of OCIO's built-in CG config and
of Blender's own config (where .ci/bpy-venv or a Blender install has it) drawn by the encode
pass (OCIO's GLSL, gpu/view_transform.py) against OCIO's CPU processor on a ramp and on
random HDR values, within 1 code; whole renders against the float64 reference through the
same processor; Khronos PBR Neutral's published closed form against Blender's OCIO view of
it; presets that name a view, and the messages for what cannot be applied."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lighteditor.color import ViewError, ViewSpec, blender_config_path, resolve, view_choices
from lighteditor.color.neutral import pbr_neutral
from lighteditor.gpu.passes import read_rgb8
from lighteditor.gpu.view_transform import ViewTextures
from lighteditor.reference import encode_srgb, render_scene, to_8bit
from lighteditor.scene.lights import Camera, Material, PointLight, Preset, SpotLight
from lighteditor.scene.presets import PresetError, dumps, loads

pytest.importorskip("PyOpenColorIO")
BLENDER = blender_config_path()
needs_blender = pytest.mark.skipif(BLENDER is None, reason="no Blender config.ocio here (.ci/bpy-venv or a Blender install)")


def hdr_values(n: int = 12000, seed: int = 3) -> np.ndarray:
    """A grey ramp 0 .. 16 and random colours 0 .. 1e4 (log-uniform, some channels 0)."""
    rng = np.random.default_rng(seed)
    ramp = np.repeat(np.linspace(0.0, 16.0, 2000)[:, None], 3, axis=1)
    rand = 10.0 ** rng.uniform(-5.0, 4.0, (n, 3))
    rand[rng.random((n, 3)) < 0.05] = 0.0
    return np.concatenate([ramp, rand])


def gpu_view(renderer, view, values: np.ndarray) -> np.ndarray:
    """The encode pass of ``values`` (N, 3) through ``view``: (N, 3) uint8."""
    from lighteditor.gpu.context import activate

    ctx = renderer.ctx
    activate(ctx)               # our objects in our context (another may be current after other tests)
    w = 200
    h = -(-len(values) // w)
    pad = np.zeros((w * h, 4), np.float32)
    pad[:len(values), :3] = values
    tex = ctx.texture((w, h), 4, pad.tobytes(), dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((w, h), 4)])
    stage = ViewTextures(ctx, view)
    try:
        renderer._passes.encode(tex, 1.0, fbo, "srgb", view=stage)
        img = read_rgb8(fbo)[::-1].reshape(-1, 3)[:len(values)]
    finally:
        stage.release()
        tex.release()
        fbo.release()
    return img


def config_views(config: str) -> list[tuple[str, str]]:
    views, looks, _ = view_choices(config)
    return [(v, "") for v in views if v != "standard"]


@pytest.mark.parametrize("view", [v for v, _ in config_views("builtin")])
def test_builtin_views_match_ocio_within_one_code(renderer, view):
    v = resolve(ViewSpec(view, config="builtin"))
    x = hdr_values()
    got = gpu_view(renderer, v, x).astype(int)
    want = to_8bit(v.apply(x)).astype(int)
    assert np.abs(got - want).max() <= 1, view


@needs_blender
@pytest.mark.parametrize("view,look", [("Standard", ""), ("AgX", ""), ("Filmic", ""), ("Filmic Log", ""),
                                       ("Khronos PBR Neutral", ""), ("AgX", "AgX - Punchy"),
                                       ("AgX", "AgX - High Contrast"), ("Filmic", "Medium High Contrast")])
def test_blender_views_match_ocio_within_one_code(renderer, view, look):
    v = resolve(ViewSpec(view, look=look, config="blender"))
    x = hdr_values()
    got = gpu_view(renderer, v, x).astype(int)
    want = to_8bit(v.apply(x)).astype(int)
    assert np.abs(got - want).max() <= 1, (view, look)


@needs_blender
def test_views_differ_where_they_should():
    """The views are not one curve renamed: AgX rolls off what Standard clips."""
    x = np.array([[0.18, 0.18, 0.18], [4.0, 4.0, 4.0], [16.0, 2.0, 0.5]])
    std = to_8bit(resolve(ViewSpec("Standard", config="blender")).apply(x))
    agx = to_8bit(resolve(ViewSpec("AgX", config="blender")).apply(x))
    assert (std[1] == 255).all() and (agx[1] < 245).all()
    assert np.abs(std.astype(int) - to_8bit(encode_srgb(np.clip(x, 0, 1))).astype(int)).max() <= 1   # Standard is ours
    assert np.abs(agx.astype(int) - std.astype(int)).max() > 20


@needs_blender
def test_khronos_pbr_neutral_closed_form_against_blenders_view():
    """The published closed form against Blender's view of it (a 3D LUT over a log2 allocation
    from 2^-9 to 2^10): within 1 code from 0.1 to 1000; below the allocation's foot the LUT
    clamps, several codes off the closed form (measured, docs/view-transforms.md)."""
    v = resolve(ViewSpec("Khronos PBR Neutral", config="blender"))
    rng = np.random.default_rng(5)
    x = 10.0 ** rng.uniform(-1.0, 3.0, (20000, 3))
    closed = to_8bit(encode_srgb(np.clip(pbr_neutral(x), 0.0, 1.0))).astype(int)
    assert np.abs(closed - to_8bit(v.apply(x)).astype(int)).max() <= 1
    grey = np.array([[0.5, 0.5, 0.5], [2.0, 2.0, 2.0]])
    np.testing.assert_allclose(pbr_neutral(grey)[0], 0.5 - 0.04, atol=1e-12)      # below compression: x - 0.04
    assert 0.76 < pbr_neutral(grey)[1, 0] < 1.0


def test_apply_refuses_negative_and_nan():
    v = resolve(ViewSpec("Un-tone-mapped", config="builtin"))
    for bad in (np.array([[0.1, -0.2, 0.3]]), np.array([[np.nan, 0.0, 0.0]]), np.array([[np.inf, 1, 1]])):
        with pytest.raises(ValueError):
            v.apply(bad)


def test_missing_and_broken_configs_are_one_line(tmp_path):
    with pytest.raises(ViewError) as e:
        resolve(ViewSpec("AgX", config=str(tmp_path / "nope.ocio")))
    assert "nope.ocio" in str(e.value) and "\n" not in str(e.value)
    broken = tmp_path / "broken.ocio"
    broken.write_text("ocio_profile_version: 2\nroles: {scene_linear: missing}\ncolorspaces: [oops\n")
    with pytest.raises(ViewError) as e:
        resolve(ViewSpec("AgX", config=str(broken)))
    assert "broken.ocio" in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(ViewError) as e:
        resolve(ViewSpec("No Such View", config="builtin"))
    assert "output.view" in str(e.value) and "ACES" in str(e.value)
    with pytest.raises(ViewError) as e:
        resolve(ViewSpec("Un-tone-mapped", look="No Look", config="builtin"))
    assert "output.look" in str(e.value)


def lit_preset(**kw) -> Preset:
    return Preset(name="views", scene="showcase", camera=Camera(position=(0, 5, 9), target=(0, 0.5, 0)),
                  material=Material(diffuse=(0.8, 0.75, 0.7), specular=(0.4, 0.4, 0.4), shininess=24),
                  exposure_ev=1.5,
                  lights=[PointLight(color=(3.0, 2.6, 2.0), position=(1.5, 2.5, 1.5), name="hot"),
                          SpotLight(color=(0.6, 1.2, 3.0), position=(-2, 4, 1), direction=(0.4, -1, -0.2),
                                    name="blue", inner_cone_deg=15, outer_cone_deg=30)], **kw)


@pytest.mark.parametrize("samples", [1, 4])
def test_render_through_a_view_matches_the_reference(renderer, samples):
    """A whole frame through ACES 2.0 (built-in config): within 1 code of the reference through
    OCIO's CPU processor; anti-aliased samples are averaged unclamped, as the reference does
    (clamped at 1 first, a highlight the view rolls off would be flattened)."""
    p = lit_preset(view="ACES 2.0 - SDR 100 nits (Rec.709)", color_config="builtin")
    got = renderer.render_image(p, (96, 64), samples=samples).astype(int)
    ref = render_scene(p, 96, 64, samples=samples)
    diff = np.abs(got - ref.image8.astype(int))[ref.reliable]
    assert diff.max() <= 1
    std = renderer.render_image(lit_preset(), (96, 64), samples=samples)
    assert (std == 255).any(axis=-1).mean() > 0.2          # standard blows the floor out
    assert (got >= 255).any(axis=-1).mean() < 0.01          # the view rolls it off


def test_an_unresolvable_view_draws_standard_with_a_note(renderer, tmp_path):
    p = lit_preset(view="AgX", color_config=str(tmp_path / "missing.ocio"))
    img = renderer.render_image(p, (64, 48))
    assert "missing.ocio" in renderer.view_note and "drawn as standard" in renderer.view_note
    np.testing.assert_array_equal(img, renderer.render_image(lit_preset(), (64, 48)))
    renderer.render_image(lit_preset(), (64, 48))
    assert renderer.view_note == ""


def test_presets_carry_the_view(tmp_path):
    p = lit_preset(view="AgX", look="AgX - Punchy", display="sRGB", color_config="blender")
    doc = json.loads(dumps(p))
    assert doc["version"] == 6
    assert doc["output"] == {"encoding": "srgb", "exposure_ev": 1.5, "view": "AgX", "look": "AgX - Punchy",
                             "display": "sRGB", "config": "blender"}
    back = loads(dumps(p))
    assert (back.view, back.look, back.display, back.color_config) == ("AgX", "AgX - Punchy", "sRGB", "blender")
    assert json.loads(dumps(lit_preset()))["version"] == 3        # no view: the version the rest needs
    doc["version"] = 5
    with pytest.raises(PresetError) as e:
        loads(json.dumps(doc), "old.json")
    assert "output.config" in str(e.value) or "output.display" in str(e.value)
    assert "version" in str(e.value) and "old.json" in str(e.value)
    doc["version"] = 6
    doc["output"]["view"] = 3
    with pytest.raises(PresetError) as e:
        loads(json.dumps(doc), "bad.json")
    assert "output.view" in str(e.value) and "string" in str(e.value)


def test_the_audit_counts_steps_after_the_view(renderer):
    """A small lamp on a floor that standard clips moves no pixel there; through a view it
    does, and the audit counts what the reference through OCIO's CPU processor counts."""
    from lighteditor.footprints.footprint import audit
    from lighteditor.scene.lights import Attenuation

    lamp = PointLight(color=(0.6, 0.5, 0.4), position=(0.5, 0.3, 2.0), name="lamp", attenuation=Attenuation.ogre(7))
    std = lit_preset()
    std.lights.append(lamp)
    view = lit_preset(view="ACES 2.0 - SDR 100 nits (Rec.709)", color_config="builtin")
    view.lights.append(lamp)
    size = (96, 64)
    got = {x.name: x for x in audit(renderer, view, size).lights}["lamp"]
    before = {x.name: x for x in audit(renderer, std, size).lights}["lamp"]
    v = resolve(ViewSpec(view.view, config="builtin"))
    k = 2.0 ** view.exposure_ev
    full = render_scene(view, *size).linear
    without = view.copy()
    without.lights = without.lights[:-1]
    change = np.abs(v.apply(full * k) - v.apply(render_scene(without, *size).linear * k)).max(axis=-1) * 255.0
    want = int((change >= 0.5).sum())
    assert want > 50 and abs(got.pixels - want) <= max(3, 0.02 * want), (got.pixels, want)
    assert got.pixels > before.pixels + 20, (got.pixels, before.pixels)


def test_the_reach_of_a_light_ends_at_the_views_step():
    """A view's one step above black (View.black_step, by bisection through OCIO) is Standard's
    own where the view is sRGB's clip, and it moves the gizmo's reach circle."""
    from lighteditor.color.view import resolved
    from lighteditor.editor.gizmos import light_range
    from lighteditor.scene.attenuation import one_step_linear

    srgb = one_step_linear("srgb")
    aces = resolve(ViewSpec("ACES 2.0 - SDR 100 nits (Rec.709)", config="builtin"))
    untoned = resolve(ViewSpec("Un-tone-mapped", config="builtin"))
    assert untoned.black_step() == pytest.approx(srgb, rel=0.01)
    assert aces.black_step() > 5 * srgb              # ACES's toe crushes the first steps
    p = lit_preset()
    lamp = p.lights[0]
    q = lit_preset(view="ACES 2.0 - SDR 100 nits (Rec.709)", color_config="builtin")
    assert resolved(ViewSpec(q.view, config="builtin")) is not None
    assert light_range(lamp, q) < 0.6 * light_range(lamp, p)


def test_a_config_of_ones_own_in_the_settings(renderer, tmp_path):
    """The settings' config file is what a preset's default config means (before $OCIO): a
    config written to disk is read from there, a missing one is a note and standard, and the
    renderer notices the change although the preset did not change."""
    import PyOpenColorIO as OCIO

    from lighteditor.color import set_user_config
    from lighteditor.color.config import BUILTIN, source_of

    mine = tmp_path / "mine.ocio"
    mine.write_text(OCIO.Config.CreateFromBuiltinConfig(BUILTIN).serialize())
    p = lit_preset(view="Un-tone-mapped")
    try:
        set_user_config(str(mine))
        assert source_of("").where == str(mine.resolve())
        v = resolve(ViewSpec("Un-tone-mapped"))
        assert "settings" in v.describe()
        a = renderer.render_image(p, (48, 32))
        assert renderer.view_note == ""
        set_user_config(str(tmp_path / "gone.ocio"))
        renderer.render_image(p, (48, 32))
        assert "gone.ocio" in renderer.view_note
    finally:
        set_user_config("")
    b = renderer.render_image(p, (48, 32))
    assert renderer.view_note == "" and np.abs(a.astype(int) - b.astype(int)).max() <= 1


def test_a_view_is_baked_in_the_renderers_own_context(renderer):
    """Another context current (an editor's window, a second headless one) when a view is first
    drawn: its textures are made in the renderer's context all the same (they were not: the
    frame came out 27 codes off, or black)."""
    import moderngl

    renderer.render_image(lit_preset(), (64, 48))        # standard: the view is baked anew below
    other = moderngl.create_standalone_context(backend="egl")
    p = lit_preset(view="ACES 2.0 - SDR 100 nits (Rec.709)", color_config="builtin")   # (it samples two LUTs)
    try:
        other.__enter__()
        got = renderer.render_image(p, (64, 48), samples=4).astype(int)
    finally:
        other.release()
    ref = render_scene(p, 64, 48, samples=4)
    assert np.abs(got - ref.image8.astype(int))[ref.reliable].max() <= 1


def test_a_views_program_is_compiled_in_the_renderers_own_context(gl_ctx):
    """A view's encode program is compiled when a frame is first encoded through it; another
    context current then (an editor's window, a second headless one), it was compiled there,
    and every later frame through the view came out of another program (137 codes off after the
    rest of the suite: docs/view-transforms.md). Now the encode makes our context current."""
    from lighteditor.gpu.context import create_headless_context
    from lighteditor.gpu.renderer import Renderer

    r = Renderer(gl_ctx)
    p = lit_preset(view="Un-tone-mapped", color_config="builtin")
    r.draw_radiance(p, (64, 48))
    fbo = gl_ctx.framebuffer(color_attachments=[gl_ctx.texture((64, 48), 4)])
    other = create_headless_context()
    try:
        other.__enter__()
        r.encode_to(fbo, p.encoding)               # the program is compiled now
    finally:
        other.release()
        fbo.release()
    got = r.render_image(p, (64, 48)).astype(int)
    ref = render_scene(p, 64, 48)
    assert np.abs(got - ref.image8.astype(int))[ref.reliable].max() <= 1
