#!/usr/bin/env bash
# Validates every bake manifest in the repo's content (and the good test manifests)
# against schemas/bake-manifest.schema.json with ajv-cli, and checks that the bad test
# manifests that are schema-level mistakes are rejected. Skips (77) without node/ajv.
set -u
src=${1:?source dir}
ajv="$src/tools/node/node_modules/ajv-cli/dist/index.js"
if ! command -v node >/dev/null 2>&1 || [ ! -f "$ajv" ]; then
  echo "SKIP: node or ajv-cli absent (bash scripts/node-deps.sh)"; exit 77
fi
schema="$src/schemas/bake-manifest.schema.json"
fail=0; count=0
while IFS= read -r f; do
  count=$((count + 1))
  if ! out=$(node "$ajv" validate --spec=draft2020 -s "$schema" -d "$f" 2>&1); then
    echo "FAIL: $f does not validate:"; echo "$out"; fail=1
  else
    echo "ok   $f"
  fi
done < <(find "$src/content" "$src/tests/bake/data" -name '*.bake.yaml' -not -name 'bad_*' | sort)
[ "$count" -gt 0 ] || { echo "FAIL: no manifests found"; exit 1; }
# Schema-level mistakes must be rejected by the schema too (the loader is stricter still).
for f in "$src"/tests/bake/data/bad_typo_key.bake.yaml "$src"/tests/bake/data/bad_nan.bake.yaml; do
  [ -f "$f" ] || continue
  if node "$ajv" validate --spec=draft2020 -s "$schema" -d "$f" >/dev/null 2>&1; then
    echo "FAIL: $f validates but must not"; fail=1
  else
    echo "ok   $f rejected"
  fi
done
exit $fail
