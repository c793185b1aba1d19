#!/usr/bin/env bash
# snowman_alive_test.sh PUPPET_RUN PUPPET_PACK SNOWMAN_PACK SRC WORK: the snowman comes alive
# (issue 14, paper 4; runtime/character/pp_snowmen.h). content/puppet/traces/snowman_alive.trace
# on content/scenes/snowman.scene.yaml (made by make_traces.py): the phone stacks three balls
# (0.35 / 0.25 / 0.15 m), lets go at 8 s; the stack stands its wake (0.5 s) and comes alive as
# a reference snowman (scale 1) where the base stood; the phone grabs it (the touch goes to
# the character in focus: the puppet, 2.5 m aside, is never held) and it walks, crouches,
# jumps, then builds a second, smaller snowman: it rolls ball_roll (the puppet's machine:
# roll) from 0.15 to 0.3 m, steps aside, and the phone stacks two balls on the rolled one,
# which comes alive at scale 0.3 / 0.35. Checked: the state sequences of the puppet and of
# both snowmen; the time from the first ball moved (1 s) to the living snowman (7.5 s:
# alive at 8.5 s) and the second's birth (49.5 s, 0.5 s after its head); their balls are
# the world's objects every frame, on their bodies (the bottom ball at the pelvis, clear of
# the floor once it has stood up: over 0.5 s the balls rise from the stack to the body, at
# most 2 cm a frame); the crouch as deep as the scaled crouched_walk (height parameter 0.125 <=
# 0.2); the rolled ball at its 0.3 m bound; the first snowman's foot skate within the speed
# sweep's at its size (the lookup's 2.10 cm/s mean at r 0.35, ctest -R snowman_sweep,
# +20%: bound 2.5; measured 2.13, baseline 4.20) and after foot IK under 0.75 cm/s
# (measured 0.52: the turns of its side step; the sweep's 0.005 has none); the motion limits of the snowman scenarios
# (accel 3.5x, turn 4x, speed 6x the clips' own at its size) for the puppet and the first snowman; the rerun
# is bitwise identical; the trace is make_traces.py's.
set -u
run=${1:?puppet-run}; pack=${2:?puppet pack}; spack=${3:?snowman pack}; src=${4:?src}; work=${5:?work}
[ -f "$pack" ] && [ -f "$spack" ] || { echo "SKIP: packs not baked"; exit 77; }
mkdir -p "$work"
pass=0; fail=0
ok() { echo "ok   $*"; pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }
sm="$src/content/puppet/puppet.sm.yaml"; t="$src/content/puppet/traces/snowman_alive.trace"
scene="$src/content/scenes/snowman.scene.yaml"
log=$("$run" "$pack" --sm "$sm" --trace "$t" --scene "$scene" --snowman-pack "$spack" --out "$work/a.jsonl" \
          --motion-limit accel=3.5,turn=4,speed=6 2>&1)
rc=$?
printf '%s\n' "$log" | grep -E 'states:|snowman:' | sed 's/^/  /'
[ $rc -eq 0 ] && ok "within the motion limits (the puppet and the first snowman)" || { bad "puppet-run rc $rc"; printf '%s\n' "$log" | tail -20; }
got=$(printf '%s\n' "$log" | sed -n 's/^.*trace: .*states: \([^ ]*\)$/\1/p' | head -1)
[ "$got" = locomotion ] && ok "puppet: $got" || bad "puppet states '$got', expected locomotion"
sgot=$(printf '%s\n' "$log" | sed -n 's/.*snowman: alive.*states: \([^ ]*\)$/\1/p' | head -1)
[ "$sgot" = "locomotion>jump>locomotion>roll>locomotion" ] && ok "snowman: $sgot" || bad "snowman states '$sgot'"
printf '%s\n' "$log" | grep -qxF "  snowman 2: alive at 49.500 s, scale 0.8571; states: locomotion" \
  && ok "the second snowman: alive at 49.5 s, scale 0.8571" || bad "the second snowman"
printf '%s\n' "$log" | grep -qF "snowman: alive at 8.500 s, 7.500 s after the first ball was rolled or moved (at 1.000 s); scale 1.0000" \
  && ok "alive 7.5 s after the first ball moved, 0.5 s after the last let go" || bad "time to the living snowman"
python3 - "$work/a.jsonl" <<'PY' && ok "frames: balls on the body, crouch, skate, the puppet never held" || bad "frames"
import json, math, sys
F = [json.loads(l) for l in open(sys.argv[1])]
err = []
S = [(f, f["snowmen"][0]) for f in F if f.get("snowmen") and f["snowmen"][0]["state"]]
if len(S) < 1000: err.append("only %d snowman frames" % len(S))
worst = 0.0
for f, s in S:
    for i in range(3):   # its balls are the world's objects, held as its body (held_by 9)
        o = f["objects"][i]
        worst = max(worst, max(abs(a - b) for a, b in zip(s["balls"][i], o[:3])))
        if o[4] != 9: err.append("ball %d not its body at %.3f" % (i, f["t"])); break
    if f["t"] - s["born"] > 0.55 and s["balls"][0][1] - 0.35 < 0.05 * 0.35:
        err.append("bottom ball on the floor at %.3f" % f["t"])
    if not (s["balls"][0][1] < s["balls"][1][1] < s["balls"][2][1]): err.append("balls out of order at %.3f" % f["t"])
