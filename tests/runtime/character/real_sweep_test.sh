#!/usr/bin/env bash
# real_sweep_test.sh PUPPET_BAKE PUPPET_RUN SOURCE_DIR WORK_DIR
# A real character from ../shared/data (three.js RobotExpressive: walk 4.3 m/s, run
# 6.4 m/s as measured by the bake) baked by puppet-bake, then a standing speed sweep
# scaled to its speeds (make_traces.py --sweep) replayed by puppet-run with the
# locomotion-only machine: the lookup must beat both baselines on mean foot skate by 2x
# (measured 2.6x against baseline and 3.1x against thresholds) and deliver less speed
# error than thresholds. Then the KayKit medium rig (0.4-2.5 m/s; legs foot <- knee <- hip)
# with foot IK: the output pose's skate must be well below the animation's (measured 5.2
# against 9.4 cm/s) and 3x below the baseline's output (23.6). Skips (77) when
# ../shared/data is absent.
set -euo pipefail
bake=$1 run=$2 src=$3 work=$4
data="$src/../shared/data/robot-expressive/RobotExpressive.glb"
if [[ ! -f $data ]]; then echo "skip: $data absent"; exit 77; fi
mkdir -p "$work"
"$bake" "$src/tests/bake/data/robot.bake.yaml" -o "$work/robot.pack" -j 2 -q
python3 "$src/content/puppet/traces/make_traces.py" --sweep "$work/robot_sweep.trace" 1.5,3,4.5,5.8
"$run" "$work/robot.pack" --sm "$src/content/puppet/traces/locomotion_only.sm.yaml" \
    --trace "$work/robot_sweep.trace" --metrics --metrics-json "$work/robot_metrics.json"
python3 - "$work/robot_metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
look, base, thr = (m[k]["foot_skate_mean_cm_s"] for k in ("lookup", "baseline", "thresholds"))
print("robot sweep: skate lookup %.2f, baseline %.2f (%.2fx), thresholds %.2f (%.2fx) cm/s"
      % (look, base, base / look, thr, thr / look))
ok = look * 2.0 <= base and look * 2.0 <= thr
ok = ok and m["lookup"]["speed_error_mean_pct"] < m["thresholds"]["speed_error_mean_pct"]
ok = ok and m["lookup"]["skate_samples"] > 500
sys.exit(0 if ok else 1)
PY
kk="$src/../shared/data/kaykit-rig-medium/mannequin/manny_med_mod.gltf"
if [[ -f $kk ]]; then
  "$bake" "$src/tests/bake/data/kaykit_medium.bake.yaml" -o "$work/kaykit.pack" -j 2 -q
  python3 "$src/content/puppet/traces/make_traces.py" --sweep "$work/kaykit_sweep.trace" 0.4,1,1.7,2.5
  "$run" "$work/kaykit.pack" --sm "$src/content/puppet/traces/locomotion_only.sm.yaml" \
      --trace "$work/kaykit_sweep.trace" --metrics --metrics-json "$work/kaykit_metrics.json"
  python3 - "$work/kaykit_metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
anim, out = m["lookup"]["foot_skate_mean_cm_s"], m["lookup"]["final_skate_mean_cm_s"]
base = m["baseline"]["final_skate_mean_cm_s"]
print("kaykit sweep: lookup skate %.2f animation, %.2f after foot IK; baseline after IK %.2f (%.1fx)"
      % (anim, out, base, base / out))
sys.exit(0 if (out < 0.7 * anim and out * 3.0 <= base) else 1)
PY
fi
