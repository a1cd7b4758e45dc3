"""Viewport anti-aliasing that refines at rest, as Blender's viewport does.

After an edit the viewport shows one pass at pixel centres: the exact image, as fast as
a frame can be, so a drag stays interactive. While nothing changes, each frame adds one
more jittered pass (lighteditor/samples.py) to the renderer's accumulation target and
the viewport shows the running mean; after ``samples`` passes it is the image a
screenshot or ``lighteditor render --samples N`` gives, and the editor goes idle.
"""

from __future__ import annotations

from ..samples import sample_offsets


class ProgressiveAA:
    def __init__(self) -> None:
        self.done = 0          # jittered passes accumulated since the last change

    def restart(self) -> None:
        self.done = 0

    def pending(self, samples: int) -> bool:
        return samples > 1 and self.done < samples

    def step(self, renderer, preset, size, samples: int) -> None:
        """Draw and accumulate the next pass (one per frame)."""
        offset = sample_offsets(samples)[self.done]
        renderer.accumulate(renderer.draw_radiance(preset, size, offset), clear=self.done == 0)
        renderer.finish()
        self.done += 1