if worst > 1e-5: err.append("balls off the world's objects by %g" % worst)
# it stands up as it comes alive: the bottom ball rises smoothly (no frame jumps the legs' length)
step = max(math.dist(a[1]["balls"][0], b[1]["balls"][0]) for a, b in zip(S, S[1:]) if b[0]["t"] - b[1]["born"] < 0.6)
rise = S[40][1]["balls"][0][1] - 0.35
print("  standing up: the bottom ball rises %.3f m, at most %.4f m per frame" % (rise, step))
if step > 0.02 or rise < 0.2: err.append("the rise: %.4f m in a frame, %.3f m in all" % (step, rise))
crouch = min(s["p"][1] for f, s in S if s["p"] and s["state"] == "locomotion")
print("  crouch %.3f, %d snowman frames, %d held, the snowman walked %.2f m" % (
    crouch, len(S), sum(s["held"] for f, s in S), math.dist(S[0][1]["root"]["position"], S[-1][1]["root"]["position"])))
if crouch > 0.2: err.append("shallow crouch %.3f" % crouch)
if any(f["held"] for f in F): err.append("the puppet was held")
if F[-1]["root"]["position"] != [-2.5, 0, 0]: err.append("the puppet moved")
last = F[-1]
if len(last["snowmen"]) != 2: err.append("%d snowmen at the end" % len(last["snowmen"]))
else:
    two = last["snowmen"][1]
    if any(last["objects"][i][4] != 9 for i in range(3, 6)): err.append("the second's balls are not its body")
    if abs(last["objects"][3][3] - 0.3) > 1e-6: err.append("ball_roll r %g, not 0.3" % last["objects"][3][3])
    if max(abs(a - b) for i in range(3) for a, b in zip(two["balls"][i], last["objects"][3 + i][:3])) > 1e-5:
        err.append("the second's balls off its objects")
    print("  second snowman: scale %.4f, bottom ball at y %.3f (r 0.3)" % (two["scale"], two["balls"][0][1]))
if err: print("  " + "; ".join(err[:5])); sys.exit(1)
PY
sk=$(printf '%s\n' "$log" | sed -n 's/.*snowman: foot skate \([0-9.]*\) cm\/s mean.*after IK \([0-9.]*\);.*/\1 \2/p')
if [ -n "$sk" ] && python3 -c "import sys; a, b = map(float, '$sk'.split()); sys.exit(0 if a <= 2.5 and b <= 0.75 else 1)"; then
  ok "snowman foot skate (mean, after IK) $sk cm/s within the sweep's"
else bad "snowman foot skate '$sk'"; fi
"$run" "$pack" --sm "$sm" --trace "$t" --scene "$scene" --snowman-pack "$spack" --out "$work/b.jsonl" -q >/dev/null 2>&1
cmp -s "$work/a.jsonl" "$work/b.jsonl" && ok "rerun bitwise identical" || bad "rerun differs"
# bad inputs: a snowman pack without a scene that has the key; a missing pack; a bad key
if out=$("$run" "$pack" --sm "$sm" --trace "$t" --scene "$src/content/scenes/stack.scene.yaml" --snowman-pack "$spack" -q 2>&1); then
  bad "--snowman-pack accepted without a snowman key"
else case "$out" in *"need a --scene with a snowman key"*) ok "--snowman-pack needs the key";; *) bad "$out";; esac; fi
if out=$("$run" "$pack" --sm "$sm" --trace "$t" --scene "$scene" --snowman-pack "$work/none.pack" -q 2>&1); then
  bad "a missing snowman pack accepted"
else case "$out" in *"none.pack"*) ok "a missing snowman pack: $out";; *) bad "$out";; esac; fi
printf 'version: 1\nsnowman: {pack: s.pack, state_machine: a.sm.yaml, objects: 5}\n' > "$work/bad.scene.yaml"
if out=$("$run" "$pack" --sm "$sm" --trace "$t" --scene "$work/bad.scene.yaml" -q 2>&1); then
  bad "objects: 5 accepted"
else case "$out" in *"bad.scene.yaml:2:"*"snowman.objects = 5 is out of range [2, 4]"*) ok "bad key: $out";; *) bad "$out";; esac; fi
if command -v python3 >/dev/null; then
  mkdir -p "$work/gen" && python3 "$src/content/puppet/traces/make_traces.py" "$work/gen" >/dev/null 2>&1
  cmp -s "$work/gen/snowman_alive.trace" "$t" && ok "snowman_alive.trace is make_traces.py's" || bad "trace differs from make_traces.py's"
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
