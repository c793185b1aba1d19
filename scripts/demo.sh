#!/usr/bin/env bash
# make demo: bake the default character and show what the runtime does with it.
# Each step runs when its tool exists in this build, so the demo grows with the project.
set -euo pipefail
build=${1:-build}
bin="$build/bin"
out="$build/demo"
mkdir -p "$out"
step() { printf '\n== %s\n' "$*"; }

if [ -x "$bin/puppet-bake" ] && [ -f content/puppet/puppet.bake.yaml ] && [ -f content/puppet/puppet.glb ]; then
  step "bake the default puppet: content/puppet/puppet.bake.yaml -> $out/puppet.pack"
  "$bin/puppet-bake" content/puppet/puppet.bake.yaml -o "$out/puppet.pack" \
      --report "$out/puppet.report.json" --plot "$out/puppet.lookup.png"
  pack="$out/puppet.pack"
else
  step "make a pack from the built-in test fixtures -> $out/fixture.pack"
  "$bin/pp-fixture-pack" "$out/fixture.pack"
  pack="$out/fixture.pack"
fi

step "puppet-info $pack"
"$bin/puppet-info" "$pack"
step "puppet-info --check $pack"
"$bin/puppet-info" --check "$pack"

if [ -x "$bin/puppet-sheet" ] && [ -f content/puppet/puppet.glb ]; then
  step "contact sheets of the puppet's clips -> $out/sheets/"
  mkdir -p "$out/sheets"
  "$bin/puppet-sheet" content/puppet/puppet.glb -o "$out/sheets"
fi

if [ -x "$bin/puppet-run" ] && [ -f "$out/puppet.pack" ]; then
  sm=content/puppet/puppet.sm.yaml
  for t in speed_sweep jump_valid drop_get_up; do
    step "puppet-run: the paper's state machine on content/puppet/traces/$t.trace"
    "$bin/puppet-run" "$pack" --sm "$sm" --trace "content/puppet/traces/$t.trace" \
        --out "$out/$t.frames.jsonl" --metrics --metrics-json "$out/$t.metrics.json"
  done
fi

if [ -x "$bin/puppet-bake" ] && [ -f content/snowman/snowman.bake.yaml ] && [ -f content/snowman/snowman_rig.glb ]; then
  step "bake the snowman (the puppet's joints and clips on 0.35 / 0.25 / 0.175 m balls): content/snowman/snowman.bake.yaml -> $out/snowman.pack"
  "$bin/puppet-bake" content/snowman/snowman.bake.yaml -o "$out/snowman.pack" \
      --report "$out/snowman.report.json" --plot "$out/snowman.lookup.png"
  if [ -x "$bin/puppet-sheet" ]; then
    step "contact sheets of the snowman's clips -> $out/sheets/snowman/"
    mkdir -p "$out/sheets/snowman"
    "$bin/puppet-sheet" content/snowman/snowman_rig.glb -o "$out/sheets/snowman"
  fi
  if [ -x "$bin/puppet-run" ] && command -v python3 >/dev/null 2>&1; then
    # a small (0.2 m) and a big (0.5 m) snowman on the one pack, scaled by bottom radius / 0.35
    h=$(python3 -c "import json; print(json.load(open('$out/snowman.report.json'))['skeleton']['height'])")
    for r in 0.2 0.5; do
      s=$(python3 -c "print(repr($r / 0.35))")
      levels=$(python3 -c "print(','.join('%.4g' % (v * $s) for v in (0.4, 1.0, 1.6, 2.1)))")
      python3 content/puppet/traces/make_traces.py --sweep "$out/snowman_$r.trace" "$levels" \
          --height "$(python3 -c "print($h * $s)")"
      step "puppet-run: a snowman of bottom radius $r m (--scale $s) on a sweep of $levels m/s"
      "$bin/puppet-run" "$out/snowman.pack" --sm content/puppet/traces/locomotion_only.sm.yaml \
          --trace "$out/snowman_$r.trace" --scale "$s" --metrics --metrics-json "$out/snowman_$r.metrics.json"
    done
  fi
fi

view_desktop=no
if [ -x "$bin/puppet-view" ] && [ -f "$out/puppet.pack" ]; then
  demo=content/puppet/traces/demo.trace
  step "puppet-view (headless): $demo (walk, run, crouch, jump, ragdoll, get up) -> $out/demo.mp4, $out/demo_strip.png"
  video_args=()
  if command -v ffmpeg >/dev/null 2>&1; then video_args=(--video "$out/demo.mp4")
  else echo "(ffmpeg is not on PATH: no video, only the contact strip)"; fi
  # puppet-view prints where the video and the strip are
  "$bin/puppet-view" "$pack" --sm content/puppet/puppet.sm.yaml --trace "$demo" \
      "${video_args[@]}" --strip "$out/demo_strip.png" --size 640x360 --fps 30 \
      || echo "(puppet-view: no headless GL here; skipped)"
  if [ -f "$out/snowman.pack" ]; then
    # the snowman scenario (content/scenes/snowman.scene.yaml: its snowman key names
    # build/demo/snowman.pack): three balls stacked by the phone come alive, walk, crouch, jump
    sa=content/puppet/traces/snowman_alive.trace
    step "puppet-run + puppet-view (headless): $sa (a snowman of three balls comes alive) -> $out/snowman.mp4"
    "$bin/puppet-run" "$pack" --sm content/puppet/puppet.sm.yaml --trace "$sa" \
        --scene content/scenes/snowman.scene.yaml --snowman-pack "$out/snowman.pack" \
        --out "$out/snowman_alive.frames.jsonl" --motion
    snow_video=()
    if [ ${#video_args[@]} -gt 0 ]; then snow_video=(--video "$out/snowman.mp4"); fi
    "$bin/puppet-view" "$pack" --sm content/puppet/puppet.sm.yaml --trace "$sa" \
        --scene content/scenes/snowman.scene.yaml --snowman-pack "$out/snowman.pack" \
        "${snow_video[@]}" --strip "$out/snowman_strip.png" --size 640x360 --fps 30 \
        || echo "(puppet-view: no headless GL here; skipped)"
  fi
  if [ -n "${DISPLAY:-}" ]; then view_desktop=yes; fi
fi

if [ -x "$bin/puppet-bench" ]; then
  step "puppet-bench (sample + blend + local-to-model; fused path vs reference, same run)"
  "$bin/puppet-bench" --batches 31
fi

printf '\nDemo output is in %s\n' "$out"
ls -1 "$out"

if [ "$view_desktop" = yes ]; then
  step "puppet-view: the puppet in a window (you are the phone: H for help, Esc to quit)"
  "$bin/puppet-view" "$pack" --sm content/puppet/puppet.sm.yaml || echo "(puppet-view: no window here)"
fi
