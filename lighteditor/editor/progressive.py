"""Work the viewport does at rest: anti-aliasing that refines, as Blender's viewport does,
and priming the selected light's relighting.

After an edit the viewport shows one pass at pixel centres: the exact image, as fast as
a frame can be, so a drag stays interactive. While nothing changes, each frame adds one
more jittered pass (lighteditor/scene/samples.py) to the renderer's accumulation target and
the viewport shows the running mean; after ``samples`` passes it is the image a
screenshot or ``lighteditor render --samples N`` gives, and the editor goes idle.

Then, once per selection, the renderer draws every light but the selected one
(``Renderer.prime_edit``), so that dragging it starts with a relight instead of redrawing
the other lights on the drag's first frame (lighteditor/gpu/relight.py).
"""

from __future__ import annotations

from ..scene.samples import sample_offsets


class ProgressiveAA:
    def __init__(self) -> None:
        self.done = 0          # jittered passes accumulated since the last change
        self.primed = None     # (view key, light) primed last

    def restart(self) -> None:
        self.done = 0

    def pending(self, samples: int) -> bool:
        return samples > 1 and self.done < samples

    def prime_due(self, state, key, idle: float) -> bool:
        """Whether the selected light's relighting should be primed now (at rest, once)."""
        if state.selected is None or state.solo is not None or idle < 0.3:
            return False
        return not self.pending(state.settings.samples) and self.primed != (key, state.selected)

    def prime(self, renderer, state, preset, key, size) -> None:
        self.primed = (key, state.selected)
        renderer.prime_edit(preset, size, state.selected)

    def step(self, renderer, preset, size, samples: int) -> None:
        """Draw and accumulate the next pass (one per frame)."""
        if renderer.heatmap:               # light complexity: counts, not light, to average
            self.done = samples
            return
        offset = sample_offsets(samples)[self.done]
        self.add(renderer, renderer.draw_radiance(preset, size, offset), preset)

    def add(self, renderer, tex, preset) -> None:
        """Accumulate the next pass ``tex`` (drawn whole, or in bands: editor/rest_bands.py)."""
        renderer.accumulate(tex, clear=self.done == 0, clamp_max=2.0 ** -preset.exposure_ev)
        renderer.finish()
        self.done += 1
