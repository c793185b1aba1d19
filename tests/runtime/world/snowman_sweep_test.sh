#!/usr/bin/env bash
# snowman_sweep_test.sh PUPPET_GEN PUPPET_BAKE PUPPET_RUN SOURCE_DIR WORK_DIR
# Speeds from proportions (issue 14): snowmen of bottom radius 0.2 / 0.35 / 0.5 m (middle
# 5/7, head 1/2 of it; legs 4 x the radius x the puppet's) replay a standing speed sweep
# scaled to their size (make_traces.py --sweep: levels 0.4, 1.0, 1.6, 2.1 m/s x s, the
# phone sized to the skeleton, s = r / 0.35) through the locomotion-only machine (stride
# matching 1.5, foot IK), two ways:
#   scaled  the reference pack (content/snowman/snowman.bake.yaml, 0.35 m) played with
#           puppet-run --scale s (pp_character_desc.scale: the lookup reads speeds / s)
#   baked   a pack baked from a rig generated at that size (puppet-gen --snowman-rig),
#           its height axis scaled alike
# each with the two baselines (linear map, per-clip thresholds) in the same run.
# Measured (mean foot skate of the animation cm/s, lookup / baseline / thresholds; speed
# error %; per-hold delivered speed):
#   r 0.2   scaled 1.17 / 2.42 / 1.95, error 1.35 / 7.95 / 5.81; baked 1.15 / 2.42 / 1.95, 1.32 / 7.96 / 5.91
#   r 0.35  the same pack both ways: 2.10 / 4.20 / 3.42, error 1.9 / 8.6 / 7.2
#   r 0.5   scaled 3.06 / 6.04 / 4.87, error 2.52 / 9.21 / 8.56; baked 3.17 / 6.04 / 4.87, 2.56 / 9.22 / 8.56
# The scaled reference matches a bake at every size (skate within 4%, error within 0.1
# point), so one bake serves any snowman the player rolls: that is what the runtime does
# (pp_snowman_fit.scale). Asserted here: scaled within 10% (+0.05 cm/s) of baked and
# within 0.5 point of its speed error; the lookup below both baselines in skate and speed
# error; skate per unit of size (cm/s / s) within 15% across the sizes (the same motion,
# scaled); every hold's median delivered speed within 4% of the requested one.
set -euo pipefail
gen=$1 bake=$2 run=$3 src=$4 work=$5
rm -rf "$work"; mkdir -p "$work"; cd "$work"
sm="$src/content/puppet/traces/locomotion_only.sm.yaml"
"$bake" "$src/content/snowman/snowman.bake.yaml" -o ref.pack -j 2 -q --report ref.report.json
height=$(python3 -c "import json; print(json.load(open('ref.report.json'))['skeleton']['height'])")
for r in 0.2 0.35 0.5; do
  s=$(python3 -c "print(repr($r / 0.35))")
  mkdir -p "r$r"
  "$gen" --snowman-rig --bottom "$r" --middle "$(python3 -c "print($r * 5 / 7)")" --head "$(python3 -c "print($r / 2)")" \
      -o "r$r/snowman_rig.glb" -q
  python3 - "$src/content/snowman/snowman.bake.yaml" "r$r/snowman.bake.yaml" "$s" <<'PY'
import sys
text, s = open(sys.argv[1]).read(), float(sys.argv[3])
old = "range: [0.56, 1.68]"
if old not in text: sys.exit("snowman.bake.yaml: the height axis is no longer " + old + ": update this test")
open(sys.argv[2], "w").write(text.replace(old, "range: [%.6g, %.6g]" % (0.56 * s, 1.68 * s)))
PY
  "$bake" "r$r/snowman.bake.yaml" -o "r$r.pack" -j 2 -q
  levels=$(python3 -c "print(','.join('%.4g' % (v * $s) for v in (0.4, 1.0, 1.6, 2.1)))")
  echo "$levels" > "r$r.levels"
  python3 "$src/content/puppet/traces/make_traces.py" --sweep "r$r.trace" "$levels" --height "$(python3 -c "print($height * $s)")"
  "$run" ref.pack --sm "$sm" --trace "r$r.trace" --scale "$s" --metrics-json "scaled$r.json" --out "scaled$r.jsonl" --quiet
  "$run" "r$r.pack" --sm "$sm" --trace "r$r.trace" --metrics-json "baked$r.json" --out "baked$r.jsonl" --quiet
