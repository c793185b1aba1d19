#!/usr/bin/env bash
# real_sweep_test.sh PUPPET_BAKE PUPPET_RUN SOURCE_DIR WORK_DIR
# Real characters from ../shared/data baked by puppet-bake, each replaying a standing speed
# sweep scaled to its own speeds (make_traces.py --sweep: 1 s ramps, 2 s holds, up the
# levels and back down to a stop) through the locomotion-only machine
# (content/puppet/traces/locomotion_only.sm.yaml: stride matching 1.5, foot IK). Every
# mapping runs the same runtime; only u -> p differs. Measured (mean foot skate of the
# animation, cm/s; lookup / baseline / thresholds):
#   KayKit Knight   0.4-2.5 m/s   3.98 / 28.40 (7.1x) / 5.22 (1.31x); after foot IK 0.49 / 23.66 / 0.64
#   KayKit medium   0.4-2.5 m/s   3.39 / 24.74 (7.3x) / 3.91 (1.15x); after foot IK 0.48 / 19.90 / 0.61
#   Quaternius      0.8-3.8 m/s   7.62 / 27.00 (3.5x) / 11.96 (1.57x); after foot IK 3.14 / 17.73 / 7.35
#   RobotExpressive 1.5-5.8 m/s  15.52 / 17.01 (1.10x) / 36.69 (2.36x); after foot IK 6.34 / 3.16 / 16.34
# (Quaternius and RobotExpressive have IK-target feet: Foot.L under the root, the leg
# UpperLeg.L > LowerLeg.L under the body; the foot IK bends that leg and moves the foot)
# The Knight carries the issue's target (5x against the baseline, better than
# thresholds) and its delivered speed, the median per hold, must be within 4% of the
# requested one (measured within 0.7%). The other bounds sit under the figures with a
# margin. The RobotExpressive pack must also have a monotone speed curve (registration by
# contact events; 0.875 of its probe steps rose with phase sync). Skips (77) when
# ../shared/data is absent.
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
  "$run" "$work/$1.pack" --sm "$sm" --trace "$work/$1.trace" --metrics --metrics-json "$work/$1.json" \
      --out "$work/$1.jsonl"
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
check knight "look * 6.0 <= base; look * 1.15 < thr; fl < 0.2 * look; fl * 20 < fb; fl < ft"
# delivered speed per hold (the sweep's holds: levels up and back down, 2 s each after a
# 1 s ramp; the last 1.5 s of each)
python3 - "$work/knight.jsonl" 0.4,1,1.7,2.5 <<'PY'
import json, statistics, sys
frames = [json.loads(l) for l in open(sys.argv[1])]
levels = [float(v) for v in sys.argv[2].split(",")]
ok = True
for i, lv in enumerate(levels + levels[-2::-1]):
    t0, t1 = 2.5 + 3 * i, 4.0 + 3 * i
    d = [f["delivered_speed"] for f in frames if t0 <= f["t"] < t1 and f["delivered_speed"] is not None]
    r = [f["requested_speed"] for f in frames if t0 <= f["t"] < t1]
    req, med = sum(r) / len(r), statistics.median(d)
    err = 100.0 * (med - req) / req
    print("knight hold %.1f m/s: requested %.3f, delivered %.3f (%+.1f%%), %d samples" % (lv, req, med, err, len(d)))
    ok = ok and abs(err) <= 4.0 and len(d) > 20 and all(f["inside"] for f in frames if t0 <= f["t"] < t1)
sys.exit(0 if ok else 1)
PY
if [[ -f $data/kaykit-rig-medium/mannequin/manny_med_mod.gltf ]]; then
  sweep kaykit kaykit_medium.bake.yaml 0.4,1,1.7,2.5
  check kaykit "look * 6.0 <= base; look * 1.05 < thr; fl < 0.3 * look; fl * 10 < fb"
fi
if [[ -f $data/quaternius-character/Character.glb ]]; then
  sweep quaternius quaternius.bake.yaml 0.8,1.8,2.8,3.8
  check quaternius "look * 2.5 <= base; look * 1.35 <= thr; fl < 0.5 * look"
fi
if [[ -f $data/robot-expressive/RobotExpressive.glb ]]; then
  sweep robot robot.bake.yaml 1.5,3,4.5,5.8
  check robot "look <= base; look * 2.0 <= thr; mono == 1.0; fl < 0.6 * look; m['lookup']['speed_error_mean_pct'] < m['thresholds']['speed_error_mean_pct']"
fi
