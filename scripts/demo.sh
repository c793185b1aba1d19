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
