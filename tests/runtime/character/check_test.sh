#!/usr/bin/env bash
# check_test.sh PUPPET_RUN PACK SRC WORK: puppet-run --check validates a state machine
# against a pack without a trace: every loader warning and every binding error, each
# positioned file:line:col like the loader's own errors, with a did-you-mean and the
# valid names; exit 1 on errors (and no graph written), 0 with warnings only; --dot
# writes the graph. A replay prints the loader's warnings too.
set -u
run=${1:?puppet-run}; pack=${2:?pack}; src=${3:?src}; work=${4:?work}
[ -f "$pack" ] || { echo "SKIP: $pack not baked"; exit 77; }
mkdir -p "$work"
pass=0; fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; printf '%s\n' "${2:-}" | tail -12; fail=$((fail + 1)); }
has() { printf '%s\n' "$1" | grep -qF -- "$2"; }

# the paper's machine: clean, and its graph
rm -f "$work/puppet.dot"
out=$("$run" --check "$pack" --sm "$src/content/puppet/puppet.sm.yaml" --dot "$work/puppet.dot" 2>&1); rc=$?
if [ $rc -eq 0 ] && has "$out" "0 error(s), 0 warning(s); 7 states, 17 transitions" && head -1 "$work/puppet.dot" | grep -q '^digraph'
then ok "puppet.sm.yaml checks clean, graph written"; else bad "puppet.sm.yaml: rc $rc" "$out"; fi

# three binding errors and three warnings, all reported
sm="$work/multi.sm.yaml"
cat > "$sm" <<'SM'
version: 1
default: ragdoll
states:
  locomotion: {logic: locomotion, params: {blendspace: locomotoin}}
  jump: {logic: jump, params: {clip: mid_jmp, landing_clip: idle_crouch}}
  ragdoll: {logic: ragdoll}
  lonely: {logic: clip, params: {clip: get_up}}
transitions:
  - {from: locomotion, to: jump, when: "false"}
SM
rm -f "$work/multi.dot"
out=$("$run" --check "$pack" --sm "$sm" --dot "$work/multi.dot" 2>&1); rc=$?
if [ $rc -eq 1 ] && has "$out" "3 error(s), 3 warning(s)" &&
   has "$out" "multi.sm.yaml:4:56: error: state 'locomotion': blendspace 'locomotoin' is not a blend space of" &&
   has "$out" "(did you mean 'locomotion'?); its blend spaces are locomotion" &&
   has "$out" "multi.sm.yaml:5:38: error: state 'jump': clip 'mid_jmp' is not a clip of" &&
   has "$out" "(did you mean 'mid_jump'?); its clips are idle, walk, run" &&
   has "$out" "multi.sm.yaml:5:61: error: state 'jump': landing_clip 'idle_crouch'" &&
   has "$out" "multi.sm.yaml:7:3: warning: state 'lonely' is unreachable" &&
   has "$out" "multi.sm.yaml:9:41: warning: transitions[0] to 'jump' can never fire" && [ ! -e "$work/multi.dot" ]
then ok "every binding error and warning, positioned; no graph on errors"; else bad "multi: rc $rc" "$out"; fi

# a parameter out of range is the loader's error, at its value (one place for the checks)
sed 's/stride_match: 1.5 /stride_match: 0.5 /' "$src/content/puppet/puppet.sm.yaml" > "$work/stride.sm.yaml"
line=$(grep -n 'stride_match: 0.5' "$work/stride.sm.yaml" | cut -d: -f1)
out=$("$run" --check "$pack" --sm "$work/stride.sm.yaml" 2>&1); rc=$?
if [ -n "$line" ] && [ $rc -eq 1 ] &&
   has "$out" "stride.sm.yaml:$line:21: error: states.locomotion.params.stride_match = 0.5: 0 (off) or a value in [1, 8]"
then ok "stride_match 0.5 refused by the loader at $line:21"; else bad "stride: rc $rc line '$line'" "$out"; fi

# warnings only: exit 0; a replay prints them too
sed 's/^states:$/states:\n  lonely: {logic: ragdoll}/' "$src/content/puppet/puppet.sm.yaml" > "$work/lonely.sm.yaml"
out=$("$run" --check "$pack" --sm "$work/lonely.sm.yaml" 2>&1); rc=$?
if [ $rc -eq 0 ] && has "$out" "0 error(s), 1 warning(s)" && has "$out" "warning: state 'lonely' is unreachable"
then ok "warnings only: exit 0"; else bad "lonely --check: rc $rc" "$out"; fi
out=$("$run" "$pack" --sm "$work/lonely.sm.yaml" --trace "$src/content/puppet/traces/lift_hold.trace" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 0 ] && has "$out" "lonely.sm.yaml:" && has "$out" "warning: state 'lonely' is unreachable"
then ok "a replay prints the loader's warnings"; else bad "lonely replay: rc $rc" "$out"; fi

# usage
"$run" --check "$pack" --sm "$src/content/puppet/puppet.sm.yaml" --trace x >/dev/null 2>&1; rc1=$?
"$run" "$pack" --sm "$src/content/puppet/puppet.sm.yaml" --trace x --dot y >/dev/null 2>&1; rc2=$?
if [ $rc1 -eq 2 ] && [ $rc2 -eq 2 ]; then ok "usage errors exit 2"; else bad "usage: $rc1 $rc2"; fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
