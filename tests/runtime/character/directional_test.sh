#!/usr/bin/env bash
# directional_test.sh PUPPET_BAKE PUPPET_RUN SOURCE_DIR WORK_DIR
# Declared inputs on a speed x direction space: the KayKit Knight (../shared/data; skips
# with 77 without it) baked with tests/bake/data/knight-directional.bake.yaml (axes
# stick_forward x stick_lateral, both measured: walk, run, backwards walk, running
# strafes) and replayed through knight-directional.sm.yaml (turn_rate 0: the facing is
# kept, so the stick's travel reaches the space as a velocity in the character's frame)
# on standing sweeps 0.5, 1, 1.5 m/s forwards, backwards, to the left and to the right
# (make_traces.py --sweep --heading). Compared in the same run with the Knight's speed-only
# space (knight.bake.yaml, stick_speed) under the same machine. Per hold: the delivered
# speed (signed along the request) and the heading error of the delivered ground
# velocity (directional_holds.py). Measured:
#   forwards   directional within 0.7%, heading error <= 0.5 deg (speed-only the same)
#   backwards  directional within 1.9%, <= 0.4 deg; speed-only walks forwards: -200%, 180 deg
#   sideways   directional -13.5% to -24.7%, 38-45 deg (the Knight's running strafes travel
#              30 deg forward of sideways at 3.2 m/s, and no blend of them with the
#              backwards walk measures purely sideways); speed-only -100%, 90 deg
# Bounds sit above those with a margin. Also: the pack's META records the inputs, and an
# old manifest without `input` bakes with the input-default warning at the axis's line:col.
set -euo pipefail
bake=$1 run=$2 src=$3 work=$4
data="${PP_SHARED_DATA:-$src/../shared/data}"
if [[ ! -f $data/kaykit-knight/Knight.glb ]]; then echo "skip: $data absent"; exit 77; fi
mkdir -p "$work"
traces="$src/content/puppet/traces/make_traces.py"
holds="$src/tests/runtime/character/directional_holds.py"
fail=0
# the manifests name ../shared relative to the repository: point them at $data
for m in knight-directional knight; do
  sed "s|../../../../shared/data|$data|" "$src/tests/bake/data/$m.bake.yaml" > "$work/$m.bake.yaml"
done
"$bake" "$work/knight-directional.bake.yaml" -o "$work/dir.pack" -j 2 --quiet
"$bake" "$work/knight.bake.yaml" -o "$work/speed.pack" -j 2 --quiet
sed 's/blendspace: directional/blendspace: locomotion/' "$src/tests/bake/data/knight-directional.sm.yaml" > "$work/speed.sm.yaml"
if ! grep -aq "inputs.0: stick_forward, stick_lateral" "$work/dir.pack"; then
  echo "FAILED: the directional pack's META does not record its inputs"; fail=1
fi
# an old manifest: no `input`, a warning at the axis, today's rule
sed 's/, input: stick_speed//' "$work/knight.bake.yaml" > "$work/old.bake.yaml"
out=$("$bake" "$work/old.bake.yaml" -o "$work/old.pack" -j 2 2>&1 >/dev/null || true)
if ! grep -q "warning\[input-default\]: .*old.bake.yaml:11:12: axis 'speed' of blend space 'locomotion' declares no input; it gets stick_speed" <<<"$out" ||
   ! grep -aq "inputs.0: stick_speed" "$work/old.pack"; then
  echo "FAILED: old manifest: $out"; fail=1
fi
for h in 0 180 90 -90; do
  python3 "$traces" --sweep "$work/sweep$h.trace" 0.5,1,1.5 --heading "$h"
  "$run" "$work/dir.pack" --sm "$src/tests/bake/data/knight-directional.sm.yaml" --trace "$work/sweep$h.trace" \
      --out "$work/dir$h.jsonl" --quiet
  "$run" "$work/speed.pack" --sm "$work/speed.sm.yaml" --trace "$work/sweep$h.trace" --out "$work/speed$h.jsonl" --quiet
  echo "heading $h deg, directional:"
  python3 "$holds" "$work/dir$h.jsonl" 0.5,1,1.5 "$h" --json "$work/dir$h.json"
  echo "heading $h deg, speed-only:"
  python3 "$holds" "$work/speed$h.jsonl" 0.5,1,1.5 "$h" --json "$work/speed$h.json"
done
python3 - "$work" <<'PY' || fail=1
import json, sys
w = sys.argv[1]
ok = True
def load(n): return json.load(open("%s/%s.json" % (w, n)))
for h, speed_tol, head_tol in ((0, 3.0, 2.0), (180, 4.0, 2.0), (90, 35.0, 55.0), (-90, 35.0, 55.0)):
    for r in load("dir%d" % h):
        if not (abs(r["speed_error_pct"]) <= speed_tol and r["heading_error_deg"] <= head_tol and r["samples"] >= 15):
            print("FAILED: directional, heading %d, hold %.2f: %s" % (h, r["level"], r)); ok = False
    for r, s in zip(load("dir%d" % h), load("speed%d" % h)):
        if h != 0 and not (s["heading_error_deg"] > r["heading_error_deg"] + 30.0):
            print("FAILED: heading %d: speed-only %.1f deg not worse than directional %.1f" % (
                h, s["heading_error_deg"], r["heading_error_deg"])); ok = False
sys.exit(0 if ok else 1)
PY
exit $fail
