#!/usr/bin/env bash
# checks_test.sh BAKE RUN SRC WORK SHARED: what puppet-bake refuses or warns about (bake/pp_check.h),
# and that every refusal leaves the previous pack intact and writes nothing:
#   foot-off-ground  the puppet with its head named as a foot
#   standing-clip    the idle placed at walking speed
#   speed-order      run placed below walk
#   facing-mismatch  character.forward -z on the puppet (which walks +z)
#   facing-disagree  the Knight's backwards walk in its forward locomotion (../shared)
#   --allow          the mismatch accepted knowingly: the bake runs, the warning says "allowed",
#                    and the moonwalk it makes shows in puppet-run's signed delivered speed
#   unknown --allow  a usage error with a did-you-mean
# Then the two committed characters made for this (tools/gen): the -Z puppet is found to walk
# -z and turned, the quadruped gets its four paws; every clip within 2% of its design speed
# (content/*/design.json, written by puppet-gen); and puppet-run says n/a (exit 3) when a
# trace never grabs the character.
set -u
bake=${1:?puppet-bake}; run=${2:?puppet-run}; src=${3:?source dir}; work=${4:?work dir}; shared=${5:-$src/../shared}
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok   $*"; }
rm -rf "$work"; mkdir -p "$work"
puppet="$src/content/puppet/puppet.glb"
if [ ! -f "$puppet" ]; then echo "skip: $puppet absent (run puppet-gen)"; exit 77; fi

manifest() { # NAME CHARACTER-BLOCK POINTS -> $work/NAME.bake.yaml on the puppet
  cat >"$work/$1.bake.yaml" <<YAML
version: 1
character:
  source: $puppet
$2
clips: {idle: idle, walk: walk, run: run}
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured}]
    points: $3
    grid: 9
meshes: {enabled: false}
YAML
}
refused() { # NAME CLASS NEEDLE [extra args]: exit 1, error[CLASS] with the needle, nothing written
  local name=$1 cls=$2 needle=$3; shift 3
  printf 'PREVIOUS PACK' >"$work/$name.pack"
  "$bake" "$work/$name.bake.yaml" -o "$work/$name.pack" --report "$work/$name.report.json" -q "$@" \
      >"$work/$name.out" 2>"$work/$name.err"; local rc=$?
  if [ $rc -eq 1 ] && grep -q "error\[$cls\]" "$work/$name.err" && grep -qF -- "$needle" "$work/$name.err" &&
     [ "$(cat "$work/$name.pack")" = "PREVIOUS PACK" ] && [ ! -e "$work/$name.report.json" ] &&
     ! ls -a "$work" | grep -q "tmp-"; then
    ok "$cls refused: $(grep "error\[$cls\]" "$work/$name.err" | head -1 | cut -c1-160)..."
  else
    fail "$name: rc $rc (want 1, error[$cls], '$needle', previous pack intact); stderr: $(cat "$work/$name.err")"
  fi
}
std_points='[{clip: idle, at: [0]}, {clip: walk, at: [0.5]}, {clip: run, at: [1]}]'

manifest head "  feet: [head, foot_r]" "$std_points"
refused head foot-off-ground "foot 'head' never comes near the ground"
grep -q "$work/head.bake.yaml:[0-9]*:[0-9]*: foot 'head'" "$work/head.err" && ok "foot-off-ground names file:line:col" \
  || fail "foot-off-ground has no position: $(cat "$work/head.err")"

manifest standing "" '[{clip: idle, at: [0]}, {clip: idle, at: [0.5]}, {clip: run, at: [1]}]'
refused standing standing-clip "clip 'idle' is placed at speed = 0.5"

manifest order "" '[{clip: idle, at: [0]}, {clip: run, at: [0.5]}, {clip: walk, at: [1]}]'
refused order speed-order "clip 'run' at 0.5 measures"

manifest facing_x "  forward: +x" "$std_points"
refused facing_x facing-mismatch "character.forward is +x but clip 'walk' walks +z"

