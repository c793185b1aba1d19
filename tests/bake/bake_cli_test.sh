#!/usr/bin/env bash
# bake_cli_test.sh BAKE SRC WORK SHARED: puppet-bake as a command.
#  - --help / --version / usage errors and their exit codes;
#  - bad manifests (typo'd key, unknown clip, missing file, truncated glb, NaN): the expected
#    "file:line:col: error: ..." on stderr, exit 1, no output file, the previous pack intact,
#    no temporary file left;
#  - clip selection errors on tests/bake/data/split_rig.gltf (index out of range, merge
#    conflicts, unknown names with did-you-mean across '|', ranges and frames outside the
#    take, values beyond float range or not finite): message at the value's line:col, exit
#    1, no pack written; a merged, trimmed clip bakes;
#  - --inspect FILE [--json] on the fixtures, the shared Knight and CMU BVH when present,
#    and its usage errors;
#  - unwritable output: exit 3, nothing left behind;
#  - a real bake (the puppet when generated, else the shared Knight; skipped when neither
#    exists) with -j 1 and -j 2: byte-identical packs, identical reports once "timings" is
#    dropped, a PNG plot, report keys present; an interrupted bake leaves no partial file.
set -u
bake=${1:?puppet-bake}; src=${2:?source dir}; work=${3:?work dir}; shared=${4:-$src/../shared}
data="$src/tests/bake/data"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok   $*"; }
rm -rf "$work"; mkdir -p "$work"

# ---- usage ---------------------------------------------------------------------------
"$bake" --help >"$work/help.txt" 2>&1; rc=$?
{ [ $rc -eq 0 ] && grep -q "exit codes" "$work/help.txt" && grep -q -- "--report" "$work/help.txt"; } \
  && ok "--help" || fail "--help (rc $rc)"
"$bake" --version >"$work/version.txt" 2>&1; rc=$?
{ [ $rc -eq 0 ] && grep -q "^puppet-bake [0-9]" "$work/version.txt"; } && ok "--version" || fail "--version (rc $rc)"
for args in "" "only.yaml" "--frobnicate x.yaml -o x.pack" "x.yaml -o" "x.yaml -o p.pack -j 0" "a.yaml b.yaml -o p.pack"; do
  # shellcheck disable=SC2086
  "$bake" $args >"$work/out.txt" 2>"$work/err.txt"; rc=$?
  { [ $rc -eq 2 ] && grep -q "usage: puppet-bake" "$work/err.txt" && [ ! -s "$work/out.txt" ]; } \
    && ok "usage error: '$args' -> 2" || fail "usage error '$args': rc $rc"
done
"$bake" "$work/no_such.yaml" -o "$work/x.pack" 2>"$work/err.txt"; rc=$?
{ [ $rc -eq 3 ] && grep -q "no_such.yaml" "$work/err.txt" && [ ! -e "$work/x.pack" ]; } \
  && ok "missing manifest -> 3" || fail "missing manifest: rc $rc"

# ---- bad manifests -------------------------------------------------------------------
check_bad() { # file expected-prefix needle
  local f="$data/$1" prefix="$2" needle="$3" out="$work/bad"
  rm -rf "$out"; mkdir -p "$out"
  printf 'PREVIOUS PACK' >"$out/prev.pack"
  "$bake" "$f" -o "$out/prev.pack" --report "$out/report.json" --plot "$out/plot.png" -q \
    >"$out/stdout.txt" 2>"$out/stderr.txt"
  local rc=$?
  local msg; msg=$(cat "$out/stderr.txt")
  if [ $rc -ne 1 ]; then fail "$1: exit $rc, expected 1 ($msg)"; return; fi
  case "$msg" in "$f:$prefix"*) ;; *) fail "$1: stderr does not start with '$f:$prefix': $msg"; return ;; esac
  case "$msg" in *"$needle"*) ;; *) fail "$1: stderr lacks '$needle': $msg"; return ;; esac
  [ "$(cat "$out/prev.pack")" = "PREVIOUS PACK" ] || { fail "$1: previous pack changed"; return; }
  local extra; extra=$(ls -A "$out" | grep -v -x -e prev.pack -e stdout.txt -e stderr.txt)
  [ -z "$extra" ] || { fail "$1: left files behind: $extra"; return; }
  ok "$1 -> exit 1: $msg"
}
check_bad bad_typo_key.bake.yaml "9:1: error: " "unknown key 'blendspaces' at /; did you mean 'blend_spaces'?"
check_bad bad_unknown_clip.bake.yaml "14:16: error: " "blend space 'locomotion': clip 'wlak' not found"
check_bad bad_missing_file.bake.yaml "4:11: error: " "'no_such_character.glb' not found"
check_bad bad_nan.bake.yaml "12:16: error: " "'idw_power' is '.nan': must be a finite number"
check_bad bad_truncated.bake.yaml "4:11: error: " "character source"

