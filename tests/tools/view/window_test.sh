#!/bin/sh
# window_test.sh VIEW PACK SM TRACE: the desktop path (GLFW + GL 3.3 core) under Xvfb:
# puppet-view --window --frame-count 30 opens the window, replays TRACE for exactly 30
# fixed steps and exits 0. Skips (77) without xvfb-run, without GLFW in the build, or
# when the X server offers no GL 3.3 core context (the viewer says so and exits 1).
view="$1"; pack="$2"; sm="$3"; trace="$4"
command -v xvfb-run >/dev/null 2>&1 || { echo "SKIP: xvfb-run not installed (apt-get install xvfb xauth)"; exit 77; }
err=$(mktemp); out=$(mktemp)
trap 'rm -f "$err" "$out"' EXIT
# Under ASan, LeakSanitizer reports 112 bytes from an unloaded module (Mesa's GLX/DRI
# driver, dlclosed by glfwTerminate), not from us; the headless tests check our leaks.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
xvfb-run -a -s "-screen 0 640x480x24" "$view" "$pack" --sm "$sm" --trace "$trace" --size 320x180 --fps 30 \
    --frame-count 30 --window >"$out" 2>"$err"
rc=$?
cat "$out" "$err"
if [ $rc -ne 0 ] && grep -q -e "GL 3.3 core window" -e "built without GLFW" "$err"; then
  echo "SKIP: no GL 3.3 core context under Xvfb"; exit 77
fi
[ $rc -eq 0 ] || { echo "FAIL: puppet-view --window under Xvfb: exit $rc"; exit 1; }
grep -q "window: drew 30 frames (320x180)" "$out" || { echo "FAIL: not 30 frames"; exit 1; }
# no display at all: a clean error (exit 1, message on stderr), not a crash
env -u DISPLAY -u WAYLAND_DISPLAY "$view" "$pack" --window --frame-count 3 >/dev/null 2>"$err"
rc=$?
[ $rc -eq 1 ] && grep -q "cannot open a window" "$err" || { echo "FAIL: --window without a display: exit $rc"; cat "$err"; exit 1; }
echo "ok: window under Xvfb, 30 frames; no display is a clean error"
