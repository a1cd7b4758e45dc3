#!/bin/bash
# Issue 29's navigation figures: bench --orbit at budgets 5, 33 and 100 ms, orbit / pan /
# zoom, on the shipped three_lights (shadows on) and its shadowless twin, and the suite's
# hundred_short: budget_ms, ms_per_frame (median of the moving frames after the first
# ten), scale. 640x360, 40 frames, this machine's llvmpipe.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
from lighteditor.io.preset_files import load
from lighteditor.scene.presets import dumps
p = load("presets/three_lights.json")
for x in p.lights:
    if hasattr(x, "cast_shadows"):
        x.cast_shadows = False
open("/tmp/three_lights_noshadow.json", "w").write(dumps(p))
PY
for scene in presets/three_lights.json /tmp/three_lights_noshadow.json presets/hundred_short.json; do
  for move in orbit pan zoom; do
    for budget in 5 33 100; do
      lighteditor bench "$scene" --orbit --move $move --frame-budget $budget --frames 40 --no-error 2>/dev/null | tail -1 |
        python -c "import json,sys; d=json.loads(sys.stdin.read()); print(sys.argv[1], d['move'], 'budget', d['budget_ms'], 'ms', d['ms_per_frame'], 'scale', d['scale'], 'drag', d['drag_ms_per_frame'], 'rest', d['rest_ms'])" "$(basename $scene)"
    done
  done
done