# ---- clip selection errors: index, merge, range, frames ------------------------------
# Inline manifests on tests/bake/data/split_rig.gltf (4 animations: 3 unnamed, one per
# channel, and 'Armature|Clash'; keys at 0, 1, 2 s): each error at the value's line:col,
# exit 1, the previous pack intact, nothing else written.
adata=$(cd "$data" && pwd)
check_clip_bad() { # clip-body expected-line:col needle
  local body="$1" pos="$2" needle="$3" out="$work/clipbad"
  rm -rf "$out"; mkdir -p "$out"
  printf 'version: 1\ncharacter:\n  source: %s\nclips:\n  walk: %s\n' "$adata/split_rig.gltf" "$body" >"$out/m.bake.yaml"
  printf 'PREVIOUS PACK' >"$out/prev.pack"
  "$bake" "$out/m.bake.yaml" -o "$out/prev.pack" --report "$out/report.json" -q >"$out/stdout.txt" 2>"$out/stderr.txt"
  local rc=$? msg; msg=$(cat "$out/stderr.txt")
  if [ $rc -ne 1 ]; then fail "clip '$body': exit $rc, expected 1 ($msg)"; return; fi
  case "$msg" in "$out/m.bake.yaml:$pos: error: "*) ;; *) fail "clip '$body': not at $pos: $msg"; return ;; esac
  case "$msg" in *"$needle"*) ;; *) fail "clip '$body': stderr lacks '$needle': $msg"; return ;; esac
  [ "$(cat "$out/prev.pack")" = "PREVIOUS PACK" ] || { fail "clip '$body': previous pack changed"; return; }
  local extra; extra=$(ls -A "$out" | grep -v -x -e prev.pack -e stdout.txt -e stderr.txt -e m.bake.yaml)
  [ -z "$extra" ] || { fail "clip '$body': left files behind: $extra"; return; }
  case "$msg" in *"did you mean '#"*|*"did you mean '(unnamed)'"*|*"did you mean ''"*) fail "clip '$body': suggests an unnamed animation: $msg"; return ;; esac
  ok "clip '$body' -> exit 1: $msg"
}
check_clip_bad "{animation: 9}" "5:21" "animation index 9 is out of range: the file has 4 animations (0..3; see puppet-bake --inspect)"
check_clip_bad "{animation: all}" "5:21" "animations 0 (unnamed) and 3 'Armature|Clash' both drive node 'bone' translation"
check_clip_bad "{animation: [0, 3]}" "5:21" "both drive node 'bone' translation"
check_clip_bad "{animation: Clsh}" "5:21" "did you mean 'Armature|Clash'? animations are #0 (unnamed), #1 (unnamed), #2 (unnamed), Armature|Clash"
check_clip_bad "{animation: Unnamed}" "5:21" "animation 'Unnamed' not found"
check_clip_bad "{animation: [0, 1, 2], range: [0.5, 9]}" "5:39" "time range 0.5..9 s is outside the take: it lasts 2 s"
check_clip_bad "{animation: [0, 1, 2], frames: [1, 3]}" "5:40" "frames 1..3 are outside the take: it has 3 frames (0..2), 2 s"
check_clip_bad "{animation: 0, range: [0.5, 1e400]}" "5:37" "'range' value '1e400' is out of range for a 32-bit float"
check_clip_bad "{animation: 0, range: [.nan, 1]}" "5:32" "'range' is '.nan': must be a finite number"
check_clip_bad "{animation: 0, range: [1, 0.5]}" "5:35" "the end must come after the start"
check_clip_bad "{animation: -2}" "5:21" "an index must be >= 0"
# a good merge bakes (0, 1, 2 is the unsplit clip), trimmed
out="$work/clipgood"; rm -rf "$out"; mkdir -p "$out"
printf 'version: 1\ncharacter:\n  source: %s\nclips:\n  walk: {animation: [0, 1, 2], range: [0.5, 1.5]}\n  rot: 2\nmeshes: {enabled: false}\n' \
  "$adata/split_rig.gltf" >"$out/m.bake.yaml"
"$bake" "$out/m.bake.yaml" -o "$out/x.pack" -q 2>"$out/err.txt"; rc=$?
{ [ $rc -eq 0 ] && [ -s "$out/x.pack" ]; } && ok "merged + trimmed clip bakes" || fail "merged clip: rc $rc $(cat "$out/err.txt")"

