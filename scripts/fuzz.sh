#!/usr/bin/env bash
# scripts/fuzz.sh BUILD_DIR SECONDS: runs every libFuzzer harness built in BUILD_DIR/bin
# (fuzz_*) for a share of SECONDS in total (at least 5 s each) and fails on any crash,
# leak, sanitizer report, input slower than 5 s (-timeout) or memory past 2 GiB
# (-rss_limit_mb, also -malloc_limit_mb: one allocation of more fails). Seeds come from tests/fuzz/corpus/<name>/ (read only);
# new inputs go to BUILD_DIR/fuzz/<name>/corpus, crashes to BUILD_DIR/fuzz/<name>/artifacts.
# Build first: CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DPP_FUZZ=ON
#              cmake --build build-fuzz --target pp_fuzz_targets
set -euo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/fuzz.sh BUILD_DIR [SECONDS=60]" >&2
  exit 2
fi
build=$1
total=${2:-60}
case $total in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$total'" >&2; exit 2;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
shopt -s nullglob
harnesses=("$build"/bin/fuzz_*)
if [ ${#harnesses[@]} -eq 0 ]; then
  echo "fuzz.sh: no fuzz_* harness in $build/bin (build the pp_fuzz_targets target with clang and -DPP_FUZZ=ON)" >&2
  exit 1
fi
each=$(( total / ${#harnesses[@]} ))
[ "$each" -ge 5 ] || each=5
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for bin in "${harnesses[@]}"; do
  name=$(basename "$bin"); name=${name#fuzz_}
  work="$build/fuzz/$name"
  mkdir -p "$work/corpus" "$work/artifacts"
  seeds=()
  [ -d "$root/tests/fuzz/corpus/$name" ] && seeds=("$root/tests/fuzz/corpus/$name")
  echo "== fuzz $name for ${each}s (seeds: ${seeds[*]:-none})"
  if ! "$bin" -max_total_time="$each" -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 \
        -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/corpus" "${seeds[@]}" \
        >"$work/log.txt" 2>&1; then
    echo "fuzz.sh: $name FAILED; crash input in $work/artifacts/, log $work/log.txt:" >&2
    tail -n 60 "$work/log.txt" >&2
    status=1
  else
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|Done [0-9]+ runs" "$work/log.txt" | tr '\n' ' ' || true
    echo
  fi
done
exit $status
