#!/bin/sh
# cli_test.sh VIEW PACK WORK: puppet-view as a command: usage errors exit 2, a bad pack
# exits 1 and writes no frame, headless frames are PNGs, the same input gives the same files.
view="$1"; pack="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail=0
expect() { # expect CODE DESCRIPTION -- command...
  code="$1"; what="$2"; shift 3
  "$@" >"$work/out.txt" 2>"$work/err.txt"; got=$?
  if [ "$got" -ne "$code" ]; then echo "FAIL: $what: exit $got, expected $code"; cat "$work/err.txt"; fail=1
  else echo "ok: $what"; fi
}
expect 0 "--help" -- "$view" --help
grep -q "usage: puppet-view" "$work/out.txt" || { echo "FAIL: --help text"; fail=1; }
expect 0 "--version" -- "$view" --version
expect 2 "no pack" -- "$view"
expect 2 "bad --size" -- "$view" "$pack" --size 12xq --frames "$work/x"
grep -q -- "--size" "$work/err.txt" || { echo "FAIL: --size message"; fail=1; }
expect 2 "bad --fps" -- "$view" "$pack" --fps 0 --frames "$work/x"
expect 2 "unknown option" -- "$view" "$pack" --fames "$work/x"
expect 1 "missing pack" -- "$view" "$work/none.pack" --frames "$work/bad"
[ ! -e "$work/bad" ] || { echo "FAIL: a failed run left $work/bad"; fail=1; }
printf 'not a pack at all, just some bytes that are long enough for a header.......' > "$work/corrupt.pack"
expect 1 "corrupt pack" -- "$view" "$work/corrupt.pack" --frames "$work/bad"
grep -q "corrupt.pack" "$work/err.txt" || { echo "FAIL: message names the pack"; fail=1; }
expect 1 "unknown clip" -- "$view" "$pack" --clip wlak --frames "$work/bad"
grep -q "wlak" "$work/err.txt" || { echo "FAIL: message names the clip"; fail=1; }

# Headless frames: skip when no EGL device.
"$view" "$pack" --clip walk --size 96x64 --fps 30 --frame-count 3 --frames "$work/a" >"$work/out.txt" 2>"$work/err.txt"
rc=$?
if [ $rc -ne 0 ] && grep -q "EGL" "$work/err.txt"; then cat "$work/err.txt"; echo "SKIP: no EGL device"; exit 77; fi
if [ $rc -ne 0 ]; then echo "FAIL: headless frames: exit $rc"; cat "$work/err.txt"; exit 1; fi
for i in 00000 00001 00002; do
  f="$work/a/frame_$i.png"
  [ -s "$f" ] || { echo "FAIL: $f missing"; fail=1; continue; }
  head -c 8 "$f" | od -An -c | grep -q "P   N   G" || { echo "FAIL: $f is not a PNG"; fail=1; }
done
[ ! -e "$work/a/frame_00003.png" ] || { echo "FAIL: more frames than --frame-count"; fail=1; }
"$view" "$pack" --clip walk --size 96x64 --fps 30 --frame-count 3 --frames "$work/b" --quiet >/dev/null 2>&1
cmp -s "$work/a/frame_00002.png" "$work/b/frame_00002.png" && echo "ok: same input, same frame" || { echo "FAIL: reruns differ"; fail=1; }
cmp -s "$work/a/frame_00000.png" "$work/a/frame_00002.png" && { echo "FAIL: the animation does not move"; fail=1; }
# --no-textures: accepted; the fixture pack has no textures, so the same picture
"$view" "$pack" --clip walk --size 96x64 --fps 30 --frame-count 3 --frames "$work/c" --no-textures --quiet >/dev/null 2>&1
cmp -s "$work/a/frame_00002.png" "$work/c/frame_00002.png" && echo "ok: --no-textures" || { echo "FAIL: --no-textures"; fail=1; }
# --scene: a bad scene exits 1 at its file:line:col and writes no frame; a ball in view is
# drawn (the frame differs from the one without the scene), the same run twice gives the
# same file
printf 'version: 1\nobjects:\n  b: {kind: snowbal, position: [0, 0.2, 0], radius: 0.2}\n' > "$work/bad.scene.yaml"
expect 1 "bad --scene" -- "$view" "$pack" --clip walk --scene "$work/bad.scene.yaml" --frames "$work/bad"
grep -q "bad.scene.yaml:3:" "$work/err.txt" && [ ! -e "$work/bad" ] && echo "ok: bad --scene at its line" \
  || { echo "FAIL: bad --scene message"; cat "$work/err.txt"; fail=1; }