# ---- --inspect ---------------------------------------------------------------------------
grep -q -- "--inspect FILE" "$work/help.txt" && ok "--help names --inspect" || fail "--help lacks --inspect"
"$bake" --inspect "$data/split_rig.gltf" >"$work/insp.txt" 2>"$work/insp.err"; rc=$?
if [ $rc -ne 0 ]; then fail "--inspect split_rig: rc $rc $(cat "$work/insp.err")"; else
  for needle in "animations: 4" "    0  (unnamed)" "    3  Armature|Clash" "2.000 s" "joints: 2" "  root  offset (1, 1, 0)  height 0" \
                "    bone  offset (0, 1, 0)  height 1" "root (motion joint): root" "meshes: 1" "3 vertices" "skinned" \
                "unit scale: 1 (glTF metres)"; do
    grep -q -F -- "$needle" "$work/insp.txt" || fail "--inspect split_rig lacks '$needle'"
  done
  ok "--inspect split_rig.gltf lists animations, joints, meshes"
fi
"$bake" --inspect "$data/cubic_rig.gltf" --json >"$work/insp.json" 2>"$work/insp.err"; rc=$?
if [ $rc -ne 0 ]; then fail "--inspect --json cubic_rig: rc $rc"; else
  if command -v python3 >/dev/null 2>&1; then
    python3 - "$work/insp.json" <<'PY' && ok "--inspect --json cubic_rig.gltf" || fail "--inspect --json content"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["kind"] == "gltf" and d["unit_scale"] == 1, d
assert [a["name"] for a in d["animations"]] == ["Cubic", "Broken"], d["animations"]
assert d["animations"][0]["duration"] == 2 and d["animations"][0]["frames"] == 3 and d["animations"][0]["channels"] == 3
assert d["animations"][1]["error"] and "Broken" in d["animations"][1]["error"], d["animations"][1]
assert [j["name"] for j in d["joints"]] == ["root", "bone"] and d["joints"][1]["parent"] == "root"
assert d["joints"][0]["offset"] == [1, 1, 0] and d["joints"][1]["height"] == 1
assert d["root"] == "root" and len(d["meshes"]) == 1 and d["meshes"][0]["skinned"] is True
PY
  else ok "--inspect --json (python3 absent: content not checked)"; fi
fi
"$bake" --inspect "$work/no_such.glb" >"$work/out.txt" 2>"$work/err.txt"; rc=$?
{ [ $rc -eq 1 ] && grep -q "no_such.glb" "$work/err.txt" && [ ! -s "$work/out.txt" ]; } \
  && ok "--inspect missing file -> 1, nothing on stdout" || fail "--inspect missing file: rc $rc"
for args in "--inspect" "--json" "--inspect a.glb x.yaml" "--inspect a.glb -o p.pack"; do
  # shellcheck disable=SC2086
  "$bake" $args >"$work/out.txt" 2>"$work/err.txt"; rc=$?
  { [ $rc -eq 2 ] && grep -q "usage: puppet-bake" "$work/err.txt"; } && ok "usage error: '$args' -> 2" || fail "usage '$args': rc $rc"
done
if [ -f "$shared/data/kaykit-knight/Knight.glb" ]; then
  "$bake" --inspect "$shared/data/kaykit-knight/Knight.glb" >"$work/knight.txt" 2>&1; rc=$?
  { [ $rc -eq 0 ] && grep -q "animations: 76" "$work/knight.txt" && grep -q -F "    0  1H_Melee_Attack_Chop" "$work/knight.txt" \
    && grep -q "feet (by name): left foot.l, right foot.r" "$work/knight.txt" && grep -q "joints: 41" "$work/knight.txt" \
    && grep -q "rigid on 'handslot.l'" "$work/knight.txt" && grep -q "1024 x 1024" "$work/knight.txt"; } \
    && ok "--inspect Knight.glb" || fail "--inspect Knight: rc $rc $(head -5 "$work/knight.txt")"
else
  echo "Knight absent: --inspect Knight skipped"
fi
if [ -f "$shared/data/cmu-bvh/131_01.bvh" ]; then
  "$bake" --inspect "$shared/data/cmu-bvh/131_01.bvh" --json >"$work/cmu.json" 2>&1; rc=$?
  { [ $rc -eq 0 ] && grep -q '"frames": 994' "$work/cmu.json" && grep -q '"unit_scale": 0.056444' "$work/cmu.json"; } \
    && ok "--inspect 131_01.bvh --json" || fail "--inspect 131_01.bvh: rc $rc"
fi

