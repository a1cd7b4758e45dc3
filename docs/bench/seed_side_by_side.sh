#!/bin/bash
# Issue 29's figures: the seed's three lights over the plane (bench/scenes.py few_lights(3),
# written to /tmp/seed3.json) and many_short_range (the suite's 100 short-range lights, dark)
# with its one-light twin: full frames and drags, each strategy once a round, five rounds,
# medians of 30 frames, 640x360, this machine's llvmpipe.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
from lighteditor.bench.scenes import few_lights, generated_scene
from lighteditor.scene.presets import dumps
open("/tmp/seed3.json", "w").write(dumps(few_lights(3)))
many = generated_scene(100, (7, 13, 20), name="many_short_range")
open("/tmp/many_short.json", "w").write(dumps(many))
one = many.copy()
one.lights = [one.lights[0]]
open("/tmp/many_short_one.json", "w").write(dumps(one))
PY
b() { lighteditor bench "$@" --size 640x360 --frames 30 --no-error 2>/dev/null | tail -1 | python -c "import json,sys; d=json.loads(sys.stdin.read()); print(' '.join(sys.argv[1:]), d.get('median_ms', d['ms_per_frame']), 'relights', d.get('relights', '-'), 'full', d.get('full_frames_chosen', '-'))" "$@"; }
for r in 1 2 3 4 5; do
  echo "round $r"
  b /tmp/seed3.json --strategy seed
  b /tmp/seed3.json
  b /tmp/seed3.json --drag --strategy seed
  b /tmp/seed3.json --drag
  b /tmp/many_short.json --drag --strategy seed
  b /tmp/many_short.json --drag
  b /tmp/many_short.json --drag --path full
  b /tmp/many_short_one.json --drag
done
