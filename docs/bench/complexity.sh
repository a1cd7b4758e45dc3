#!/bin/bash
# Issue 33's table of docs/benchmarks.md and docs/audit.md: per scene of the bench suite, the
# lights each pixel shades (exact: all of them; culled at 0.9 steps: after culling, counted by
# the renderer's own program) against the lights that visibly change it (lighteditor audit),
# means over every pixel of a 640x360 view, and what the audit drew and took.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
import platform, os
from lighteditor.bench import suite_scenes
from lighteditor.bench.complexity import complexity_table, run_complexity
from lighteditor.gpu.renderer import create_headless_context
ctx = create_headless_context()
print(f"Machine: {platform.machine()}, {os.cpu_count()} CPUs; GL: {ctx.info['GL_RENDERER']}; 640x360")
print(complexity_table(run_complexity(ctx, suite_scenes(), (640, 360))))
PY
