#!/usr/bin/env bash
# puppet-run --scene (tools/run/puppet_run.c): the baked puppet in content/scenes/snow.scene.yaml
# on the speed sweep. Every frame carries the machine's world variables; the first frame's
# nearest object is the toy ball, 0.8634 m (0.863398 printed) from the root's start (hand computation:
# |(0.5, -0.8)| - 0.08), behind on the left (atan2(0.5, -0.8) = 148.0 deg); the frames
# without their world part are byte-identical to a run without the scene (the sweep never
# brings the stick into the scene's boxes); unknown characters and bad scenes fail with a
# message. Usage: puppet_run_scene_test.sh PUPPET_RUN PACK SRC_DIR WORK_DIR
set -u
run=$1; pack=$2; src=$3; work=$4
[ -f "$pack" ] || { echo "SKIP: no baked puppet at $pack"; exit 77; }
mkdir -p "$work"
sm="$src/content/puppet/puppet.sm.yaml"; trace="$src/content/puppet/traces/speed_sweep.trace"
scene="$src/content/scenes/snow.scene.yaml"
fail=0
"$run" "$pack" --sm "$sm" --trace "$trace" --scene "$scene" --out "$work/scene.jsonl" -q || { echo "FAIL: run with --scene"; exit 1; }
"$run" "$pack" --sm "$sm" --trace "$trace" --out "$work/plain.jsonl" -q || { echo "FAIL: run without --scene"; exit 1; }
n=$(wc -l < "$work/scene.jsonl"); w=$(grep -c '"world":{"object_distance":' "$work/scene.jsonl")
[ "$n" -gt 100 ] && [ "$n" -eq "$w" ] && echo "ok   $w of $n frames carry the world" || { echo "FAIL: $w of $n frames carry the world"; fail=1; }
first=$(head -n 1 "$work/scene.jsonl")
case "$first" in
  *'"world":{"object_distance":0.8633'*'"object_bearing":147.99'*'"object_kind":"prop","holding":false,"box_contact":false}'*)
    echo "ok   first frame: toy ball at 0.8634 m (0.863398), bearing 148 deg";;
  *) echo "FAIL: first frame world: ${first##*\"world\"}"; fail=1;;
esac
sed 's/,"world":{[^}]*}//; s/,"objects":\[.*\]\]//' "$work/scene.jsonl" > "$work/stripped.jsonl"
cmp -s "$work/stripped.jsonl" "$work/plain.jsonl" && echo "ok   same frames as without the scene" \
  || { echo "FAIL: the scene changed the frames"; fail=1; }
if out=$("$run" "$pack" --sm "$sm" --trace "$trace" --scene "$scene" --character nobody -q 2>&1); then
  echo "FAIL: --character nobody accepted"; fail=1
else
  case "$out" in *"no character 'nobody'"*) echo "ok   unknown character refused";; *) echo "FAIL: $out"; fail=1;; esac
fi
printf 'version: 1\nobjects:\n  b: {kind: snowball, position: [0, 0.2, 0], raduis: 0.2}\n' > "$work/bad.scene.yaml"
if out=$("$run" "$pack" --sm "$sm" --trace "$trace" --scene "$work/bad.scene.yaml" -q 2>&1); then
  echo "FAIL: bad scene accepted"; fail=1
else
  case "$out" in *"bad.scene.yaml:3:46: error: unknown key 'objects.b.raduis' (did you mean 'radius'?)"*)
    echo "ok   bad scene: $out";; *) echo "FAIL: $out"; fail=1;; esac
fi
exit $fail