printf 'version: 1\nboxes:\n  t: {min: [0.3, 0, 0.3], max: [0.6, 0.3, 0.6]}\nobjects:\n  b: {kind: snowball, position: [-0.3, 0.2, 0.3], radius: 0.2}\n' \
  > "$work/s.scene.yaml"
"$view" "$pack" --clip walk --size 96x64 --fps 30 --frame-count 3 --frames "$work/s1" --scene "$work/s.scene.yaml" --quiet \
  >/dev/null 2>"$work/err.txt" || { echo "FAIL: --scene run"; cat "$work/err.txt"; fail=1; }
"$view" "$pack" --clip walk --size 96x64 --fps 30 --frame-count 3 --frames "$work/s2" --scene "$work/s.scene.yaml" --quiet \
  >/dev/null 2>&1
if [ -s "$work/s1/frame_00002.png" ] && ! cmp -s "$work/a/frame_00002.png" "$work/s1/frame_00002.png" \
   && cmp -s "$work/s1/frame_00002.png" "$work/s2/frame_00002.png"; then echo "ok: --scene drawn, deterministic"
else echo "FAIL: --scene frames"; fail=1; fi
# --strip: one PNG of 8 thumbnails; --video without ffmpeg on PATH: exit 1 and no file.
"$view" "$pack" --clip run --size 96x64 --frame-count 9 --strip "$work/strip.png" --quiet >/dev/null 2>"$work/err.txt" \
  && [ -s "$work/strip.png" ] && echo "ok: contact strip" || { echo "FAIL: --strip"; cat "$work/err.txt"; fail=1; }
PATH=/nonexistent "$view" "$pack" --size 96x64 --frame-count 2 --video "$work/v.mp4" >/dev/null 2>"$work/err.txt"
rc=$?
if [ $rc -eq 1 ] && grep -q ffmpeg "$work/err.txt" && [ ! -e "$work/v.mp4" ] && [ ! -e "$work/v.mp4.part" ]; then
  echo "ok: --video without ffmpeg"
else echo "FAIL: --video without ffmpeg: exit $rc"; cat "$work/err.txt"; fail=1; fi
# --video with ffmpeg on PATH: an MP4 of exactly --frame-count frames at --size; a failing
# ffmpeg (unwritable directory) exits 1 and leaves neither the file nor its .part.
if command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1; then
  "$view" "$pack" --clip walk --size 160x120 --fps 30 --frame-count 20 --video "$work/v20.mp4" --quiet \
      >/dev/null 2>"$work/err.txt" || { echo "FAIL: --video: exit $?"; cat "$work/err.txt"; fail=1; }
  got=$(ffprobe -v error -count_frames -select_streams v:0 \
        -show_entries stream=width,height,nb_read_frames -of csv=p=0 "$work/v20.mp4" 2>&1)
  if [ "$got" = "160,120,20" ]; then echo "ok: --video 20 frames 160x120"
  else echo "FAIL: --video: ffprobe says '$got', expected 160,120,20"; fail=1; fi
  [ ! -e "$work/v20.mp4.part" ] || { echo "FAIL: --video left its .part"; fail=1; }
  "$view" "$pack" --size 96x64 --frame-count 2 --video "$work/nodir/v.mp4" >/dev/null 2>"$work/err.txt"
  rc=$?
  if [ $rc -eq 1 ] && [ ! -e "$work/nodir" ]; then echo "ok: --video into a missing directory fails cleanly"
  else echo "FAIL: --video into a missing directory: exit $rc"; cat "$work/err.txt"; fail=1; fi
else
  echo "note: ffmpeg/ffprobe not on PATH: the --video encode check is not run"
fi
exit $fail
