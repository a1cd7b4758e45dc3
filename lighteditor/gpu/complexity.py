"""Light complexity (View > Light complexity, ``bench``): how many lights the Phong pass
evaluates at each pixel after culling (the renderer's own lists: what the GPU pays), and the
overlay that draws a count per pixel in false colour.

The count comes from the Phong program itself, compiled with HEATMAP: it writes, instead of
light, the number of lights its loops run over at that pixel (directional lights, and the
point and spot lights of the piece's lists where the renderer culls, else all of them;
shaders/include/light_terms.glsl ``lights_shaded``), plus the ambient lights (summed into one
term, they cost nothing each, but the audit counts them where they visibly change a pixel, so
they are counted here too: the two counts compare like with like)."""

from __future__ import annotations

import moderngl
import numpy as np

from ..scene.lights import Preset
from .passes import read_float
from .programs import make_program

__all__ = ["ComplexityOverlay", "count_range", "lights_shaded"]


def lights_shaded(renderer, preset: Preset, size: tuple[int, int]) -> np.ndarray:
    """(h, w) float32, top row first: the lights ``renderer`` evaluates at each pixel's centre
    (0 on the background). The seed design evaluates every light everywhere, as the exact
    strategy does: its count is the exact strategy's."""
    if renderer.strategy == "seed":
        from .renderer import Renderer

        renderer = Renderer(renderer.ctx, "exact")
    heat = renderer.heatmap
    renderer.heatmap = True
    try:
        return renderer.render_float(preset, size)[..., 0].copy()
    finally:
        renderer.heatmap = heat


def count_range(tex: moderngl.Texture) -> tuple[float, float]:
    """(mean, most) of a count texture's red channel (a heat-map pass's radiance target)."""
    counts = read_float(tex)[..., 0]
    return float(counts.mean()), float(counts.max(initial=0.0))


class ComplexityOverlay:
    """Draws a count per pixel over a viewport through a colormap (the caller's keys: the
    editor's are ImPlot's, so its scale is the legend)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.prog = make_program(ctx, "complexity.glsl")
        self.vao = ctx.vertex_array(self.prog, [])
        self._cmap: tuple[bytes, moderngl.Texture] | None = None
        self._counts: moderngl.Texture | None = None

    def colormap(self, keys) -> moderngl.Texture:
        """The colormap's keys (N, 3 or 4 floats in 0..1) as a row of texels, linear between them."""
        data = np.ascontiguousarray(np.asarray(keys, dtype=np.float32)[:, :3])
        raw = data.tobytes()
        if self._cmap is None or self._cmap[0] != raw:
            if self._cmap is not None:
                self._cmap[1].release()
            tex = self.ctx.texture((len(data), 1), 3, raw, dtype="f4")
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = False
            self._cmap = (raw, tex)
        return self._cmap[1]

    def counts_texture(self, counts: np.ndarray) -> moderngl.Texture:
        """Upload (h, w) counts, top row first."""
        h, w = counts.shape
        data = np.ascontiguousarray(counts[::-1], dtype=np.float32)
        if self._counts is None or self._counts.size != (w, h):
            if self._counts is not None:
                self._counts.release()
            self._counts = self.ctx.texture((w, h), 1, dtype="f4")
            self._counts.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._counts.repeat_x = self._counts.repeat_y = False
        self._counts.write(data.tobytes())
        return self._counts

    def draw(self, fbo: moderngl.Framebuffer, counts: moderngl.Texture, viewport: tuple[int, int, int, int],
             top: float, keys) -> None:
        """``counts`` (its red channel; any size, stretched over ``viewport``) in false colour:
        0 in the first key, ``top`` and above in the last."""
        fbo.use()
        fbo.viewport = viewport
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        counts.use(0)
        self.colormap(keys).use(1)
        self.prog["u_counts"].value = 0
        self.prog["u_cmap"].value = 1
        self.prog["u_viewport"].value = tuple(int(v) for v in viewport)
        self.prog["u_top"].value = float(top)
        self.vao.render(moderngl.TRIANGLES, vertices=3)
