#!/usr/bin/env bash
# skipped.sh CTEST_LOG [SUITE]: says loudly how many tests of a ctest run were skipped and why
# (most skip for ../shared/data, the real characters, being absent) and how to provide it.
log=${1:?ctest log}; suite=${2:-tests}
[ -f "$log" ] || exit 0
mapfile -t skipped < <(grep -E '\(Skipped\)' "$log" | sed -E 's/^[[:space:]]*[0-9]+ - //; s/ \(Skipped\)//')
n=${#skipped[@]}
[ "$n" -eq 0 ] && { echo "make test ($suite): no test skipped"; exit 0; }
here=$(cd "$(dirname "$0")/.." && pwd)
echo "################################################################################"
echo "## make test ($suite): $n test(s) SKIPPED:"
for t in "${skipped[@]}"; do echo "##   $t"; done
if [ ! -d "$here/../shared/data" ]; then
  echo "## ../shared/data is absent: these tests bake and replay the real characters"
  echo "## (KayKit, RobotExpressive, Quaternius, CMU BVH). Put the workplace's shared/ folder"
  echo "## beside the checkout ($(cd "$here/.." && pwd)/shared) and run make test again."
fi
if [ ! -d "$here/tools/node/node_modules" ]; then
  echo "## tools/node/node_modules is absent (gltf-validator, ajv-cli): run 'make node-deps'."
fi
echo "################################################################################"