manifest facing "  forward: -z" "$std_points"
refused facing facing-mismatch "character.forward is -z but clip 'walk' walks +z"
grep -q "facing.bake.yaml:[0-9]*:[0-9]*: character.forward" "$work/facing.err" && ok "facing-mismatch names file:line:col" \
  || fail "facing-mismatch has no position"

# --allow: accepted knowingly; the turned puppet then moonwalks, and the signed delivered
# speed (along the requested direction) says so
"$bake" "$work/facing.bake.yaml" -o "$work/allowed.pack" --allow facing-mismatch >"$work/allowed.out" 2>"$work/allowed.err"; rc=$?
if [ $rc -eq 0 ] && grep -q "warning\[facing-mismatch\] (allowed)" "$work/allowed.err" && [ -s "$work/allowed.pack" ]; then
  ok "--allow facing-mismatch bakes, warning marked allowed"
else
  fail "--allow facing-mismatch: rc $rc: $(cat "$work/allowed.err")"
fi
"$bake" "$work/facing.bake.yaml" -o "$work/x.pack" --allow facing-mismach >/dev/null 2>"$work/allow_typo.err"; rc=$?
{ [ $rc -eq 2 ] && grep -q "did you mean 'facing-mismatch'" "$work/allow_typo.err" && [ ! -e "$work/x.pack" ]; } \
  && ok "--allow with a typo: usage error, did you mean" || fail "--allow typo: rc $rc $(cat "$work/allow_typo.err")"
sm="$src/content/puppet/traces/locomotion_only.sm.yaml"
manifest plain "" "$std_points"
"$bake" "$work/plain.bake.yaml" -o "$work/plain.pack" --report "$work/plain.report.json" -q || fail "plain puppet bake"
height=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['skeleton']['height'])" "$work/plain.report.json")
python3 "$src/content/puppet/traces/make_traces.py" --sweep "$work/sweep.trace" 0.4,0.7,1.2 --height "$height"
for p in plain allowed; do
  "$run" "$work/$p.pack" --sm "$sm" --trace "$work/sweep.trace" --metrics-json "$work/$p.metrics.json" \
      --out "$work/$p.jsonl" --quiet || fail "puppet-run $p"
done
python3 - "$work/plain.jsonl" "$work/allowed.jsonl" <<'PY' && ok "moonwalk shows: delivered speed negative when the turn is forced" || fail "moonwalk not visible in delivered speed"
import json, statistics, sys
def med(path):
    d = [f["delivered_speed"] for f in map(json.loads, open(path)) if f["delivered_speed"] is not None and f["requested_speed"] > 0.5]
    return statistics.median(d)
good, bad = med(sys.argv[1]), med(sys.argv[2])
print("  median delivered speed while asked for > 0.5 m/s: as detected %+.3f m/s, turned the wrong way %+.3f m/s" % (good, bad))
sys.exit(0 if good > 0.5 and bad < -0.3 else 1)
PY

# ---- the Knight's backwards walk among its forward clips (../shared) ------------------------
knight="$shared/data/kaykit-knight/Knight.glb"
if [ -f "$knight" ]; then
  cat >"$work/back.bake.yaml" <<YAML
version: 1
character: {source: $knight}
clips: {idle: Idle, walk: Walking_A, back: Walking_Backwards, run: Running_A}
blend_spaces:
  locomotion:
    axes: [{name: speed, kind: measured}]
    points: [{clip: idle, at: [0]}, {clip: back, at: [0.3]}, {clip: walk, at: [0.6]}, {clip: run, at: [1]}]
    grid: 9
meshes: {enabled: false}
YAML
  refused back facing-disagree "clip 'back' walks -z"
else
  echo "skip: Knight absent (facing-disagree on real data)"
fi

