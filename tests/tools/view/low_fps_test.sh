#!/bin/sh
# low_fps_test.sh VIEW PACK SM TRACE: the HUD's stick speed u does not depend on --fps.
# At --fps 1 every frame is 1 s apart; the MotionStick restarts its filter after a 0.25 s
# gap, so without the viewer's sub-steps u read 0 m/s while the character ran at 1.4 m/s.
# Compares u at t = 6 s (the run at 1.4 m/s of TRACE = demo.trace) at 1 and 30 fps.
view="$1"; pack="$2"; sm="$3"; trace="$4"
u_at() { # fps frame -> u (m/s) of that frame's HUD
  "$view" "$pack" --sm "$sm" --trace "$trace" --fps "$1" --frame-count "$(($2 + 1))" --size 64x36 --print-hud |
    awk -v k="$2" '$1 == "frame" { on = ($2 == k) } on && $1 == "u" { print $2; exit }'
}
u1=$(u_at 1 6) || exit 1
u30=$(u_at 30 180) || exit 1
echo "u at t = 6 s: $u1 m/s at 1 fps, $u30 m/s at 30 fps"
awk -v a="$u1" -v b="$u30" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && b >= 1.3 && d <= 0.05) }' ||
  { echo "FAIL: u depends on the frame rate (expected both ~1.4 m/s)"; exit 1; }
echo "ok: u is the same at 1 and 30 fps"