done
python3 - <<'PY'
import json, statistics
ok = True
def check(cond, what):
    global ok
    if not cond:
        print("  FAILED: " + what); ok = False
def holds(path, levels):
    frames = [json.loads(l) for l in open(path)]
    out = []
    for i, lv in enumerate(levels + levels[-2::-1]):
        t0, t1 = 2.5 + 3 * i, 4.0 + 3 * i
        d = [f["delivered_speed"] for f in frames if t0 <= f["t"] < t1 and f["delivered_speed"] is not None]
        q = [f["requested_speed"] for f in frames if t0 <= f["t"] < t1]
        req = sum(q) / len(q)
        out.append((req, statistics.median(d) if d else float("nan"), len(d)))
    return out
print("| bottom radius | way | skate lookup / baseline / thresholds (cm/s) | after foot IK | speed error lookup / baseline / thresholds (%) | worst hold |")
print("| --- | --- | --- | --- | --- | --- |")
per_size = []
for r in ("0.2", "0.35", "0.5"):
    s = float(r) / 0.35
    levels = [float(v) for v in open("r%s.levels" % r).read().strip().split(",")]
    m = {w: json.load(open("%s%s.json" % (w, r))) for w in ("scaled", "baked")}
    for w in ("scaled", "baked"):
        k = m[w]
        sk = [k[x]["foot_skate_mean_cm_s"] for x in ("lookup", "baseline", "thresholds")]
        fi = [k[x]["final_skate_mean_cm_s"] for x in ("lookup", "baseline", "thresholds")]
        er = [k[x]["speed_error_mean_pct"] for x in ("lookup", "baseline", "thresholds")]
        hs = holds("%s%s.jsonl" % (w, r), levels)
        worst = max(hs, key=lambda h: abs(h[1] - h[0]) / h[0])
        werr = 100.0 * (worst[1] - worst[0]) / worst[0]
        print("| %s m (s %.3f) | %s | %.2f / %.2f (%.2fx) / %.2f (%.2fx) | %.3f / %.3f / %.3f | %.2f / %.2f / %.2f | %.3f m/s: %+.2f%% |" %
              (r, s, w, sk[0], sk[1], sk[1] / sk[0], sk[2], sk[2] / sk[0], fi[0], fi[1], fi[2], er[0], er[1], er[2], worst[0], werr))
        check(k["lookup"]["skate_samples"] > 500, "%s %s: too few skate samples" % (r, w))
        check(sk[0] * 1.3 < sk[1] and sk[0] * 1.2 < sk[2], "%s %s: the lookup skates less than both baselines" % (r, w))
        check(er[0] < er[1] and er[0] < er[2], "%s %s: the lookup's speed error below both baselines" % (r, w))
        check(all(abs(h[1] - h[0]) <= 0.04 * h[0] and h[2] > 20 for h in hs), "%s %s: every hold within 4%%" % (r, w))
    a, b = m["scaled"]["lookup"], m["baked"]["lookup"]
    check(abs(a["foot_skate_mean_cm_s"] - b["foot_skate_mean_cm_s"]) <= 0.1 * b["foot_skate_mean_cm_s"] + 0.05,
          "%s: scaled skate within 10%% of baked" % r)
    check(abs(a["speed_error_mean_pct"] - b["speed_error_mean_pct"]) <= 0.5, "%s: scaled speed error within 0.5 point of baked" % r)
    per_size.append(a["foot_skate_mean_cm_s"] / s)
print("skate / scale (cm/s per unit of size): " + ", ".join("%.3f" % v for v in per_size))
check(max(per_size) <= 1.15 * min(per_size), "skate per unit of size within 15% across the sizes")
raise SystemExit(0 if ok else 1)
PY
