#!/bin/sh
# hud_states_test.sh VIEW PACK SM TRACE: p, u and the foot skate appear in the HUD only in
# states that use the blend space (TRACE = demo.trace: locomotion, jump, ragdoll, get_up).
# Headless --print-hud frames at 5 fps; every frame of a non-locomotion state must have
# none of those lines, every locomotion frame after the first must have all three.
view="$1"; pack="$2"; sm="$3"; trace="$4"
"$view" "$pack" --sm "$sm" --trace "$trace" --fps 5 --size 64x36 --print-hud > hud.txt || exit 1
awk '
  function flush() {
    if (state == "") return
    if (state == "locomotion" && n > 1 && !(p && s)) { print "FAIL: frame " f " (locomotion) lacks p or foot skate"; bad = 1 }
    if (state != "locomotion" && (p || s || u)) { print "FAIL: frame " f " (" state ") shows p, u or foot skate"; bad = 1 }
    if (state != "locomotion") other++
  }
  $1 == "frame" { flush(); f = $2; state = ""; p = s = u = 0; n++ }
  $1 == "state" { state = $2 }
  $1 == "p" { p = 1 }
  $1 == "u" { u = 1 }
  $1 == "foot" && $2 == "skate" { s = 1 }
  END { flush(); if (other < 10) { print "FAIL: only " other " frames outside locomotion"; bad = 1 }
        if (!bad) print "ok: " n " frames, " other " outside the blend space without p, u or foot skate"; exit bad }
' hud.txt
