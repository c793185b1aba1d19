#!/usr/bin/env bash
# real_sweep_test.sh PUPPET_BAKE PUPPET_RUN SOURCE_DIR WORK_DIR
# Real characters from ../shared/data baked by puppet-bake, each replaying a standing speed
# sweep scaled to its own speeds (make_traces.py --sweep: 1 s ramps, 2 s holds, up the
# levels and back down to a stop) through the locomotion-only machine
# (content/puppet/traces/locomotion_only.sm.yaml: stride matching 1.5, foot IK). Every
# mapping runs the same runtime; only u -> p differs. Measured (mean foot skate of the
# animation, cm/s; lookup / baseline / thresholds):
#   KayKit Knight   0.4-2.5 m/s   3.92 / 19.21 (4.9x) / 4.69 (1.2x); after foot IK 0.01 / 10.56 / 0.15
#   KayKit medium   0.4-2.5 m/s   3.50 / 13.35 (3.8x) / 3.70 (1.06x); after foot IK 0.21 / 7.02 / 0.14
#   Quaternius      0.8-3.8 m/s  10.39 / 20.06 (1.9x) / 17.57 (1.7x); no leg chain for the IK
#   RobotExpressive 1.5-5.8 m/s  16.99 / 17.33 (1.0x) / 36.27 (2.1x); no leg chain for the IK
# The bounds below sit under those figures with a margin. The RobotExpressive pack must
# also have a monotone speed curve (registration by contact events; 0.875 of its probe
# steps rose with phase sync). Skips (77) when ../shared/data is absent.
set -euo pipefail
bake=$1 run=$2 src=$3 work=$4
data="$src/../shared/data"
if [[ ! -f $data/kaykit-knight/Knight.glb ]]; then echo "skip: $data absent"; exit 77; fi
mkdir -p "$work"
sm="$src/content/puppet/traces/locomotion_only.sm.yaml"

# sweep NAME MANIFEST LEVELS: bake, write the trace, replay with metrics
sweep() {
  "$bake" "$src/tests/bake/data/$2" -o "$work/$1.pack" -j 2 -q --report "$work/$1.report.json"
  python3 "$src/content/puppet/traces/make_traces.py" --sweep "$work/$1.trace" "$3"
  "$run" "$work/$1.pack" --sm "$sm" --trace "$work/$1.trace" --metrics --metrics-json "$work/$1.json"
}

check() { # NAME: python bounds on $work/NAME.json (m) and the bake report (rep)
  python3 - "$work/$1.json" "$work/$1.report.json" "$1" "$2" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); rep = json.load(open(sys.argv[2])); name = sys.argv[3]
look, base, thr = (m[k]["foot_skate_mean_cm_s"] for k in ("lookup", "baseline", "thresholds"))
fl, fb, ft = (m[k]["final_skate_mean_cm_s"] for k in ("lookup", "baseline", "thresholds"))
mono = rep["blend_spaces"]["locomotion"]["probes"]["speed_monotone_ratio"]
print("%s: skate lookup %.2f, baseline %.2f (%.2fx), thresholds %.2f (%.2fx) cm/s; after IK %.2f / %.2f / %.2f; "
      "speed curve monotone %.3f" % (name, look, base, base / look, thr, thr / look, fl, fb, ft, mono))
ok = m["lookup"]["skate_samples"] > 500
for cond in sys.argv[4].split(";"):
    if not eval(cond):
        print("  FAILED: " + cond); ok = False
sys.exit(0 if ok else 1)
PY
}

sweep knight knight.bake.yaml 0.4,1,1.7,2.5
check knight "look * 4.0 <= base; look < thr; fl < 0.1; fl * 20 < fb; fl < ft"
if [[ -f $data/kaykit-rig-medium/mannequin/manny_med_mod.gltf ]]; then
  sweep kaykit kaykit_medium.bake.yaml 0.4,1,1.7,2.5
  check kaykit "look * 3.0 <= base; look < thr; fl < 0.3 * look; fl * 10 < fb"
fi
if [[ -f $data/quaternius-character/Character.glb ]]; then
  sweep quaternius quaternius.bake.yaml 0.8,1.8,2.8,3.8
  check quaternius "look * 1.5 <= base; look * 1.4 <= thr"
fi
if [[ -f $data/robot-expressive/RobotExpressive.glb ]]; then
  sweep robot robot.bake.yaml 1.5,3,4.5,5.8
  check robot "look <= 1.05 * base; look * 1.8 <= thr; mono == 1.0; m['lookup']['speed_error_mean_pct'] < m['thresholds']['speed_error_mean_pct']"
fi
