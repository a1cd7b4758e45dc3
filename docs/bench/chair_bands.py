"""The exact frame and two anti-aliasing samples of a preset drawn in bands headless, as the
editor draws them at rest (gpu/bands.py; each pass sized by the one before): per pass its
steps, the median, 90th percentile and longest step, the share over the band budget, the
pass's total and the steps drawn as a piece of a band.

    python docs/bench/chair_bands.py docs/bench/chair.json [BUDGET_MS] [WxH]
"""

from __future__ import annotations

import sys

import moderngl
import numpy as np

from lighteditor.gpu.bands import BandedPass
from lighteditor.gpu.renderer import Renderer
from lighteditor.io.preset_files import load
from lighteditor.scene.samples import sample_offsets


def main() -> None:
    preset = load(sys.argv[1])
    budget = float(sys.argv[2]) if len(sys.argv) > 2 else 18.0
    size = tuple(int(v) for v in (sys.argv[3] if len(sys.argv) > 3 else "900x780").split("x"))
    ctx = moderngl.create_standalone_context(backend="egl")
    r = Renderer(ctx)
    r.render_image(preset, size)                      # (programs, geometry, the shadow cache's targets)
    print(f"{sys.argv[1]} at {size[0]}x{size[1]}, band budget {budget:g} ms, {ctx.info['GL_RENDERER']}")
    profile = None
    for k, offset in enumerate([(0.0, 0.0)] + list(sample_offsets(4))[:2]):
        job = BandedPass(r, preset, size, offset, budget, None, profile=profile)
        while not job.step():
            pass
        ms = np.array(job.ms)
        pieces = int(sum(w < size[0] for w in getattr(job, "widths", [])))
        print(f"pass {k}: steps {len(ms)}, median {np.median(ms):.1f} ms, p90 {np.percentile(ms, 90):.1f}, "
              f"longest {ms.max():.1f}, over the budget {np.mean(ms > budget):.0%}, total {ms.sum():.0f} ms, "
              f"pieces {pieces}")
        profile = job.row_ms


if __name__ == "__main__":
    main()
