#!/bin/bash
# Issue 32's figures of docs/benchmarks.md: what IES profiles cost. `bench --profiles` times a
# preset with its profiles and with them cleared (the same lights, unshaped), alternating
# rounds side by side in one process, and prints medians and the ratio per round:
#   1. presets/luminaires.json (five profiled lights of six, one casting shadows), culled and exact;
#   2. presets/hundred_short.json with the batwing profile on every point and spot light
#      (culled: the lights evaluated per piece show that culling still skips).
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
for s in culled exact; do
  lighteditor bench presets/luminaires.json --profiles --strategy $s --frames 8 --repeats 7
done
tmp=$(mktemp -d)
python - "$tmp/hundred_batwing.json" <<'PY'
import sys
from pathlib import Path
import lighteditor as le
p = le.load(le.shipped_preset("hundred_short"))
for k, x in enumerate(p.lights):
    if x.type in ("point", "spot"):
        x.ies, x.ies_rotation_deg = str(Path("presets/ies/batwing.ies").resolve()), 7.0 * (k % 50)
le.save(p, sys.argv[1])
PY
lighteditor bench "$tmp/hundred_batwing.json" --profiles --strategy culled --frames 8 --repeats 7
rm -rf "$tmp"
