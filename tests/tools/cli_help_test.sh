#!/usr/bin/env bash
# cli_help_test.sh TOOL...: every tool's --help has a usage synopsis ("usage:" and the
# lines indented under it) that names every long option the help text mentions (either
# spelling of "-o, --output"), its exit codes and an example; --help and --version exit
# 0; an unknown option is a usage error (exit 2) worded the same by every tool:
#   TOOL: unknown option '--no-such-option' (see TOOL --help)
set -u
pass=0; fail=0
for bin in "$@"; do
  name=$(basename "$bin")
  help=$("$bin" --help 2>/dev/null); rc=$?
  if [ $rc -ne 0 ]; then echo "FAIL $name --help: exit $rc"; fail=$((fail + 1)); continue; fi
  # the synopsis: the "usage:" line and the lines indented 7+ spaces right after it
  synopsis=$(printf '%s\n' "$help" | awk '/^usage:/ {on = 1; print; next} on && /^       / {print; next} {on = 0}')
  missing=""
  for opt in $(printf '%s\n' "$help" | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u); do
    printf '%s\n' "$synopsis" | grep -qE -- "${opt}([^a-z0-9-]|\$)" && continue
    # "-o, --output": the short spelling in the synopsis counts
    short=$(printf '%s\n' "$help" | sed -nE "s/^ *(-[a-zA-Z]), ${opt}([^a-z0-9-].*)?\$/\1/p" | head -1)
    [ -n "$short" ] && printf '%s\n' "$synopsis" | grep -qE -- "${short}([^a-zA-Z]|\$)" && continue
    missing="$missing $opt"
  done
  problems=""
  [ -n "$synopsis" ] || problems="$problems no-usage-line"
  [ -z "$missing" ] || problems="$problems not-in-usage:$missing"
  printf '%s\n' "$help" | grep -qi '^exit codes' || problems="$problems no-exit-codes"
  printf '%s\n' "$help" | grep -qiE '^(example|examples):' || problems="$problems no-example"
  "$bin" --version >/dev/null 2>&1 || problems="$problems --version-fails"
  err=$("$bin" --no-such-option 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || problems="$problems unknown-option-exit-$rc"
  printf '%s\n' "$err" | head -1 | grep -qxF "$name: unknown option '--no-such-option' (see $name --help)" ||
    problems="$problems wording:'$(printf '%s\n' "$err" | head -1)'"
  if [ -z "$problems" ]; then echo "ok   $name"; pass=$((pass + 1))
  else echo "FAIL $name:$problems"; fail=$((fail + 1)); fi
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ] && [ $pass -gt 0 ]