# ---- a real bake ---------------------------------------------------------------------
manifest=""
if [ -f "$src/content/puppet/puppet.glb" ]; then manifest="$src/content/puppet/puppet.bake.yaml"
elif [ -f "$shared/data/kaykit-knight/Knight.glb" ]; then manifest="$data/knight.bake.yaml"; fi
if [ -z "$manifest" ]; then
  echo "no character to bake (puppet.glb not generated, ../shared absent): real-bake checks skipped"
  [ $fails -eq 0 ] || exit 1
  exit 0
fi
out="$work/good"; mkdir -p "$out"
tb0=$(date +%s%N)
"$bake" "$manifest" -o "$out/j1.pack" --report "$out/j1.json" --plot "$out/j1.png" -j 1 >"$out/j1.out" 2>"$out/j1.err"; rc1=$?
tb1=$(date +%s%N)
# a third of the time of a -j 1 bake: the SIGTERM check below lands inside the work
half=$(awk -v a="$tb0" -v b="$tb1" 'BEGIN { printf "%.2f", (b - a) / 3e9 }')
"$bake" "$manifest" -o "$out/j2.pack" --report "$out/j2.json" -j 2 --quiet >"$out/j2.out" 2>"$out/j2.err"; rc2=$?
if [ $rc1 -ne 0 ] || [ $rc2 -ne 0 ]; then
  fail "bake $manifest: rc $rc1 / $rc2: $(cat "$out/j1.err" "$out/j2.err")"
