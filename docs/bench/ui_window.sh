#!/bin/bash
# The interface-only frame in a real window (issue 43 item 3): the editor under Xvfb on
# hundred_short at 1280x800, the mouse hovering over the viewport (80 moves, 50 ms apart),
# its own --frame-log (the last 60 frames of kind "ui": median whole frame) and its CPU time
# over the moves (/proc: utime + stime) per frame drawn.
#   bash docs/bench/ui_window.sh TREE TAG [DPI]     # TREE: a checkout (PYTHONPATH), DPI 192: 200 %
# Output: /tmp/xv/TAG.jsonl (the frame log), /tmp/xv/TAG.cpu (ticks, frames), /tmp/xv/TAG.png,
# and a line: the median whole frame of the interface-only frames in the moves (kinds "ui" and
# "still": editor/still_frame.py), how many were still, the median of those drawn, the CPU.
# docs/bench/ui_window.txt: three rounds, 92ab9bb against this tree, alternating.
ROOT=$1; TAG=$2; DPI=${3:-96}
D=:77
mkdir -p /tmp/xv
Xvfb $D -screen 0 2000x1300x24 -dpi $DPI -noreset -nolisten tcp >/dev/null 2>&1 &
XP=$!
sleep 1.5
export DISPLAY=$D
[ "$DPI" != 96 ] && echo "Xft.dpi: $DPI" | xrdb -merge
export LIGHTEDITOR_CONFIG_DIR=$(mktemp -d)
cd /tmp/xv
PYTHONPATH=$ROOT ${PYTHON:-python} -m lighteditor $ROOT/presets/hundred_short.json --frame-log /tmp/xv/$TAG.jsonl > /tmp/xv/$TAG.log 2>&1 &
EP=$!
for i in $(seq 60); do W=$(xdotool search --onlyvisible --name lighteditor 2>/dev/null | head -1); [ -n "$W" ] && break; sleep 0.5; done
sleep 8
xdotool windowmove $W 0 0 windowsize $W 1280 800; sleep 3
N0=$(wc -l < /tmp/xv/$TAG.jsonl)
C0=$(awk '{print $14+$15}' /proc/$EP/stat)
for k in $(seq 80); do xdotool mousemove $((700 + (k % 20) * 15)) 450; sleep 0.05; done
C1=$(awk '{print $14+$15}' /proc/$EP/stat)
N1=$(wc -l < /tmp/xv/$TAG.jsonl)
echo "$((C1-C0)) $((N1-N0))" > /tmp/xv/$TAG.cpu
import -window root -crop 1280x800+0+0 /tmp/xv/$TAG.png
kill $EP; sleep 1; kill $XP
${PYTHON:-python} - "$TAG" "$N0" "$N1" "$((C1-C0))" <<'PY'
import json, os, sys
import numpy as np
tag, n0, n1, ticks = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rows = [json.loads(line) for line in open(f"/tmp/xv/{tag}.jsonl").read().splitlines()[n0:n1] if line.strip()]
ui = [r for r in rows if r["kind"] in ("ui", "still")]
drawn = [r["ms"] for r in ui if r["kind"] == "ui"]
cpu = 1000.0 * ticks / os.sysconf("SC_CLK_TCK")
print(f"{tag}: interface-only frames {len(ui)} of {len(rows)}, median {np.median([r['ms'] for r in ui]):.1f} ms; "
      f"still {len(ui) - len(drawn)}; drawn: median {np.median(drawn) if drawn else float('nan'):.1f} ms; "
      f"CPU {cpu:.0f} ms over the moves, {cpu / max(len(rows), 1):.1f} ms a frame")
PY
