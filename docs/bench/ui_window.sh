#!/bin/bash
# The interface-only frame in a real window (issue 43 item 3): the editor under Xvfb on
# hundred_short at 1280x800, the mouse hovering over the viewport (80 moves, 50 ms apart),
# its own --frame-log (the last 60 frames of kind "ui": median whole frame) and its CPU time
# over the moves (/proc: utime + stime) per frame drawn.
#   bash docs/bench/ui_window.sh TREE TAG [DPI]     # TREE: a checkout (PYTHONPATH), DPI 192: 200 %
# Output: /tmp/xv/TAG.jsonl (the frame log), /tmp/xv/TAG.cpu (ticks, frames), /tmp/xv/TAG.png.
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