else
  ok "bake $manifest: $(cat "$out/j1.out")"
  cmp -s "$out/j1.pack" "$out/j2.pack" && ok "pack byte-identical for -j 1 and -j 2" || fail "packs differ between -j 1 and -j 2"
  sed '/"timings"/,$d' "$out/j1.json" >"$out/j1.cut"; sed '/"timings"/,$d' "$out/j2.json" >"$out/j2.cut"
  { cmp -s "$out/j1.cut" "$out/j2.cut" && grep -q '"timings"' "$out/j1.json"; } \
    && ok "report identical for -j 1 and -j 2 apart from timings" || fail "reports differ beyond timings"
  for key in '"measured_speed"' '"grid_vs_exact"' '"excess_ratio"' '"contacts"' '"probe_stages"' '"hull_area"'; do
    grep -q "$key" "$out/j1.json" || fail "report lacks $key"
  done
  [ "$(head -c 4 "$out/j1.png" | od -An -c | tr -d ' ')" = "211PNG" ] && ok "plot is a PNG" || fail "plot missing or not PNG"
  [ ! -s "$out/j2.out" ] && ok "--quiet prints nothing on stdout" || fail "--quiet printed: $(cat "$out/j2.out")"
  # stderr is not a terminal here: no progress bar in the log
  ! grep -q '\[###' "$out/j1.err" && ok "no progress bar when stderr is not a terminal" || fail "progress bar in a pipe"
  # unwritable output: exit 3, previous pack intact
  cp "$out/j1.pack" "$out/keep.pack"
  chmod 0555 "$out" 2>/dev/null
  if [ "$(id -u)" != 0 ]; then
    "$bake" "$manifest" -o "$out/keep.pack" -q 2>"$out/../w.err"; rc=$?
    [ $rc -eq 3 ] && cmp -s "$out/keep.pack" "$out/j1.pack" && ok "unwritable dir -> 3, pack intact" || fail "unwritable dir: rc $rc"
  fi
  chmod 0755 "$out"
  "$bake" "$manifest" -o "/nonexistent-dir/x.pack" -q 2>"$work/w.err"; rc=$?
  [ $rc -eq 3 ] && grep -q "nonexistent-dir" "$work/w.err" && ok "missing output dir -> 3" || fail "missing output dir: rc $rc"
  # interrupted bake: previous pack untouched (or a complete new one), no temp files
  cp "$out/j1.pack" "$out/int.pack"
  printf 'PREVIOUS' >"$out/int.pack"
  "$bake" "$manifest" -o "$out/int.pack" -q -j 1 2>/dev/null & pid=$!
  sleep 0.05; kill -INT $pid 2>/dev/null; wait $pid; rc=$?
  if [ "$(cat "$out/int.pack")" = "PREVIOUS" ]; then
    [ $rc -ne 0 ] && ok "interrupted bake (rc $rc): previous pack intact" || fail "interrupted bake exit 0 without writing"
  else
    cmp -s "$out/int.pack" "$out/j1.pack" && ok "bake finished before the interrupt: complete pack" || fail "partial pack after interrupt"
  fi
  # issue 17: SIGTERM in the middle of the bake stops it within 0.5 s (flag read per probe,
  # per resampling chunk, per clip; the test allows 2 s on a loaded machine and prints the
  # figure), previous pack intact. SIGTERM: bash starts background jobs with SIGINT ignored.
  printf 'PREVIOUS' >"$out/int.pack"
  "$bake" "$manifest" -o "$out/int.pack" -q -j 1 2>"$out/int.err" & pid=$!
  sleep "$half"
  t0=$(date +%s%N); kill -TERM $pid 2>/dev/null; wait $pid; rc=$?; t1=$(date +%s%N)
  ms=$(( (t1 - t0) / 1000000 ))
  if [ "$(cat "$out/int.pack")" = "PREVIOUS" ] && [ $rc -ne 0 ]; then
    if grep -q "interrupted" "$out/int.err"; then
      [ $ms -le 2000 ] && ok "SIGTERM ${half} s into the bake: stopped in $ms ms (rc $rc), previous pack intact" \
        || fail "SIGTERM: stopped after $ms ms: $(cat "$out/int.err")"
    else
      ok "SIGTERM ${half} s in, before the handler was installed: killed (rc $rc), previous pack intact"
    fi
  elif [ $rc -eq 0 ] && cmp -s "$out/int.pack" "$out/j1.pack"; then
    ok "the bake finished before SIGTERM at ${half} s (machine less loaded than for the first bake): complete pack"
  else
    fail "SIGTERM ${half} s into the bake: rc $rc and the pack neither previous nor complete"
  fi
  rm -f "$out/int.err"
  # issue 17: outputs that are not regular files, or are an input, are refused (nothing replaced)
  mkfifo "$out/fifo.pack"; ln -s j1.pack "$out/link.pack"
  for o in /dev/null "$out/fifo.pack" "$out/link.pack" "$out"; do
    "$bake" "$manifest" -o "$o" -q 2>"$work/o.err"; rc=$?
    { [ $rc -ne 0 ] && grep -q "not a regular file" "$work/o.err"; } && ok "-o $o refused: $(cat "$work/o.err")" \
      || fail "-o $o: rc $rc: $(cat "$work/o.err")"
  done
  [ -c /dev/null ] && [ -p "$out/fifo.pack" ] && [ -L "$out/link.pack" ] && cmp -s "$out/j1.pack" "$out/j2.pack" \
    && ok "device, FIFO and symlink left as they were" || fail "an output was replaced"
  rm -f "$out/fifo.pack" "$out/link.pack"
  cp "$manifest" "$work/self.bake.yaml"; sed -i "s|source: |source: $(dirname "$manifest")/|" "$work/self.bake.yaml"
  cp "$work/self.bake.yaml" "$work/self.orig"
  for flag in -o --report; do
    if [ "$flag" = -o ]; then args=(-o "$work/self.bake.yaml"); else args=(-o "$work/self.pack" --report "$work/self.bake.yaml"); fi
    "$bake" "$work/self.bake.yaml" "${args[@]}" -q 2>"$work/o.err"; rc=$?
    { [ $rc -ne 0 ] && grep -q "is the input" "$work/o.err" && cmp -s "$work/self.bake.yaml" "$work/self.orig"; } \
      && ok "$flag naming the manifest refused, manifest intact" || fail "$flag = manifest: rc $rc: $(cat "$work/o.err")"
  done
  "$bake" "$manifest" -o '' -q 2>"$work/o.err"; rc=$?
  [ $rc -ne 0 ] && grep -q "output path is empty" "$work/o.err" && ok "-o '' -> $(cat "$work/o.err")" || fail "-o '': rc $rc"
  # a temp file of a killed bake (same pattern, a minute old) is removed by the next write
  touch -d '-2 minutes' "$out/.int.pack.tmp-AbC123"; touch "$out/.int.pack.tmp-fresh1"
  "$bake" "$manifest" -o "$out/int.pack" -q -j 2 2>"$work/o.err"; rc=$?
  { [ $rc -eq 0 ] && [ ! -e "$out/.int.pack.tmp-AbC123" ] && [ -e "$out/.int.pack.tmp-fresh1" ]; } \
    && ok "stale temp file of a killed bake removed, a fresh one (a write in progress) kept" \
    || fail "stale temp: rc $rc, $(ls -A "$out" | tr '\n' ' ')"
  rm -f "$out/.int.pack.tmp-fresh1"
  left=$(ls -A "$out" | grep -v -E '^(j1|j2|keep|int)\.|^j[12]\.(cut|out|err)$')
  [ -z "$left" ] && ok "no temporary files left" || fail "left behind: $left"
fi
[ $fails -eq 0 ] && echo "all CLI checks passed" || echo "$fails CLI check(s) failed"
[ $fails -eq 0 ]
