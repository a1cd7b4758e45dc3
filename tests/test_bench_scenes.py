"""The suite's model scenes: a real file on disk, shadows on and off, and the shadowed one
within 1 step of the reference (the suite's figures are not asserted)."""

from lighteditor.bench.scenes import model_scenes
from lighteditor.io.models import load_mesh


def test_model_scenes_cast_and_do_not(gl_ctx):
    import numpy as np

    from lighteditor.bench import error_stats
    from lighteditor.gpu.renderer import Renderer

    on, off, mapped = model_scenes(400)
    assert len(load_mesh(on.model).indices) // 3 >= 380
    assert load_mesh(mapped.model).surface.normal_maps and not mapped.lights[1].cast_shadows
    assert sum(x.cast_shadows for x in on.lights if hasattr(x, "cast_shadows")) == 2
    assert not any(getattr(x, "cast_shadows", False) for x in off.lights)
    r = Renderer(gl_ctx)
    img_on, img_off = r.render_image(on, (160, 90)), r.render_image(off, (160, 90))
    assert error_stats(img_on, on).max_steps <= 1
    assert (np.abs(img_on.astype(int) - img_off.astype(int)).max(axis=-1) > 10).mean() > 0.01
    img_mapped = r.render_image(mapped, (160, 90))           # the normal map: the reference agrees, it shows
    assert error_stats(img_mapped, mapped).max_steps <= 1
    assert (np.abs(img_mapped.astype(int) - img_off.astype(int)).max(axis=-1) > 10).mean() > 0.01