# ---- the committed characters: facing, feet, design speeds ----------------------------------
check_design() { # MANIFEST DESIGN FEET FORWARD TURNED
  local m=$1 design=$2 feet=$3 fwd=$4 turned=$5 name; name=$(basename "$m" .bake.yaml)
  "$bake" "$m" -o "$work/$name.pack" --report "$work/$name.report.json" -q 2>"$work/$name.err" || { fail "$name bake: $(cat "$work/$name.err")"; return; }
  python3 - "$work/$name.report.json" "$design" "$feet" "$fwd" "$turned" <<'PY' && ok "$name: feet, facing and design speeds" || fail "$name: feet/facing/speeds"
import json, sys
rep = json.load(open(sys.argv[1])); design = json.load(open(sys.argv[2]))
feet, fwd, turned = sys.argv[3].split(","), sys.argv[4], float(sys.argv[5])
ok = True
got = rep["skeleton"]["feet"]
print("  feet %s (%s), walks %s in the source (%s), turned %g degrees" % (got, rep["skeleton"]["feet_source"],
      rep["character"]["forward_found"], rep["character"]["forward_source"], rep["character"]["turned_degrees"]))
if got != feet: print("  FAILED: feet, want %s" % feet); ok = False
if rep["character"]["forward_found"] != fwd or abs(rep["character"]["turned_degrees"] - turned) > 0.01:
    print("  FAILED: facing"); ok = False
for d in design["clips"]:
    if "design_speed" not in d or d["name"] not in rep["clips"]: continue  # one-shots have no design speed
    name, want = d["name"], d["design_speed"]
    m = rep["clips"][name]["measured_speed"]
    err = abs(m - want) / want if want > 0 else abs(m)
    print("  %-14s design %.4f m/s, measured %.4f (%.2f%%)" % (name, want, m, 100 * err if want > 0 else 0))
    if (want > 0 and err > 0.02) or (want == 0 and m > 0.01): print("  FAILED: %s" % name); ok = False
sys.exit(0 if ok else 1)
PY
}
check_design "$src/content/puppet_negz/puppet_negz.bake.yaml" "$src/content/puppet_negz/design.json" foot_l,foot_r -z 180
check_design "$src/content/quadruped/quadruped.bake.yaml" "$src/content/quadruped/design.json" \
  front_paw_l,front_paw_r,hind_paw_l,hind_paw_r +z 0

# ---- speed sweeps on the committed characters, phone sized to each (make_traces.py --height) --
# Measured (mean foot skate of the animation, cm/s; lookup / baseline / thresholds; after foot IK):
#   quadruped 0.3-2.4 m/s   3.02 / 14.46 (4.8x) / 2.81 (0.93x); after IK 1.03 / 10.12 / 1.30
#   -Z puppet  speed_sweep.trace: the same frames as the puppet baked facing +Z (it is turned)
sweep_check() { # NAME LEVELS CONDITIONS [TRACE]: the sweep sized to the character, or TRACE
  local name=$1 levels=$2 cond=$3 trace=${4:-} h
  if [ -z "$trace" ]; then
    h=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['skeleton']['height'])" "$work/$name.report.json")
    trace="$work/$name.sweep.trace"
    python3 "$src/content/puppet/traces/make_traces.py" --sweep "$trace" "$levels" --height "$h"
  fi
  "$run" "$work/$name.pack" --sm "$sm" --trace "$trace" --metrics-json "$work/$name.sweep.json" \
      --out "$work/$name.sweep.jsonl" --quiet || { fail "$name sweep: puppet-run"; return; }
  python3 - "$work/$name.sweep.json" "$name" "$cond" <<'PY' && ok "$name sweep" || fail "$name sweep"
import json, sys
m = json.load(open(sys.argv[1])); name = sys.argv[2]
look, base, thr = (m[k]["foot_skate_mean_cm_s"] for k in ("lookup", "baseline", "thresholds"))
fl, fb, ft = (m[k]["final_skate_mean_cm_s"] for k in ("lookup", "baseline", "thresholds"))
el, eb, et = (m[k]["speed_error_mean_pct"] for k in ("lookup", "baseline", "thresholds"))
print("  %s: skate lookup %.2f, baseline %.2f (%.2fx), thresholds %.2f (%.2fx) cm/s; after IK %.2f / %.2f / %.2f; "
      "speed error %.2f / %.2f / %.2f %%" % (name, look, base, base / look, thr, thr / look, fl, fb, ft, el, eb, et))
