#!/usr/bin/env bash
# world_scenarios_test.sh PUPPET_RUN PACK SRC WORK: the world's scenario traces
# (content/puppet/traces/, made by make_traces.py) with their scenes (content/scenes/) on
# the baked puppet and its machine (content/puppet/puppet.sm.yaml): each gives its state
# sequence and its world at the end (puppet-run prints where the objects are and the
# stacks), within the motion limits of the character's scenarios (joint and root
# acceleration within 3x the clips' own, turn rate 4x, joint speed 6x), and a rerun gives
# the same frames byte for byte. The traces are the generator's output byte for byte.
set -u
run=${1:?puppet-run}; pack=${2:?pack}; src=${3:?src}; work=${4:?work}
[ -f "$pack" ] || { echo "SKIP: $pack not baked"; exit 77; }
mkdir -p "$work"
pass=0; fail=0
sm="$src/content/puppet/puppet.sm.yaml"
limits=accel=3,turn=4,speed=6
expect() { # trace scene expected-states world-substring...
  local name=$1 scene="$src/content/scenes/$2.scene.yaml" want=$3; shift 3
  local t="$src/content/puppet/traces/$name.trace" out="$work/$name.jsonl"
  local log; log=$("$run" "$pack" --sm "$sm" --trace "$t" --scene "$scene" --out "$out" --motion-limit "$limits" 2>&1)
  local rc=$? ok=1
  local got; got=$(printf '%s\n' "$log" | sed -n 's/.*states: \([^ ]*\).*/\1/p' | head -1)
  [ $rc -eq 0 ] && [ "$got" = "$want" ] || ok=0
  for w in "$@"; do printf '%s\n' "$log" | grep -qF -- "$w" || { ok=0; echo "  missing: $w"; }; done
  if [ $ok -eq 1 ]; then echo "ok   $name: $got; $(printf '%s\n' "$log" | grep 'world:' | head -1)"; pass=$((pass + 1))
  else echo "FAIL $name: rc $rc, states '$got', expected '$want'"; printf '%s\n' "$log" | tail -8; fail=$((fail + 1)); fi
  "$run" "$pack" --sm "$sm" --trace "$t" --scene "$scene" --out "$work/$name.again.jsonl" -q >/dev/null 2>&1
  if cmp -s "$out" "$work/$name.again.jsonl"; then echo "ok   $name rerun is bitwise identical"; pass=$((pass + 1))
  else echo "FAIL $name rerun differs"; fail=$((fail + 1)); fi
}
# the toy ball 0.35 m behind: turned round, picked up, carried 1.5 m, put down on the floor
expect pick_up_behind pick_up "locomotion>pick_up>carry>locomotion" "toy_ball (-0.2" ", 0.060, -1.5" "r 0.060;"
# a 0.2 m snowball pushed in the crouched walk: rolled to its 0.5 m bound
expect roll_ball roll "locomotion>roll>locomotion" "ball (0.000, 0.500," "r 0.500;"
# three balls stacked by the phone: a snowman
expect stack_three stack "locomotion" "ball_body (0.000, 0.950, 1.500) r 0.250 stacked" \
  "ball_head (0.000, 1.350, 1.500) r 0.150 stacked" "stack of 3 (3 balls): a snowman at (0.000, 1.500), 1.500 m high"
# every frame carries the objects
n=$(wc -l < "$work/stack_three.jsonl"); o=$(grep -c '"objects":\[\[' "$work/stack_three.jsonl")
if [ "$n" -gt 100 ] && [ "$n" -eq "$o" ]; then echo "ok   $o of $n frames carry the objects"; pass=$((pass + 1))
else echo "FAIL $o of $n frames carry the objects"; fail=$((fail + 1)); fi
# the traces are the generator's
if command -v python3 >/dev/null; then
  mkdir -p "$work/gen" && python3 "$src/content/puppet/traces/make_traces.py" "$work/gen" >/dev/null 2>&1
  for t in pick_up_behind roll_ball stack_three; do
    if cmp -s "$work/gen/$t.trace" "$src/content/puppet/traces/$t.trace"; then echo "ok   $t.trace is make_traces.py's"; pass=$((pass + 1))
    else echo "FAIL $t.trace differs from make_traces.py's output"; fail=$((fail + 1)); fi
  done
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
