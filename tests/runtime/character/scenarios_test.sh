#!/usr/bin/env bash
# scenarios_test.sh PUPPET_RUN PACK SRC WORK: the paper's state machine
# (content/puppet/puppet.sm.yaml) on the baked default puppet, one scenario trace each
# (content/puppet/traces/): the state sequence puppet-run reports must be exactly the
# expected one, the output must not pop or spin (--motion-limit: joint and root
# acceleration within 3x the clips' own, the body's turn rate within 4x, joint speed in
# the character's frame within 6x; the take-off pop was 12x, the get-up spin 4.5x), and
# the run must be deterministic (two runs, identical frames).
set -u
run=${1:?puppet-run}; pack=${2:?pack}; src=${3:?src}; work=${4:?work}
[ -f "$pack" ] || { echo "SKIP: $pack not baked"; exit 77; }
mkdir -p "$work"
pass=0; fail=0
limits=accel=3,turn=4,speed=6
expect() { # trace expected-states
  local t="$src/content/puppet/traces/$1.trace" want="$2" out="$work/$1.jsonl"
  local log; log=$("$run" "$pack" --sm "$src/content/puppet/puppet.sm.yaml" --trace "$t" --out "$out" --metrics \
                      --motion-limit "$limits" 2>&1)
  local rc=$?
  local got; got=$(printf '%s\n' "$log" | sed -n 's/.*states: \([^ ]*\).*/\1/p' | head -1)
  if [ $rc -eq 0 ] && [ "$got" = "$want" ]; then
    echo "ok   $1: $got"; pass=$((pass + 1))
  else
    echo "FAIL $1: rc $rc, states '$got', expected '$want'"; printf '%s\n' "$log" | tail -12; fail=$((fail + 1))
  fi
}
expect speed_sweep      locomotion
expect crouched_walk    locomotion
expect beyond_run       locomotion
expect jump_valid       locomotion\>jump\>locomotion
expect jump_turn        locomotion\>jump\>ragdoll
expect jump_rise_twice  locomotion\>jump\>ragdoll
expect jump_stop        locomotion\>jump\>ragdoll
expect lift_hold        locomotion\>ragdoll
expect drop_get_up      locomotion\>ragdoll\>get_up\>locomotion
expect demo             locomotion\>jump\>locomotion\>ragdoll\>get_up\>locomotion
# determinism of the full machine, ragdoll included
"$run" "$pack" --sm "$src/content/puppet/puppet.sm.yaml" --trace "$src/content/puppet/traces/drop_get_up.trace" \
  --out "$work/again.jsonl" >/dev/null 2>&1
if cmp -s "$work/drop_get_up.jsonl" "$work/again.jsonl"; then echo "ok   drop_get_up rerun is bitwise identical"; pass=$((pass + 1))
else echo "FAIL drop_get_up rerun differs"; fail=$((fail + 1)); fi
# issue 17: the unbounded traces of the findings end at once with the limit named; --out
# naming an input is refused and the input is left intact
sm="$src/content/puppet/puppet.sm.yaml"
for f in trace_long_span_hang trace_span_cast_ub; do
  log=$(timeout 20 "$run" "$pack" --sm "$sm" --trace "$src/tests/fuzz/corpus/trace/$f.trace" --out "$work/x.jsonl" 2>&1); rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && printf '%s' "$log" | grep -q "beyond the limit" && [ ! -e "$work/x.jsonl" ]; then
    echo "ok   $f refused: $log"; pass=$((pass + 1))
  else echo "FAIL $f: rc $rc: $log"; fail=$((fail + 1)); fi
done
cp "$src/content/puppet/traces/jump_valid.trace" "$work/in.trace"
log=$("$run" "$pack" --sm "$sm" --trace "$work/in.trace" --out "$work/in.trace" 2>&1); rc=$?
if [ $rc -ne 0 ] && printf '%s' "$log" | grep -q "is the input" && cmp -s "$work/in.trace" "$src/content/puppet/traces/jump_valid.trace"; then
  echo "ok   --out naming the trace refused, trace intact"; pass=$((pass + 1))
else echo "FAIL --out = trace: rc $rc: $log"; fail=$((fail + 1)); fi
log=$("$run" "$pack" --sm "$sm" --trace "$work/in.trace" --out /dev/null 2>&1); rc=$?
if [ $rc -ne 0 ] && printf '%s' "$log" | grep -q "not a regular file"; then
  echo "ok   --out /dev/null refused"; pass=$((pass + 1))
else echo "FAIL --out /dev/null: rc $rc: $log"; fail=$((fail + 1)); fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