ok = True
for c in sys.argv[3].split(";"):
    if not eval(c): print("  FAILED: " + c); ok = False
sys.exit(0 if ok else 1)
PY
}
sweep_check quadruped 0.3,0.55,0.9,1.2,1.8,2.4 "look * 3 < base; fl < ft; fl * 5 < fb; el < et; el * 2 < eb"
# the -Z puppet against the puppet itself: same manifest but for the source, the puppet's own
# speed sweep (its height axis wants the committed phone height)
"$bake" "$src/content/puppet/puppet.bake.yaml" -o "$work/puppet_full.pack" -q || fail "puppet bake"
sweep_check puppet_full - "look * 4 < base; look < thr" "$src/content/puppet/traces/speed_sweep.trace"
sweep_check puppet_negz - "look * 4 < base; look < thr" "$src/content/puppet/traces/speed_sweep.trace"
python3 - "$work/puppet_full.sweep.jsonl" "$work/puppet_negz.sweep.jsonl" <<'PY' && ok "-Z puppet turned: its frames equal the +Z puppet's" || fail "-Z puppet frames differ from the puppet's"
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]; b = [json.loads(l) for l in open(sys.argv[2])]
# float rounding in the turned data moves a few stance-foot choices at ties: a frame or two
# of delivered speed differ by a few cm/s; every figure stays the same. The 16-bit dense grid
# (LOOK v4) turns that rounding noise into one 1/65535 step of p where a sample straddles a
# step (3% of the samples): 96.7% of the frames within 1 mm/s (99.2% with f32 grids).
# Compact clips (clip_compact_tolerance 0.4 mm in both manifests) quantise the turned data on
# their own: each puppet's joints are within 0.4 mm of its float clips, not of each other's
# rounding, so a stance foot's step between two 60 Hz frames may differ by up to 0.8 mm (48
# mm/s in one frame); measured: median 0.06 mm/s, 91.8% within 1 mm/s, 96.3% within 2 mm/s
diff = [abs(fa["delivered_speed"] - fb["delivered_speed"]) for fa, fb in zip(a, b)
        if fa["delivered_speed"] is not None and fb["delivered_speed"] is not None]
close = sum(d < 2e-3 for d in diff) / max(1, len(diff))
same_states = [f["state"] for f in a] == [f["state"] for f in b]
print("  %d frames, states equal: %s, delivered speed within 2 mm/s on %.1f%% of frames (largest %.3f m/s)" % (
      len(a), same_states, 100 * close, max(diff) if diff else 0))
sys.exit(0 if len(a) == len(b) and same_states and close > 0.95 else 1)
PY

# ---- metrics of nothing: a trace made for a 1.6 m character never grabs the 0.6 m quadruped --
python3 "$src/content/puppet/traces/make_traces.py" --sweep "$work/tall.trace" 0.4,0.7 --height 1.6
"$run" "$work/quadruped.pack" --sm "$sm" --trace "$work/tall.trace" --metrics --metrics-json "$work/none.json" \
    >"$work/none.out" 2>"$work/none.err"; rc=$?
if [ $rc -eq 3 ] && grep -q "n/a" "$work/none.out" && grep -q "never held" "$work/none.err" &&
   python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['lookup']; sys.exit(0 if m['foot_skate_mean_cm_s'] is None and 'never held' in m['skate_na'] else 1)" "$work/none.json"; then
  ok "metrics of nothing: n/a with the reason, exit 3"
else
  fail "metrics of nothing: rc $rc; $(cat "$work/none.out" "$work/none.err")"
fi

echo "$fails failed"
[ $fails -eq 0 ]
